"""Property-based tests (hypothesis) of everything that reads user input: for any
generated input the scenario loader, the ``--set`` parser, `validate_scenario` and the
table readers give either a valid result or a `ScenarioError` whose message is one line;
never another exception, never a non-finite number in what they return.

Fixed seed (``derandomize``), no example database and bounded example counts, so the file
runs in seconds and the same way everywhere.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import typing

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from drake_launch.errors import ScenarioError
from drake_launch.scenario.load import (
    load_scenario,
    parse_override,
    scenario_from_data,
    validate_scenario,
)
from drake_launch.scenario.schema import Scenario
from drake_launch.ship.rao import read_rao_table
from drake_launch.waves import sea_states

SETTINGS = dict(derandomize=True, database=None, deadline=None,
                suppress_health_check=[HealthCheck.too_slow,
                                       HealthCheck.function_scoped_fixture])


def _keys(cls=Scenario, prefix=""):
    """Every dotted key of the schema, and every field name."""
    out = []
    for f in dataclasses.fields(cls):
        tp = typing.get_type_hints(cls)[f.name]
        if dataclasses.is_dataclass(tp):
            out += _keys(tp, prefix + f.name + ".")
        else:
            out.append(prefix + f.name)
    return out


KEYS = _keys()
NAMES = sorted({p for k in KEYS for p in k.split(".")})

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.sampled_from([0, 1, -1, 0.5, 1e-300, 1e300, 36000.0, 1e5, 7.0]),
)
scalars = st.one_of(numbers, st.booleans(), st.none(),
                    st.text(max_size=12),
                    st.sampled_from(["inf", "nan", "1e-3", "../../x", "/abs", "", ".x",
                                     "runge_kutta3", "rao", "table", "record", "pose"]))
plausible = st.one_of(st.floats(0.5, 10.0), st.integers(2, 20), st.booleans(),
                      st.lists(st.floats(0.5, 10.0), min_size=3, max_size=3))
values = st.recursive(st.one_of(scalars, plausible), lambda inner: st.one_of(
    st.lists(inner, max_size=7),
    st.dictionaries(st.one_of(st.sampled_from(NAMES), st.text(max_size=6)), inner,
                    max_size=5)), max_leaves=25)


def _typed(key: str):
    """Values of the key's own type, mostly inside its range (and its edges): the
    mutations that are valid, or invalid by range alone."""
    from drake_launch.scenario.load import field_meta

    kind, _, meta = field_meta(key)
    lo, hi = meta.get("range", (-math.inf, math.inf))
    lo_f = lo if math.isfinite(lo) else -1e6
    hi_f = hi if math.isfinite(hi) else 1e6
    num = st.one_of(st.floats(lo_f, hi_f), st.sampled_from([lo_f, hi_f]),
                    st.floats(allow_nan=True, allow_infinity=True))
    if kind == "bool":
        return st.booleans()
    if kind == "int":
        return st.integers(int(max(lo_f, -1e6)), int(min(hi_f, 1e6)))
    if kind == "float":
        return num
    if kind == "str":
        return st.sampled_from(meta["choices"]) if meta.get("choices") else \
            st.text(alphabet="abc_-.0", max_size=8)
    if kind == "list":
        n = meta.get("length")
        return st.lists(num, min_size=n or 0, max_size=n or 36)
    return values


def _one_line_error(exc: ScenarioError):
    event("ScenarioError")
    msg = str(exc)
    assert "\n" not in msg and msg.strip() == msg and len(msg) < 2000, msg


def _check_scenario(s: Scenario):
    # Every number of a valid scenario is finite.
    event("valid")
    def walk(v):
        if isinstance(v, dict):
            for x in v.values():
                walk(x)
        elif isinstance(v, list):
            for x in v:
                walk(x)
        elif isinstance(v, float):
            assert math.isfinite(v)

    walk(dataclasses.asdict(s))


def _nested(dotted: str, value) -> dict:
    out: dict = {}
    node = out
    parts = dotted.split(".")
    for p in parts[:-1]:
        node[p] = {}
        node = node[p]
    node[parts[-1]] = value
    return out


@pytest.mark.slow
@settings(max_examples=250, **SETTINGS)
@given(doc=st.dictionaries(st.one_of(st.sampled_from(NAMES), st.text(max_size=8)), values,
                           max_size=6))
def test_arbitrary_mappings(doc):
    try:
        _check_scenario(scenario_from_data(copy.deepcopy(doc)))
    except ScenarioError as exc:
        _one_line_error(exc)


@settings(max_examples=300, **SETTINGS)
@given(data=st.data(), key=st.sampled_from(KEYS))
def test_one_key_of_a_valid_scenario_mutated(data, key):
    value = data.draw(st.one_of(_typed(key), values))
    try:
        _check_scenario(scenario_from_data(_nested(key, value)))
    except ScenarioError as exc:
        _one_line_error(exc)


@settings(max_examples=150, **SETTINGS)
@given(doc=values)
def test_arbitrary_yaml_documents_from_a_file(doc, tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(doc, allow_unicode=True))
    try:
        _check_scenario(load_scenario(p))
    except ScenarioError as exc:
        _one_line_error(exc)


YAML_PIECES = st.sampled_from([
    "name: a\n", "module:\n", "  mass: 1e3\n", "  inertia: [1, 2, .inf]\n", "&a ", "*a",
    "<<: *a\n", "!!python/name:os.system", "!tag ", "[", "]", "{", "}", ": ", "- ", "\t",
    "\n", "---\n", "...\n", "? ", "'", '"', "\\", "\x00", "\ufeff", "#", "%YAML 1.1\n",
    "seed: 1.5\n", "ramp:\n  length: 18\n  length: 19\n", ".nan", "1e400", "~", "|\n",
])


@settings(max_examples=200, **SETTINGS)
@given(pieces=st.lists(st.one_of(YAML_PIECES, st.text(max_size=5)), max_size=30))
def test_arbitrary_yaml_text(pieces, tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("".join(pieces), encoding="utf-8", errors="surrogatepass")
    try:
        _check_scenario(load_scenario(p))
    except ScenarioError as exc:
        _one_line_error(exc)


@settings(max_examples=300, **SETTINGS)
@given(text=st.one_of(st.text(max_size=40),
                      st.builds(lambda k, v: f"{k}={v}", st.sampled_from(KEYS),
                                st.one_of(st.text(max_size=20), YAML_PIECES,
                                          numbers.map(repr)))))
def test_the_set_parser(text):
    try:
        parse_override(text)
    except ScenarioError as exc:
        _one_line_error(exc)
    try:
        _check_scenario(scenario_from_data({}, overrides=[text]))
    except ScenarioError as exc:
        _one_line_error(exc)


def _fields(cls=Scenario, prefix=""):
    for f in dataclasses.fields(cls):
        tp = typing.get_type_hints(cls)[f.name]
        if dataclasses.is_dataclass(tp):
            yield from _fields(tp, prefix + f.name + ".")
        else:
            yield prefix + f.name


@settings(max_examples=200, **SETTINGS)
@given(data=st.data(), key=st.sampled_from(list(_fields())))
def test_a_scenario_object_changed_in_python(data, key):
    # What run_launch checks before anything reaches Drake.
    value = data.draw(st.one_of(_typed(key), values))
    s = Scenario()
    node = s
    *path, last = key.split(".")
    for p in path:
        node = getattr(node, p)
    setattr(node, last, value)
    try:
        _check_scenario(validate_scenario(s))
    except ScenarioError as exc:
        _one_line_error(exc)


TOKENS = st.one_of(st.sampled_from(["0", "1", "-1", "0.5", "8", "nan", "inf", "-inf", "1e300",
                                    "", "abc", " 2 ", "1e-9", "360", "40", "0.1", '"1"']),
                   st.floats(allow_nan=True, allow_infinity=True).map(repr))
COMPONENT_COLS = ["amplitude_m", "period_s", "frequency_hz", "phase_deg", "direction_deg"]
RECORD_COLS = ["time_s", "elevation_m"]
RAO_COLS = ["direction_deg", "period_s", "frequency_rad_s"] + [
    f"{d}_{q}" for d in ("surge", "sway", "heave", "roll", "pitch", "yaw")
    for q in ("amp", "phase_deg")]


def _csv(columns):
    header = st.lists(st.sampled_from([*columns, "x"]), min_size=0, max_size=len(columns) + 1)

    def rows(h):
        n = max(len(h), 1)
        row = st.lists(TOKENS, min_size=max(n - 1, 0), max_size=n + 1).map(",".join)
        return st.lists(row, max_size=12).map(
            lambda rs: ",".join(h) + "\n" + "".join(r + "\n" for r in rs))

    return st.one_of(header.flatmap(rows),
                     st.just(",".join(columns)).flatmap(
                         lambda h: st.lists(st.lists(TOKENS, min_size=len(columns),
                                                     max_size=len(columns)).map(",".join),
                                            max_size=12).map(
                             lambda rs: h + "\n" + "".join(r + "\n" for r in rs))))


def _value(lo, hi):
    """A value in [lo, hi] (as text) most of the time, else any token."""
    good = st.floats(lo, hi, allow_nan=False).map(repr)
    return st.integers(0, 19).flatmap(lambda i: TOKENS if i == 0 else good)


def _component_rows():
    row = st.tuples(_value(0, 15), _value(0.6, 40), _value(-1e4, 1e4), _value(-360, 360))
    return st.lists(row.map(",".join), min_size=1, max_size=10).map(
        lambda rs: "amplitude_m,period_s,phase_deg,direction_deg\n"
        + "".join(r + "\n" for r in rs))


def _rao_grid():
    amp = [_value(0, 2), _value(-180, 180)] * 6

    def table(dirs, pers):
        rows = st.tuples(*[st.tuples(*amp).map(",".join) for _ in range(len(dirs) * len(pers))])
        pairs = [f"{d},{t}" for d in dirs for t in pers]
        return rows.map(lambda rs: ",".join(RAO_COLS[:2] + RAO_COLS[3:]) + "\n" + "".join(
            f"{p},{r}\n" for p, r in zip(pairs, rs, strict=True)))

    return st.tuples(st.sets(st.sampled_from([0, 30, 90, 150, 180, 270]), min_size=1,
                             max_size=3).map(sorted),
                     st.sets(st.sampled_from([4, 6, 8, 12, 20]), min_size=1,
                             max_size=3).map(sorted)).flatmap(lambda dp: table(*dp))


def _check_arrays(*arrays):
    event("valid")
    for a in arrays:
        assert np.all(np.isfinite(np.asarray(a)))


@settings(max_examples=200, **SETTINGS)
@given(text=st.one_of(_csv(COMPONENT_COLS), _component_rows()))
def test_component_table_reader(text, tmp_path):
    p = tmp_path / "c.csv"
    p.write_text(text)
    try:
        a, w, ph, be = sea_states.table_components(p)
        _check_arrays(a, w, ph, be)
        assert a.size >= 1 and np.all(w > 0)
    except ScenarioError as exc:
        _one_line_error(exc)


def _record_text():
    uniform = st.builds(
        lambda dt, z: "time_s,elevation_m\n" + "".join(f"{i * dt!r},{v}\n"
                                                       for i, v in enumerate(z)),
        st.sampled_from([0.1, 0.5, 1.0, -0.5, 0.0]),
        st.lists(st.one_of(st.floats(-30, 30).map(repr), _value(-30, 30)), min_size=6,
                 max_size=20))
    return st.one_of(uniform, _csv(RECORD_COLS))


@settings(max_examples=200, **SETTINGS)
@given(text=_record_text())
def test_elevation_record_reader(text, tmp_path):
    p = tmp_path / "r.csv"
    p.write_text(text)
    try:
        a, w, ph, be = sea_states.record_components(p, 0.0, 50)
        _check_arrays(a, w, ph, be)
        assert a.size >= 1  # a NaN never becomes still water
    except ScenarioError as exc:
        _one_line_error(exc)


@pytest.mark.slow
@settings(max_examples=200, **SETTINGS)
@given(text=st.one_of(_csv(RAO_COLS), _rao_grid()))
def test_rao_table_reader(text, tmp_path):
    p = tmp_path / "rao.csv"
    p.write_text(text)
    try:
        t = read_rao_table(p)
        _check_arrays(t.directions, t.periods, t.H.real, t.H.imag)
        _check_arrays(t([5.0, 8.0], [0.0, 200.0]).real)
    except ScenarioError as exc:
        _one_line_error(exc)
