"""Loading, overriding and validating scenarios: the one place where a scenario is checked
before anything runs.

`load_scenario(path, overrides)` reads the YAML file, merges ``key.path=value`` overrides
over it, checks every key and value against the schema, loads the result with
`pydrake.common.yaml.yaml_load_typed` over the defaults of `schema.Scenario` and checks
the keys that depend on each other. Every problem is a `ScenarioError` naming the file,
the dotted key and what is allowed, on one line.

`parse_yaml` parses with PyYAML (the library under `pydrake.common.yaml`) plus checks
Drake's loader lacks: a mapping at the top, no duplicate key, bounded alias expansion
(`MAX_YAML_NODES`), depth (`MAX_YAML_DEPTH`) and size (`MAX_SCENARIO_BYTES`), no custom
tag. Every number must be finite unless its field says ``finite=False``.
Theory: docs/scenarios.md.
"""

from __future__ import annotations

import collections
import dataclasses
import math
import numbers
import re
import reprlib
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump, yaml_dump_typed, yaml_load_typed
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

from drake_launch.errors import ScenarioError
from drake_launch.occupants.assess import validate_occupants
from drake_launch.scenario import mass
from drake_launch.scenario.keys import KEY as _KEY
from drake_launch.scenario.keys import as_number as _as_number
from drake_launch.scenario.keys import field_kind as _field_kind
from drake_launch.scenario.keys import field_meta, set_path
from drake_launch.scenario.keys import hints as _hints
from drake_launch.scenario.schema import Scenario

#: Largest scenario file [bytes]: one with every key and comments is about 12 kB.
MAX_SCENARIO_BYTES = 1_000_000
#: Largest number of YAML nodes once aliases are expanded (an alias counts its whole
#: subtree each time it is used). Every key of the schema is about 300 nodes; 1e5 leaves
#: a wide margin and is checked in milliseconds.
MAX_YAML_NODES = 100_000
#: Deepest nesting of mappings and lists; the schema is 4 levels deep.
MAX_YAML_DEPTH = 32
#: Longest override text (``--set key=value``).
MAX_OVERRIDE_CHARS = 10_000
#: Longest string value (paths and the description).
MAX_STRING_CHARS = 4096
#: Longest scenario `name` (it names the default output folder runs/<name>).
MAX_NAME_CHARS = 100

_MERGE_TAG = "tag:yaml.org,2002:merge"
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")  # control characters but \t and \n

_repr = reprlib.Repr()
_repr.maxstring = 60
_repr.maxother = 60
_repr.maxlist = _repr.maxtuple = 8
_repr.maxdict = 4
_repr.maxlevel = 3


def short_repr(value) -> str:
    """A one-line repr of ``value`` no longer than about 100 characters (reprlib: a huge
    or deeply nested value is never formatted whole)."""
    text = _repr.repr(value)
    return text if len(text) <= 120 else text[:117] + "..."


def one_line(text: str, limit: int = 300) -> str:
    """``text`` on one line (whitespace runs collapsed), at most ``limit`` characters."""
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit - 3] + "..."


# --------------------------------------------------------------------------- YAML text


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader without custom tags (a scenario uses none)."""


def _refuse_tag(loader, tag_suffix, node):
    raise yaml.constructor.ConstructorError(
        None, None, f"the YAML tag {short_repr(node.tag)} is not used by scenarios",
        node.start_mark)


# YAML 1.1 reads 1:30 as the base-60 number 90 (a time typed as minutes:seconds would be
# taken in seconds without a word); YAML 1.2, pydrake's and most tools', reads it as text.
# The resolvers below are PyYAML's int and float ones without their base-60 forms, so
# such a value is text and is refused where a number is expected.
_INT, _FLOAT = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"
_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (_INT, _FLOAT)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver(
    _INT, re.compile(r"""^(?:[-+]?0b[0-1_]+|[-+]?0[0-7_]+|[-+]?(?:0|[1-9][0-9_]*)
                     |[-+]?0x[0-9a-fA-F_]+)$""", re.X), list("-+0123456789"))
_Loader.add_implicit_resolver(
    _FLOAT, re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+][0-9]+)?
                       |\.[0-9_]+(?:[eE][-+][0-9]+)?|[-+]?\.(?:inf|Inf|INF)
                       |\.(?:nan|NaN|NAN))$""", re.X), list("-+0123456789."))
