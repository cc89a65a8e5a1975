"""Scenario keys: dotted paths into the schema, their lookup, number coercion, setting a
value. The loader (`load.py`: ``--set`` overrides), sweeps (`sweep/definition.py`: set,
grid and choice keys), the stability study's flags and the CLI all use these, so a key
means the same everywhere.

- `field_kind(tp)`: what a schema field holds (bool, int, float, str, list, section, any).
- `walk(dotted)`: the schema fields along a dotted path (`KeyStep` per part).
- `field_meta(dotted)`: (kind, element type, metadata) of the field at a dotted key.
- `as_number(value)`: YAML 1.1's dot-less exponent floats ('1e-3', read as text) as floats.
- `set_path(data, dotted, value)`: a value put into a nested mapping at a dotted key.
"""

from __future__ import annotations

import dataclasses
import functools
import re
import types
import typing

from drake_launch.scenario.schema import Scenario

#: A dotted key: names joined by dots (``initial.ramp_angle_deg``).
KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")


def field_kind(tp):
    """(kind, optional, element type) with kind one of 'bool', 'int', 'float', 'str',
    'list', 'section', 'any' (a type this checker does not know: numbers inside are still
    checked to be finite)."""
    optional = False
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        optional = len(args) < len(typing.get_args(tp))
        if len(args) != 1:
            return "any", optional, None
        tp = args[0]
        origin = typing.get_origin(tp)
    if origin is list:
        args = typing.get_args(tp)
        return "list", optional, (args[0] if args else float)
    if dataclasses.is_dataclass(tp):
        return "section", optional, tp
    kind = {bool: "bool", int: "int", float: "float", str: "str"}.get(tp, "any")
    return kind, optional, None


@functools.cache
@typing.no_type_check
def hints(cls):
    """The resolved type hints of a schema dataclass, once per class (the run-time checks
    of a scenario walk the same classes again and again)."""
    return typing.get_type_hints(cls)


class KeyStep(typing.NamedTuple):
    """One part of a dotted key: its index in the path, its name, the fields of the section
    it is looked up in (name → dataclasses.Field, None when the name is not one of them),
    and, when it is, its kind, whether it is optional and its element type."""

    i: int
    name: str
    fields: dict
    kind: str | None
    optional: bool
    elem: typing.Any


def walk(dotted: str, cls=Scenario):
    """The `KeyStep`s of ``dotted`` from ``cls`` on; it stops after a name that is not a
    field (kind None) or a field that is not a section before the last part (the caller
    says which is wrong, in its own words)."""
    parts = dotted.split(".")
    for i, name in enumerate(parts):
        fields = {f.name: f for f in dataclasses.fields(cls)}
        if name not in fields:
            yield KeyStep(i, name, fields, None, False, None)
            return
        kind, optional, elem = field_kind(hints(cls)[name])
        yield KeyStep(i, name, fields, kind, optional, elem)
        if kind != "section":
            return
        cls = elem


def field_meta(dotted: str, cls=Scenario) -> tuple[str, typing.Any, dict]:
    """(kind, element type, metadata) of the schema field at the dotted key; KeyError if
    there is none."""
    last = len(dotted.split(".")) - 1
    for step in walk(dotted, cls):
        if step.kind is None:
            break
        if step.i == last:
            return step.kind, step.elem, step.fields[step.name].metadata
    raise KeyError(dotted)


def as_number(value):
    """YAML 1.1 reads exponent floats without a dot ('1e-3') as strings: accept them."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def set_path(data: dict, dotted: str, value, merge=None, not_a_section=None):
    """Put ``value`` into the nested mapping ``data`` at ``dotted``, creating the sections
    on the way. ``merge(old, new)``: how a section's value meets the one already there
    (replaced when None). ``not_a_section(part)``: called when a part on the way holds a
    value that is not a mapping (the value is replaced by a mapping when None)."""
    parts = dotted.split(".")
    node = data
    for p in parts[:-1]:
        child = node.get(p)
        if child is None:
            child = node[p] = {}
        elif not isinstance(child, dict):
            if not_a_section is not None:
                not_a_section(p)
            child = node[p] = {}
        node = child
    old = node.get(parts[-1])
    if merge is not None and isinstance(value, dict) and isinstance(old, dict):
        node[parts[-1]] = merge(old, value)
    else:
        node[parts[-1]] = value