_Loader.add_multi_constructor("!", _refuse_tag)
_Loader.add_multi_constructor("tag:", _refuse_tag)


def _yaml_problem(exc: Exception) -> str:
    """A PyYAML error as one line: 'line L, column C: problem (context)'."""
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        what = exc.problem or "syntax error"
        ctx = f" ({exc.context})" if exc.context else ""
        return one_line(f"{where}{what}{ctx}")
    return one_line(str(exc))


def _children(node):
    if isinstance(node, MappingNode):
        for k, v in node.value:
            yield k
            yield v
    elif isinstance(node, SequenceNode):
        yield from node.value


def _check_node_graph(root, source: str, what: str = "<file>") -> None:
    """Size after alias expansion, recursion and depth of a composed YAML document.

    Iterative depth-first walk with the expanded size of each distinct node memoised, so
    a bomb of nested aliases (whose expansion is exponential) costs time linear in the
    number of *distinct* nodes.
    """
    size: dict[int, int] = {}
    on_path: set[int] = set()
    stack = [(root, False, 1)]
    while stack:
        node, done, depth = stack.pop()
        k = id(node)
        if done:
            on_path.discard(k)
            n = 1 + sum(size[id(c)] for c in _children(node))
            if n > MAX_YAML_NODES:
                raise ScenarioError(source, what,
                                    f"the YAML document expands to more than {MAX_YAML_NODES} "
                                    "values once its aliases are expanded (an alias bomb?); "
                                    "a scenario with every key has about 300")
            size[k] = n
            continue
        if k in size:
            continue
        if depth > MAX_YAML_DEPTH:
            line = node.start_mark.line + 1
            raise ScenarioError(source, what, f"nested more than {MAX_YAML_DEPTH} levels "
                                f"deep at line {line}; a scenario is 4 levels deep")
        on_path.add(k)
        stack.append((node, True, depth))
        for c in _children(node):
            if id(c) in on_path:
                raise ScenarioError(source, what, "a YAML alias refers to a node that "
                                    f"contains it (line {c.start_mark.line + 1})")
            if id(c) not in size:
                stack.append((c, False, depth + 1))


def _check_duplicates(root, source: str) -> None:
    """Refuse a key given twice in one mapping (YAML would keep the last one silently);
    keys brought in by a merge (``<<: *anchor``) may be overridden, as YAML intends."""
    seen: set[int] = set()
    queue = collections.deque([(root, "")])
    while queue:
        node, path = queue.popleft()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, MappingNode):
            lines: dict[str, int] = {}
            for k, v in node.value:
                if k.tag == _MERGE_TAG:
                    queue.append((v, path))
                    continue
                name = k.value if isinstance(k, ScalarNode) else "?"
                key = f"{path}{name}"
                line = k.start_mark.line + 1
                if isinstance(k, ScalarNode) and name in lines:
                    raise ScenarioError(source, key, f"duplicate key (lines {lines[name]} and "
                                        f"{line}); give each key once")
                lines[name] = line
                queue.append((v, key + "."))
        elif isinstance(node, SequenceNode):
            base = path[:-1] if path.endswith(".") else path
            for i, c in enumerate(node.value):
                queue.append((c, f"{base}[{i}]."))


def parse_yaml(text: str, source: str, what: str = "<file>"):
    """Parse YAML ``text`` with the checks of the module docstring; raise ScenarioError.

    Returns the constructed data (None for an empty document).
    """
    try:
        loader = _Loader(text)  # the reader checks the characters here
    except yaml.YAMLError as exc:
        raise ScenarioError(source, what, f"not valid YAML: {_yaml_problem(exc)}") from None
    try:
        try:
            node = loader.get_single_node()
        except RecursionError:
            raise ScenarioError(source, what, f"nested more than {MAX_YAML_DEPTH} levels "
                                "deep") from None
        except yaml.YAMLError as exc:
            raise ScenarioError(source, what, f"not valid YAML: {_yaml_problem(exc)}") from None
        if node is None:
            return None
        _check_node_graph(node, source, what)
        _check_duplicates(node, source)
        try:
            return loader.construct_document(node)
        except yaml.YAMLError as exc:
            raise ScenarioError(source, what, f"not valid YAML: {_yaml_problem(exc)}") from None
        except (TypeError, ValueError, RecursionError) as exc:  # e.g. an unhashable key
            raise ScenarioError(source, what, f"not valid YAML: {one_line(exc)}") from None
    finally:
        loader.dispose()


def read_scenario_text(path: Path, kind: str = "scenario") -> str:
    """The text of a scenario file (or another YAML file of this package, a sweep file:
    ``kind`` names it in messages): at most MAX_SCENARIO_BYTES, UTF-8 (a BOM is allowed)."""
    src = str(path)
    try:
        if not path.is_file():
            what = (f"is a folder, not a {kind} file" if path.is_dir()
                    else f"is not a regular file (a device or a pipe), not a {kind} file"
                    if path.exists() else f"{kind} file not found")
            raise ScenarioError(src, "<file>", what)
        size = path.stat().st_size
        if size > MAX_SCENARIO_BYTES:
            raise ScenarioError(src, "<file>", f"{size} bytes: larger than the "
                                f"{MAX_SCENARIO_BYTES} bytes a {kind} file may have (a "
                                "scenario with every key is about 12 kB)")
        raw = path.read_bytes()
    except OSError as exc:
        raise ScenarioError(src, "<file>", f"cannot read: {exc.strerror or exc}") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ScenarioError(src, "<file>", f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at "
                            f"offset {exc.start}); save the file as UTF-8") from None


def read_yaml_file(path: Path, kind: str = "scenario"):
    """The data of a scenario (or sweep) YAML file, read with `read_scenario_text` and
    parsed with `parse_yaml` (no duplicate key, aliases bounded, no custom tag); top-level
    keys starting with '_' are dropped, pydrake's convention for private keys (templates
    for anchors). None for an empty document."""
    data = parse_yaml(read_scenario_text(path, kind), str(path))
    if isinstance(data, dict):
        data = {k: v for k, v in data.items() if not (isinstance(k, str) and k.startswith("_"))}
    return data


# --------------------------------------------------------------------------- schema


def _describe_range(meta) -> str:
    lo, hi = meta.get("range", (-math.inf, math.inf))
    unit = f" {meta['unit']}" if meta.get("unit") else ""
    left = "(" if meta.get("lo_open") else "["
    return f"{left}{lo:g}, {hi:g}]{unit}"


def check_run_name(value: str, key: str, source: str, folder: str = "runs/<name>") -> None:
    """The scenario name names the default output folder runs/<name> (a sweep's name
    runs/<name>_sweep, ``folder``): one plain folder name, so that it cannot point
    outside runs/."""
    bad = None
    if not value.strip():
        bad = "must not be empty"
    elif len(value) > MAX_NAME_CHARS:
        bad = f"longer than {MAX_NAME_CHARS} characters"
    elif "/" in value or "\\" in value:
        bad = "must not contain '/' or '\\'"
    elif value.startswith("."):
        bad = "must not start with '.'"
    elif _CONTROL.search(value) or "\n" in value or "\t" in value:
        bad = "must not contain control characters"
    if bad:
        raise ScenarioError(source, key, f"{short_repr(value)} {bad}: the name is the output "
                            f"folder {folder}, one plain folder name")


def _check_string(value: str, key: str, source: str, meta) -> None:
    check_string(value, key, source)
    if key == "name":
        check_run_name(value, key, source)
    elif key.endswith(("hull_mesh", "rao_table", "waves.table", "waves.record")) \
            and ("\n" in value or "\t" in value):
        raise ScenarioError(source, key, f"{short_repr(value)}: a file path has no line "
                            "breaks or tabs")
    choices = meta.get("choices")
    if choices and value not in choices:
        raise ScenarioError(source, key,
                            f"{short_repr(value)} is not one of: {', '.join(choices)}")


def check_string(value: str, key: str, source: str) -> None:
    """A free-text string value (a description): its length and no control characters."""
    if len(value) > MAX_STRING_CHARS:
        raise ScenarioError(source, key, f"longer than {MAX_STRING_CHARS} characters")
    if _CONTROL.search(value):
        raise ScenarioError(source, key, f"{short_repr(value)} contains control characters")


def _show(value) -> str:
    """A number for a message: floats as %g (1e+12, not 1000000000000.0)."""
    if isinstance(value, float):
        return f"{value:.6g}"
    return short_repr(value)


def _check_number(kind, value, key, source, meta):
    """The number ``value`` as a Python int or float, checked against ``meta``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ScenarioError(source, key, f"expected a number, got {short_repr(value)}")
    lo, hi = meta.get("range", (-math.inf, math.inf))
    ranged = math.isfinite(lo) or math.isfinite(hi)
    allowed = f"; allowed range {_describe_range(meta)}" if ranged else ""
    try:
        v = float(value)
    except (OverflowError, ValueError):  # e.g. an int beyond the float range
        raise ScenarioError(source, key, f"{short_repr(value)} is not a finite "
                            f"number{allowed}") from None
    if math.isnan(v) or (math.isinf(v) and meta.get("finite", True)):
        raise ScenarioError(source, key, f"value {v!r} is not a finite number{allowed}")
    if kind == "int":
        if not v.is_integer():
            raise ScenarioError(source, key, f"expected an integer, got {short_repr(value)}")
        out = int(value)
    else:
        out = v
    lo, hi = meta.get("range", (-math.inf, math.inf))
    if v > hi or v < lo or (meta.get("lo_open") and v == lo):
        raise ScenarioError(source, key, f"value {_show(value)} is outside the allowed "
                            f"range {_describe_range(meta)}")
    return out


def _check_value(kind, elem, value, key, source, meta):
    """A checked (and normalised: numbers as int/float, tuples as lists) copy of value."""
    if kind == "bool":
        if not isinstance(value, bool):
            raise ScenarioError(source, key, f"expected true or false, got {short_repr(value)}")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise ScenarioError(source, key, f"expected a string, got {short_repr(value)}")
        _check_string(value, key, source, meta)
        return value
    if kind in ("int", "float"):
        return _check_number(kind, _as_number(value), key, source, meta)
    if kind == "section":
        return _clean(value, elem, key + ".", source)
    if kind == "list":
        n = meta.get("length")
        if not isinstance(value, (list, tuple)) or (n is not None and len(value) != n):
            what = f"a list of {n} values" if n is not None else "a list of values"
            got = (f"{len(value)} values" if isinstance(value, (list, tuple))
                   else short_repr(value))
            raise ScenarioError(source, key, f"expected {what}, got {got}")
        ekind, _, eelem = _field_kind(elem)
        if ekind == "list":  # a list of lists: the length applies to the outer list
            emeta = {k: v for k, v in meta.items() if k != "length"}
        else:
            emeta = meta
        return [_check_value(ekind, eelem, v, f"{key}[{i}]", source, emeta)
                for i, v in enumerate(value)]
    return _check_any(value, key, source, meta)


def _check_any(value, key, source, meta):
    """A field of a type this checker does not know: every number in it finite."""
    if isinstance(value, dict):
        return {k: _check_any(v, f"{key}.{k}", source, meta) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_check_any(v, f"{key}[{i}]", source, meta) for i, v in enumerate(value)]
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return _check_number("int" if isinstance(value, numbers.Integral) else "float",
                             value, key, source, {"finite": meta.get("finite", True)})
    if isinstance(value, str):
        _check_string(value, key, source, {})
    return value


def _clean(data, cls, prefix: str, source: str) -> dict:
    """A checked copy of the raw mapping ``data`` for the dataclass ``cls``."""
    if not isinstance(data, dict):
        what = "a mapping of keys (key: value lines)"
        got = type(data).__name__
        if isinstance(data, (list, tuple)):
            got = "a list"
        elif isinstance(data, str):
            got = f"the text {short_repr(data)}"
        raise ScenarioError(source, prefix[:-1] if prefix else "<top level>",
                            f"expected {what}, got {got}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    hints = _hints(cls)
    out = {}
    for key, value in data.items():
        path = f"{prefix}{key}"
        if not isinstance(key, str) or key not in fields:
            allowed = ", ".join(fields)
            shown = path if isinstance(key, str) else f"{prefix}{short_repr(key)}"
            raise ScenarioError(source, one_line(shown, 120),
                                f"unknown key; allowed here: {allowed}")
        kind, optional, elem = _field_kind(hints[key])
        if value is None:
            if kind == "section":
                continue  # an empty section: all defaults
            if optional:
                out[key] = None
                continue
            raise ScenarioError(source, path, "must not be null")
        out[key] = _check_value(kind, elem, value, path, source, fields[key].metadata)
    return out


def check_key_value(dotted: str, value, source: str):
    """``value`` checked (and normalised) against the schema of the scenario key
    ``dotted``, e.g. a command-line flag standing for ship.hinge_height: the same type,
    finiteness and range rules as in a scenario file."""
    kind, elem, meta = field_meta(dotted)
    return _check_value(kind, elem, value, dotted, source, meta)


def check_number(kind: str, value, key: str, source: str, meta) -> int | float:
    """A number checked against field metadata ``meta`` (range, lo_open, finite)."""
    return _check_number(kind, value, key, source, meta)


def check_raw(data, cls=Scenario, prefix="", source=""):
    """Check a raw YAML mapping against the dataclass schema ``cls``; return the checked
    copy (numbers as int/float, '1e-3' strings as numbers). Raise ScenarioError."""
    return _clean(data, cls, prefix, source)


def check_consistency(s: Scenario, source: str = ""):
    """Checks that involve more than one key."""
    if s.ramp.min_angle_deg >= s.ramp.max_angle_deg:
        raise ScenarioError(source, "ramp.min_angle_deg",
                            f"must be below ramp.max_angle_deg = {s.ramp.max_angle_deg:g}")
    for key in ("initial.ramp_angle_deg", "ramp.lock_angle_deg"):
        sec, name = key.split(".")
        v = getattr(getattr(s, sec), name)
        if v is not None and not (s.ramp.min_angle_deg <= v <= s.ramp.max_angle_deg):
            raise ScenarioError(
                source, key,
                f"value {v:g} deg is outside the ramp's range [{s.ramp.min_angle_deg:g}, "
                f"{s.ramp.max_angle_deg:g}] deg (ramp.min_angle_deg, ramp.max_angle_deg)")
    if s.contact.edge_half_width > s.ramp.breadth / 2:
        raise ScenarioError(source, "contact.edge_half_width",
                            f"must be at most half the ramp's breadth ({s.ramp.breadth / 2:g} m)")
    if 2 * s.contact.node_side_inset >= s.module.breadth and s.contact.nodes_across > 1:
        raise ScenarioError(source, "contact.node_side_inset",
                            f"must be below half the module's breadth ({s.module.breadth / 2:g} m)")
    if 2 * s.contact.node_end_inset >= s.module.length:
        raise ScenarioError(source, "contact.node_end_inset",
                            f"must be below half the module's length ({s.module.length / 2:g} m)")
    if s.pontoon.end_offset + s.pontoon.length > s.ramp.length:
        raise ScenarioError(source, "pontoon.end_offset",
                            "pontoon.end_offset + pontoon.length must not exceed ramp.length "
                            f"({s.ramp.length:g} m)")
    for sec in ("module", "pontoon", "ramp"):
        n = len(getattr(s, sec).added_mass)
        if n not in (0, 6, 36):
            raise ScenarioError(source, f"{sec}.added_mass",
                                f"expected 0, 6 or 36 values, got {n}")
    for sec in ("module", "pontoon"):
        if getattr(s, sec).added_mass and getattr(s, sec).hydrodynamic_model == "bem":
            raise ScenarioError(source, f"{sec}.added_mass",
                                f"overrides the strip theory of the paper model; with "
                                f"{sec}.hydrodynamic_model = bem the added mass is BEM's "
                                "A-infinity (set hydrodynamic_model: paper to override it)")
    if s.effects.slamming and not s.effects.added_mass:
        raise ScenarioError(source, "effects.slamming",
                            "slamming is the growth of the added mass: it needs "
                            "effects.added_mass = true")
    if s.effects.wind and not (s.effects.hydrostatics or s.effects.drag):
        raise ScenarioError(source, "effects.wind", "wind acts on the dry faces found by the "
                            "panel clipping: it needs effects.hydrostatics or effects.drag")
    if s.ship.motion == "rao" and not s.ship.rao_table:
        raise ScenarioError(source, "ship.rao_table", "ship.motion = rao needs an RAO table")
    if s.ship.motion == "free" and s.ship.forward_speed > 0:
        raise ScenarioError(source, "ship.forward_speed",
                            "a free-floating ship has no propulsion here: forward_speed must "
                            "be 0 with ship.motion = free")
    validate_occupants(s, source)
    _check_bodies(s, source)
    mass.check_box_bodies(s, source)
    depth = s.environment.water_depth
    if depth is not None and depth <= s.ship.draught and s.ship.motion != "fixed":
        raise ScenarioError(source, "environment.water_depth",
                            f"{depth:g} m is not more than ship.draught = {s.ship.draught:g} m, "
                            f"and the ship floats (ship.motion = {s.ship.motion}): it would "
                            f"stand on the sea floor; allowed above {s.ship.draught:g} m, or "
                            "null (deep water); a grounded ship is ship.motion fixed")
    if s.effects.waves and s.waves.sea in ("table", "record"):
        key = f"waves.{s.waves.sea}"
        if not getattr(s.waves, s.waves.sea):
            raise ScenarioError(source, key, f"waves.sea = {s.waves.sea} needs a CSV file here")


#: Largest distance of a position or an origin from the world (or ship) origin [m]: the
#: launch happens within a few hundred metres of the stern; 10 km leaves room and keeps
#: the poses far from where float64 positions lose the millimetre.
MAX_COORDINATE = 1e4


def _check_bodies(s: Scenario, source: str) -> None:
    """Mass properties Drake would refuse with an assertion, and placements that put the
    module off the ramp or the deck it is meant to rest on."""
    for sec in ("module", "pontoon", "ramp"):
        I = getattr(s, sec).inertia
        for i in range(3):
            if I[i] > (I[(i + 1) % 3] + I[(i + 2) % 3]) * (1 + 1e-9):
                raise ScenarioError(source, f"{sec}.inertia",
                                    f"{I[i]:g} > {I[(i + 1) % 3]:g} + {I[(i + 2) % 3]:g}: the "
                                    "principal moments of a rigid body satisfy the triangle "
                                    "inequality (each at most the sum of the other two)")
    k2 = [k * k for k in s.ship.radii_of_gyration]
    for i in range(3):
        if k2[i] > (k2[(i + 1) % 3] + k2[(i + 2) % 3]) * (1 + 1e-9):
            raise ScenarioError(source, "ship.radii_of_gyration",
                                "k_i^2 <= k_j^2 + k_k^2 for a rigid body (the triangle "
                                f"inequality of its principal moments): {s.ship.radii_of_gyration}")
    m = s.module
    if m.present and not m.hull_mesh:
        lo, hi = mass.box_bounds(s, "module")
        for i, axis in enumerate("xyz"):
            if not lo[i] <= m.center_of_mass[i] <= hi[i]:
                raise ScenarioError(source, f"module.center_of_mass[{i}]",
                                    f"{axis} = {m.center_of_mass[i]:g} m lies outside the "
                                    f"module's hull, [{lo[i]:g}, {hi[i]:g}] m (module.length, "
                                    "breadth, height)")
    for key, v in (("initial.module.position", s.initial.module.position),
                   ("ship.rao_origin", s.ship.rao_origin)):
        for i, x in enumerate(v):
            if abs(x) > MAX_COORDINATE:
                raise ScenarioError(source, f"{key}[{i}]", f"value {x:g} m is more than "
                                    f"{MAX_COORDINATE:g} m from the origin")
    init = s.initial.module
    if m.present and init.placement == "on_ramp" and init.station > s.ramp.length:
        raise ScenarioError(source, "initial.module.station",
                            f"{init.station:g} m: the module's trailing end must be on the "
                            f"ramp (at most ramp.length = {s.ramp.length:g} m) with placement "
                            "on_ramp")
    if m.present and init.placement == "on_deck" and \
            init.station + m.center_of_mass[0] > 0.0:
        raise ScenarioError(source, "initial.module.station",
                            f"{init.station:g} m puts the module's centre of mass "
                            f"{init.station + m.center_of_mass[0]:g} m aft of the hinge, off "
                            f"the deck, with placement on_deck: allowed at most "
                            f"{-m.center_of_mass[0]:g} m (-module.center_of_mass[0]; "
                            f"{-m.length:g} m puts the whole module on the deck)")
    if m.present and init.placement == "on_deck" and init.station < -s.ship.stern_length:
        raise ScenarioError(source, "initial.module.station",
                            f"{init.station:g} m: the module must be on the modelled deck "
                            f"(at least -ship.stern_length = {-s.ship.stern_length:g} m) with "
                            "placement on_deck")


# --------------------------------------------------------------------------- files


# --------------------------------------------------------------------------- overrides


def _set_path(data: dict, dotted: str, value, source: str):
    """An override's value at its key: a section's value is merged over what the file
    gives it, key by key (as `--set module.mass=...` would), not a replacement that resets
    its other keys; a value on the way that is not a section is refused."""
    def refuse(p):
        raise ScenarioError(source, dotted, f"'{p}' is not a section")

    set_path(data, dotted, value, merge=_merged, not_a_section=refuse)


def _merged(base: dict, over: dict) -> dict:
    """``over`` merged into a copy of ``base``: sections recursively, any other value
    replaced."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) \
            else v
    return out


def parse_override(text, source: str = "--set"):
    """'a.b.c=value' → ('a.b.c', value parsed as YAML, with the checks of `parse_yaml`)."""
    if not isinstance(text, str):
        raise ScenarioError(source, short_repr(text),
                            "an override must be a string key.path=value")
    shown = one_line(short_repr(text)[1:-1], 80)  # the text without quotes, on one line
    if len(text) > MAX_OVERRIDE_CHARS:
        raise ScenarioError(source, shown, f"longer than {MAX_OVERRIDE_CHARS} characters")
    if "=" not in text:
        raise ScenarioError(source, shown, "an override must read key.path=value")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ScenarioError(source, shown, "empty key in override")
    if not _KEY.match(key):
        raise ScenarioError(source, one_line(short_repr(key)[1:-1], 80),
                            "a key is names joined by dots, e.g. initial.ramp_angle_deg")
    value = parse_yaml(raw, f"{source} {key}", what=key)
    return key, value


# --------------------------------------------------------------------------- scenarios


def _as_source(source) -> str:
    return one_line(source if isinstance(source, str) else short_repr(source), 200)


def _check_overrides(overrides, source: str):
    if isinstance(overrides, (str, bytes)) or not isinstance(overrides, typing.Iterable):
        raise ScenarioError(source, "overrides", "expected a list of 'key.path=value' "
                            f"strings, got {short_repr(overrides)}")
    return list(overrides)


def scenario_from_data(data, source: str = "<data>", base_dir: Path | None = None,
                       overrides: typing.Sequence[str] = ()) -> Scenario:
    """Typed, validated scenario from a raw mapping (plus overrides).

    Args:
        data: the mapping read from a scenario file (None: all defaults).
        source: names the origin in messages.
        base_dir: folder that relative file paths are resolved against (default: cwd).
        overrides: ``key.path=value`` strings applied over ``data``.

    Raises:
        ScenarioError: one line naming the source, the key and what is allowed.
    """
    source = _as_source(source)
    overrides = _check_overrides(overrides, source)
    clean = _clean({} if data is None else data, Scenario, "", source)
    for text in overrides:
        key, value = parse_override(text)
        _set_path(clean, key, value, "--set")
        clean = _clean(clean, Scenario, "", f"--set {key}")
    try:
        scenario = yaml_load_typed(schema=Scenario, data=yaml_dump(clean), defaults=Scenario())
    except Exception as exc:  # already checked; anything left is reported plainly
        raise ScenarioError(source, "<top level>", one_line(exc)) from None
    check_consistency(scenario, source)
    try:
        base = Path(base_dir) if base_dir else Path.cwd()
    except TypeError:
        raise ScenarioError(source, "base_dir", f"expected a folder path, got "
                            f"{short_repr(base_dir)}") from None

    def resolve(value):
        if not value or value.startswith("package://"):
            return value
        p = Path(value).expanduser()
        return str(p if p.is_absolute() else (base / p).resolve())

    for section in (scenario.module, scenario.pontoon, scenario.ship):
        section.hull_mesh = resolve(section.hull_mesh)
    scenario.ship.rao_table = resolve(scenario.ship.rao_table)
    scenario.waves.table = resolve(scenario.waves.table)
    scenario.waves.record = resolve(scenario.waves.record)
    return scenario


def _check_sections(obj, cls, prefix: str, source: str) -> None:
    """Every section of a dataclass scenario object is an instance of its class."""
    for f in dataclasses.fields(cls):
        kind, _, elem = _field_kind(_hints(cls)[f.name])
        if kind != "section":
            continue
        value = getattr(obj, f.name, None)
        if not isinstance(value, elem):
            raise ScenarioError(source, prefix + f.name, f"expected a {elem.__name__} "
                                f"section, got {short_repr(value)}")
        _check_sections(value, elem, f"{prefix}{f.name}.", source)


def validate_scenario(s, source: str = "<Scenario object>") -> Scenario:
    """Check a `Scenario` built or changed in Python (not read from a file) with the same
    rules as a file: every key's type and range and the keys that depend on each other.
    Returns ``s``; raises ScenarioError."""
    if not isinstance(s, Scenario):
        raise ScenarioError(source, "scenario", f"expected a drake_launch Scenario, got "
                            f"{short_repr(s)}")
    _check_sections(s, Scenario, "", source)
    try:
        data = dataclasses.asdict(s)
    except Exception as exc:  # a field holding something that cannot be copied
        raise ScenarioError(source, "<top level>", one_line(exc)) from None
    _clean(data, Scenario, "", source)
    check_consistency(s, source)
    return s


def load_scenario(path: str | Path, overrides: typing.Sequence[str] = ()) -> Scenario:
    """Load a scenario YAML file, apply ``key.path=value`` overrides and validate it
    (`scenario_from_data`). The files it points at are read and checked by
    `drake_launch.diagram.inputs.check_inputs` (a higher layer: it uses the readers of the
    waves, the ship and the hulls), which `run_launch` and every command call.

    Raises:
        ScenarioError: naming the file, the key and the allowed range or choices.
    """
    if isinstance(path, bytes) or not isinstance(path, (str, Path)):
        raise ScenarioError("load_scenario", "path", "expected a file path (str or Path), "
                            f"got {short_repr(path)}")
    if isinstance(path, str) and ("\x00" in path or not path.strip()):
        raise ScenarioError(short_repr(path), "<file>", "not a usable file path")
    p = Path(path)
    data = read_yaml_file(p)
    return scenario_from_data(data, source=str(p), base_dir=p.parent, overrides=overrides)


def dump_scenario(s: Scenario) -> str:
    """The scenario as YAML (all keys, defaults included)."""
    return yaml_dump_typed(s)
