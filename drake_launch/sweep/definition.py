"""The sweep file: its dataclasses, validation, and expansion into launches.

A sweep file is YAML (base `scenario`, optional `name`, fixed `set` overrides, a `grid` or a
seeded `monte_carlo` set, `seeds`, `output`), read into `SweepFile` with
`pydrake.common.yaml.yaml_load_typed` after a structural check; every problem is a
`ScenarioError` naming the sweep file and the key. Keys are scenario keys as dotted paths
(``module.mass``) or one list element (``module.center_of_mass[0]``); every swept value is
checked against the scenario schema on load.

Launch order: grid keys in file order, the first varying slowest, seeds innermost; Monte
Carlo samples drawn with `numpy.random.default_rng(seed)`, parameter by parameter in file
order. A launch's id is the first 16 hex digits of the SHA-256 of its resolved overrides;
the sweep's hash covers the base scenario, the ordered launch ids and `keep_timeseries`.
Theory: docs/sweeps.md.
"""

import copy
import dataclasses
import hashlib
import itertools
import json
import math
import re
import typing
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump, yaml_load_typed

from drake_launch.errors import ScenarioError
from drake_launch.scenario.keys import as_number, set_path, walk
from drake_launch.scenario.load import (
    check_raw,
    check_run_name,
    check_string,
    dump_scenario,
    read_yaml_file,
    scenario_from_data,
    short_repr,
)
from drake_launch.scenario.schema import Scenario

# No `from __future__ import annotations` here: pydrake's yaml_load_typed reads the field
# types of these dataclasses at run time.

#: A value of a scenario key: a list of numbers, a number, a bool, a string, or null (an
#: optional key's "none", e.g. ramp.lock_angle_deg or environment.water_depth).
Value = list[float] | float | int | bool | str | None

MAX_LAUNCHES = 100_000
SEED_RANGE = (0, 2**32 - 1)
FORMAT_VERSION = 1


@dataclasses.dataclass
class Range:
    """start, start + step, ... up to stop inclusive (stop reached within 1e-9 steps)."""

    start: float = 0.0
    stop: float = 0.0
    step: float = 0.0


@dataclasses.dataclass
class GridAxis:
    """One grid key: a list of values (in the file: the list itself) or a `Range` (in the
    file: the mapping ``{start, stop, step}``)."""

    values: list[Value] = dataclasses.field(default_factory=list)
    range: Range | None = None


@dataclasses.dataclass
class Distribution:
    """Exactly one of uniform [lo, hi], log_uniform [lo, hi] (lo > 0), normal [mean, sd]
    (clipped to `clip` [lo, hi], default the key's schema range) or choice [v, ...]."""

    uniform: list[float] | None = None
    log_uniform: list[float] | None = None
    normal: list[float] | None = None
    choice: list[Value] | None = None
    clip: list[float] | None = None


@dataclasses.dataclass
class MonteCarlo:
    count: int = 0
    seed: int = 0
    parameters: dict[str, Distribution] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass
class Seeds:
    """Wave seeds (the scenario's `seed`): `count` seeds from the base scenario's, or
    the listed `values`."""

    count: int | None = None
    values: list[int] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class SweepOutput:
    keep_timeseries: bool = False


@dataclasses.dataclass
class SweepFile:
    scenario: str = ""
    name: str = ""
    description: str = ""
    set: dict[str, Value] = dataclasses.field(default_factory=dict)
    grid: dict[str, GridAxis] = dataclasses.field(default_factory=dict)
    monte_carlo: MonteCarlo | None = None
    seeds: Seeds | None = None
    output: SweepOutput = dataclasses.field(default_factory=SweepOutput)


@dataclasses.dataclass
class Launch:
    """One launch of a sweep.

    Attributes:
        index: its position in the sweep (the table's row order).
        launch_id: 16 hex digits, stable across runs (resume, file names).
        params: swept key (as written in the sweep file) -> value.
        seed: the scenario's wave seed.
        overrides: dotted scenario path -> value, everything applied over the base
            scenario file (the fixed `set`, the swept values, the seed).
        sample: the Monte Carlo sample number (None for a grid).
    """

    index: int
    launch_id: str
    params: dict
    seed: int
    overrides: dict
    sample: int | None = None


@dataclasses.dataclass(frozen=True)
class KeyInfo:
    """A scenario key as a sweep names it: dotted ``path``, optional list ``index``."""

    key: str
    path: str
    index: int | None
    kind: str
    optional: bool
    meta: typing.Mapping

    @property
    def numeric(self) -> bool:
        return self.kind in ("int", "float") or (self.kind == "list" and self.index is not None)


_KEY_RE = re.compile(r"^([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)(?:\[(\d+)\])?$")


def key_info(key: str, source: str, where: str = "") -> KeyInfo:
    """Look ``key`` up in the scenario schema (ScenarioError naming ``where + key``)."""
    m = _KEY_RE.match(key.strip()) if isinstance(key, str) else None
    if m is None:
        raise ScenarioError(source, f"{where}{key}",
                            "a scenario key is a dotted path, optionally with a list index, "
                            "e.g. waves.spectrum.hs or module.center_of_mass[0]")
    path, index = m.group(1), m.group(2)
    parts = path.split(".")
    for step in walk(path):
        i, fields, kind = step.i, step.fields, step.kind
        if kind is None:
            here = ".".join(parts[:i])
            raise ScenarioError(source, f"{where}{key}",
                                f"unknown scenario key{' in ' + here if here else ''}; "
                                f"allowed here: {', '.join(fields)}")
        optional = step.optional
        if i < len(parts) - 1:
            if kind != "section":
                raise ScenarioError(source, f"{where}{key}",
                                    f"'{'.'.join(parts[:i + 1])}' is a value, not a section")
        elif kind == "section":
            raise ScenarioError(source, f"{where}{key}",
                                "is a section: sweep one of its keys")
    meta = fields[parts[-1]].metadata
    if index is not None:
        if kind != "list":
            raise ScenarioError(source, f"{where}{key}", "an index needs a list key")
        n = meta.get("length")
        if n is not None and int(index) >= n:
            raise ScenarioError(source, f"{where}{key}",
                                f"index {index} is out of range: the list has {n} values")
    return KeyInfo(key.strip(), path, None if index is None else int(index), kind, optional,
                   meta)


def _coerce(info: KeyInfo, v):
    """The value in the key's type (float keys hold floats, int keys ints); anything
    else is left for the schema check to refuse."""
    if info.numeric:
        v = as_number(v)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            return v
        if info.kind == "int" and float(v).is_integer():
            return int(v)
        return float(v) if info.kind != "int" else v
    if info.kind == "list" and isinstance(v, list):
        return [as_number(x) if not isinstance(x, bool) else x for x in v]
    return v


def _nested(path: str, value) -> dict:
    out: dict = {}
    node = out
    parts = path.split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {})
    node[parts[-1]] = value
    return out


def _get_path(s: Scenario, path: str):
    obj = s
    for p in path.split("."):
        obj = getattr(obj, p)
    return obj


def _merge(into: dict, info: KeyInfo, value, base: Scenario):
    """Put ``value`` for ``info`` into the override mapping ``into`` (path -> value); a list
    element starts from the list already there or the base scenario's."""
    if info.index is None:
        into[info.path] = value
        return
    lst = list(into[info.path] if info.path in into else _get_path(base, info.path))
    if info.index >= len(lst):
        raise ScenarioError("", info.key,
                            f"index {info.index} is out of range: the list has {len(lst)} "
                            "values")
    lst[info.index] = value
    into[info.path] = lst


def _check_value(info: KeyInfo, value, base: Scenario, source: str, where: str):
    """Check one value of ``info`` against the schema; returns it coerced."""
    value = _coerce(info, value)
    if info.index is not None:
        lst = list(_get_path(base, info.path))
        if info.index >= len(lst):
            raise ScenarioError(source, f"{where}{info.key}",
                                f"index {info.index} is out of range: the base scenario's "
                                f"list has {len(lst)} values")
        lst[info.index] = value
        probe = _nested(info.path, lst)
    else:
        probe = _nested(info.path, copy.deepcopy(value))
    try:
        check_raw(probe, prefix=where, source=source)
    except ScenarioError as exc:
        raise ScenarioError(source, f"{where}{info.key}" if info.index is not None else exc.key,
                            exc.problem) from None
    return value


def _canonical(x) -> str:
    return json.dumps(x, sort_keys=True, separators=(",", ":"), allow_nan=True)


def launch_id(overrides: dict, sample: int | None = None) -> str:
    """16 hex digits of SHA-256 over the canonical JSON of the resolved overrides."""
    payload = {"overrides": overrides}
    if sample is not None:
        payload["sample"] = sample
    return hashlib.sha256(_canonical(payload).encode()).hexdigest()[:16]


@dataclasses.dataclass
class Sweep:
    """A loaded, validated sweep.

    Attributes:
        path: the sweep file.
        spec: its typed content.
        name: `spec.name` or the file's stem.
        base_path: the base scenario file.
        base_data: the base scenario's raw YAML mapping.
        base: the base scenario with the fixed overrides (`set`) applied.
        parameters: the swept keys in file order (the seed excluded).
        seeds: the wave seeds (None when the seed is not swept).
        launches: every launch, in order.
        shape: the number of values of each grid key (empty otherwise).
        sweep_hash: SHA-256 of the resolved sweep (resume compares it).
    """

    path: Path
    spec: SweepFile
    name: str
    base_path: Path
    base_data: dict
    base: Scenario
    parameters: list[str]
    seeds: list[int] | None
    launches: list[Launch]
    shape: tuple
    sweep_hash: str

    @property
    def keep_timeseries(self) -> bool:
        return self.spec.output.keep_timeseries

    def scenario(self, launch: Launch) -> Scenario:
        """The launch's scenario, resolved and validated by the scenario loader.

        Raises:
            ScenarioError: the combination is refused (the launch's "bad input").
        """
        data = copy.deepcopy(self.base_data)
        for path, value in launch.overrides.items():
            set_path(data, path, copy.deepcopy(value))
        return scenario_from_data(data, source=f"{self.path} (launch {launch.launch_id})",
                                  base_dir=self.base_path.parent)

    def describe(self) -> str:
        """'name: N launches (grid 4 x 4 x 3 seeds)'."""
        if self.spec.grid:
            kind = "grid " + " x ".join(str(n) for n in self.shape)
        elif self.spec.monte_carlo is not None:
            kind = f"Monte Carlo, {self.spec.monte_carlo.count} samples"
        else:
            kind = "one point"
        seeds = f" x {len(self.seeds)} seeds" if self.seeds else ""
        return f"{self.name}: {len(self.launches)} launches ({kind}{seeds})"

    def manifest(self) -> dict:
        """What sweep.json and the table's metadata record."""
        return {
            "format_version": FORMAT_VERSION,
            "name": self.name,
            "description": self.spec.description,
            "sweep_file": str(self.path),
            "base_scenario": str(self.base_path),
            "sweep_hash": self.sweep_hash,
            "num_launches": len(self.launches),
            "parameters": list(self.parameters),
            "seeds": self.seeds,
            "fixed": {k: v for k, v in self.spec.set.items()},
            "keep_timeseries": self.keep_timeseries,
        }


# --- structural check of the raw file --------------------------------------------------

_TOP = [f.name for f in dataclasses.fields(SweepFile)]
_DISTS = ("uniform", "log_uniform", "normal", "choice")


def _need_mapping(v, src, key, what="a mapping"):
    if not isinstance(v, dict):
        raise ScenarioError(src, key, f"expected {what}, got {v!r}")


def _need_int(v, src, key, lo=None, hi=None):
    v = as_number(v)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not float(v).is_integer():
        raise ScenarioError(src, key, f"expected an integer, got {v!r}")
    v = int(v)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        rng = f"[{lo}, {hi}]" if hi is not None else f">= {lo}"
        raise ScenarioError(src, key, f"value {v} is outside the allowed range {rng}")
    return v


def _need_numbers(v, src, key, n):
    if not isinstance(v, list) or len(v) != n:
        raise ScenarioError(src, key, f"expected a list of {n} numbers, got {v!r}")
    out = []
    for x in v:
        x = as_number(x)
        if isinstance(x, bool) or not isinstance(x, (int, float)) or math.isnan(float(x)):
            raise ScenarioError(src, key, f"expected numbers, got {x!r}")
        out.append(float(x))
    return out


def _need_value(v, src, key):
    """``v`` is a value of one scenario key as `Value` holds it: a number, a bool, a
    string, null, or a list of numbers (a section or a nested list is refused here, not
    left to the typed loader's message without a key)."""
    if isinstance(v, dict):
        inner = next(iter(v.items()), None)
        eg = (f" ({key.split('.', 1)[-1]}.{inner[0]}: {short_repr(inner[1])})"
              if inner is not None else "")
        raise ScenarioError(src, key, f"a section ({short_repr(v)}) is not a value here: "
                            f"give its keys one by one as dotted keys{eg}, each with "
                            "one value")
    if isinstance(v, list):
        for i, x in enumerate(v):
            x = as_number(x)
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise ScenarioError(src, f"{key}[{i}]", "a list value holds numbers only, "
                                    f"got {short_repr(x)}")


def _normalise(raw, src) -> dict:
    """Check the file's structure and bring it to the shape of `SweepFile`."""
    _need_mapping(raw, src, "<top level>", "a mapping of keys")
    for k in raw:
        if k not in _TOP:
            raise ScenarioError(src, str(k), f"unknown key; allowed here: {', '.join(_TOP)}")
    out = {}
    if not isinstance(raw.get("scenario"), str) or not raw["scenario"].strip():
        raise ScenarioError(src, "scenario", "the base scenario file is required (a path "
                            "relative to the sweep file)")
    out["scenario"] = raw["scenario"]
    for k in ("name", "description"):
        if raw.get(k) is not None:
            if not isinstance(raw[k], str):
                raise ScenarioError(src, k, f"expected a string, got {raw[k]!r}")
            check_string(raw[k], k, src)
            if k == "name":  # as a scenario's name: it names the folder runs/<name>_sweep
                check_run_name(raw[k], k, src, folder="runs/<name>_sweep")
            out[k] = raw[k]
    if raw.get("set") is not None:
        _need_mapping(raw["set"], src, "set", "a mapping of scenario key -> value")
        for k, v in raw["set"].items():
            _need_value(v, src, f"set.{k}")
        out["set"] = dict(raw["set"])
    if raw.get("grid") is not None and raw.get("monte_carlo") is not None:
        raise ScenarioError(src, "grid", "give either grid or monte_carlo, not both")
    if "grid" in raw:
        g = raw["grid"]
        _need_mapping(g, src, "grid", "a mapping of scenario key -> list of values or "
                      "{start, stop, step}")
        if not g:
            raise ScenarioError(src, "grid", "empty grid: give at least one key")
        out["grid"] = {}
        for k, v in g.items():
            key = f"grid.{k}"
            if isinstance(v, list):
                if not v:
                    raise ScenarioError(src, key, "empty list of values")
                for x in v:
                    _need_value(x, src, key)
                out["grid"][k] = {"values": v}
            elif isinstance(v, dict):
                if set(v) != {"start", "stop", "step"}:
                    raise ScenarioError(src, key, "a range is {start, stop, step}; got keys "
                                        f"{', '.join(map(str, v)) or 'none'}")
                a, b, c = (as_number(v[x]) for x in ("start", "stop", "step"))
                for name, x in zip(("start", "stop", "step"), (a, b, c), strict=True):
                    if isinstance(x, bool) or not isinstance(x, (int, float)) \
                            or not math.isfinite(x):
                        raise ScenarioError(src, f"{key}.{name}", f"expected a number, got {x!r}")
                if not (c > 0 and b >= a):
                    raise ScenarioError(src, key, f"a range needs step > 0 and stop >= start "
                                        f"(got start {a:g}, stop {b:g}, step {c:g})")
                if (b - a) / c > MAX_LAUNCHES:
                    raise ScenarioError(src, key, f"more than {MAX_LAUNCHES} values")
                out["grid"][k] = {"range": {"start": float(a), "stop": float(b),
                                            "step": float(c)}}
            else:
                raise ScenarioError(src, key, "expected a list of values or {start, stop, "
                                    f"step}}, got {v!r}")
    if raw.get("monte_carlo") is not None:
        mc = raw["monte_carlo"]
        _need_mapping(mc, src, "monte_carlo", "a mapping with count, seed, parameters")
        for k in mc:
            if k not in ("count", "seed", "parameters"):
                raise ScenarioError(src, f"monte_carlo.{k}",
                                    "unknown key; allowed here: count, seed, parameters")
        for k in ("count", "parameters"):
            if k not in mc:
                raise ScenarioError(src, f"monte_carlo.{k}", "is required")
        count = _need_int(mc["count"], src, "monte_carlo.count", 1, MAX_LAUNCHES)
        seed = _need_int(mc.get("seed", 0), src, "monte_carlo.seed", *SEED_RANGE)
        params = mc["parameters"]
        _need_mapping(params, src, "monte_carlo.parameters",
                      "a mapping of scenario key -> distribution")
        if not params:
            raise ScenarioError(src, "monte_carlo.parameters", "empty: give at least one key")
        norm = {}
        for k, d in params.items():
            key = f"monte_carlo.parameters.{k}"
            _need_mapping(d, src, key, "a distribution: {uniform: [lo, hi]}, {log_uniform: "
                          "[lo, hi]}, {normal: [mean, sd]} or {choice: [v, ...]}")
            kinds = [x for x in d if x in _DISTS]
            for x in d:
                if x not in (*_DISTS, "clip"):
                    raise ScenarioError(src, f"{key}.{x}", "unknown key; allowed here: "
                                        f"{', '.join(_DISTS)}, clip")
            if len(kinds) != 1:
                raise ScenarioError(src, key, "give exactly one of: " + ", ".join(_DISTS))
            kind = kinds[0]
            nd = {}
            if kind == "choice":
                if not isinstance(d["choice"], list) or not d["choice"]:
                    raise ScenarioError(src, f"{key}.choice", "expected a non-empty list")
                for x in d["choice"]:
                    _need_value(x, src, f"{key}.choice")
                nd["choice"] = d["choice"]
            else:
                a, b = _need_numbers(d[kind], src, f"{key}.{kind}", 2)
                if kind == "normal" and not b >= 0:
                    raise ScenarioError(src, f"{key}.normal", "the standard deviation must "
                                        f"be >= 0, got {b:g}")
                if kind != "normal" and not b > a:
                    raise ScenarioError(src, f"{key}.{kind}", f"needs lo < hi, got [{a:g}, "
                                        f"{b:g}]")
                if kind == "log_uniform" and not a > 0:
                    raise ScenarioError(src, f"{key}.log_uniform", f"needs lo > 0, got {a:g}")
                nd[kind] = [a, b]
            if d.get("clip") is not None:
                if kind != "normal":
                    raise ScenarioError(src, f"{key}.clip", "clip goes with normal only")
                lo, hi = _need_numbers(d["clip"], src, f"{key}.clip", 2)
                if not hi >= lo:
                    raise ScenarioError(src, f"{key}.clip", f"needs lo <= hi, got [{lo:g}, "
                                        f"{hi:g}]")
                nd["clip"] = [lo, hi]
            norm[k] = nd
        out["monte_carlo"] = {"count": count, "seed": seed, "parameters": norm}
    if raw.get("seeds") is not None:
        s = raw["seeds"]
        if isinstance(s, list):
            if not s:
                raise ScenarioError(src, "seeds", "empty list of seeds")
            vals = [_need_int(x, src, "seeds", *SEED_RANGE) for x in s]
            if len(set(vals)) != len(vals):
                raise ScenarioError(src, "seeds", "duplicate seeds")
            out["seeds"] = {"values": vals}
        elif isinstance(s, dict):
            if set(s) not in ({"count"}, {"values"}):
                raise ScenarioError(src, "seeds", "expected a count, a list of seeds, "
                                    "{count: N} or {values: [...]}")
            return _normalise({**raw, "seeds": s.get("values", s.get("count"))}, src)
        else:
            out["seeds"] = {"count": _need_int(s, src, "seeds", 1, MAX_LAUNCHES)}
    if raw.get("output") is not None:
        o = raw["output"]
        _need_mapping(o, src, "output", "a mapping")
        for k, v in o.items():
            if k != "keep_timeseries":
                raise ScenarioError(src, f"output.{k}", "unknown key; allowed here: "
                                    "keep_timeseries")
            if not isinstance(v, bool):
                raise ScenarioError(src, "output.keep_timeseries",
                                    f"expected true or false, got {v!r}")
        out["output"] = dict(o)
    return out


# --- loading and expansion ---------------------------------------------------------------

def _grid_values(info: KeyInfo, axis: GridAxis, base, src) -> list:
    where = "grid."
    if axis.range is not None:
        a, b, c = axis.range.start, axis.range.stop, axis.range.step
        n = int(math.floor((b - a) / c + 1e-9)) + 1
        raw = np.round(a + c * np.arange(n), 10).tolist()
        if not info.numeric:
            raise ScenarioError(src, f"{where}{info.key}",
                                f"a range needs a number key; this one is {info.kind}")
    else:
        raw = list(axis.values)
    vals = [_check_value(info, v, base, src, where) for v in raw]
    seen = set()
    for v in vals:
        c = _canonical(v)
        if c in seen:
            raise ScenarioError(src, f"{where}{info.key}", f"duplicate value {v!r}")
        seen.add(c)
    return vals


def _sample(info: KeyInfo, d: Distribution, count: int, rng, base, src) -> list:
    """``count`` values of one Monte Carlo parameter (numpy Generator ``rng``)."""
    where = f"monte_carlo.parameters.{info.key}"
    if d.choice is not None:
        vals = [_check_value(info, v, base, src, "monte_carlo.parameters.") for v in d.choice]
        return [vals[i] for i in rng.integers(0, len(vals), count)]
    if not info.numeric:
        raise ScenarioError(src, where, f"a {info.kind} key takes choice only")
    kind = next(k for k in ("uniform", "log_uniform", "normal") if getattr(d, k) is not None)
    a, b = getattr(d, kind)
    is_int = info.kind == "int"

    def check(v, what):
        try:
            return _check_value(info, v, base, src, "monte_carlo.parameters.")
        except ScenarioError as exc:
            raise ScenarioError(src, f"{where}.{kind}", f"{what}: {exc.problem}") from None

    if kind in ("uniform", "log_uniform"):
        check(int(a) if is_int and float(a).is_integer() else a, "lo")
        check(int(b) if is_int and float(b).is_integer() else b, "hi")
        if is_int:
            if kind == "log_uniform" or not (float(a).is_integer() and float(b).is_integer()):
                raise ScenarioError(src, f"{where}.{kind}", "an integer key takes uniform "
                                    "with integer bounds (drawn inclusive)")
            return [int(x) for x in rng.integers(int(a), int(b) + 1, count)]
        x = rng.uniform(a, b, count) if kind == "uniform" else \
            np.exp(rng.uniform(math.log(a), math.log(b), count))
        return [float(v) for v in x]
    check(a, "mean")
    lo, hi = info.meta.get("range", (-math.inf, math.inf))
    if d.clip is not None:
        check(d.clip[0], "clip lo")
        check(d.clip[1], "clip hi")
        lo, hi = d.clip
    if info.meta.get("lo_open") and d.clip is None:
        lo = math.nextafter(lo, math.inf)
    x = np.clip(rng.normal(a, b, count), lo, hi)
    if is_int:
        x = np.clip(np.rint(x), math.ceil(lo), math.floor(hi))
        return [int(v) for v in x]
    return [float(v) for v in x]


def _swept_keys(spec: SweepFile) -> list[str]:
    if spec.grid:
        return list(spec.grid)
    if spec.monte_carlo is not None:
        return list(spec.monte_carlo.parameters)
    return []


def load_sweep(path: str | Path) -> Sweep:
    """Load, check and expand a sweep file.

    Raises:
        ScenarioError: naming the sweep file (or the base scenario) and the key.
    """
    p = Path(path)
    src = str(p)
    # The scenario files' reader: a folder or a missing file named as such, UTF-8, size,
    # no duplicate key, aliases bounded.
    raw = read_yaml_file(p, kind="sweep")
    norm = _normalise({} if raw is None else raw, src)
    try:
        spec = yaml_load_typed(schema=SweepFile, data=yaml_dump(norm))
    except Exception as exc:  # the structure was checked; anything left is reported plainly
        raise ScenarioError(src, "<top level>", str(exc)) from None
    # yaml_dump sorts keys: restore the file's order (launch order, plot axes).
    spec.set = {k: spec.set[k] for k in norm.get("set", {})}
    spec.grid = {k: spec.grid[k] for k in norm.get("grid", {})}
    if spec.monte_carlo is not None:
        spec.monte_carlo.parameters = {k: spec.monte_carlo.parameters[k]
                                       for k in norm["monte_carlo"]["parameters"]}

    base_path = (p.parent / spec.scenario).resolve()
    if not base_path.is_file():
        what = "is a folder" if base_path.is_dir() else "not found"
        raise ScenarioError(src, "scenario", f"base scenario file {what}: {base_path}")
    base_data = read_yaml_file(base_path) or {}
    base0 = scenario_from_data(copy.deepcopy(base_data), source=str(base_path),
                               base_dir=base_path.parent)

    swept = _swept_keys(spec)
    infos = {k: key_info(k, src, "grid." if spec.grid else "monte_carlo.parameters.")
             for k in swept}
    fixed: dict = {}
    fixed_paths = set()
    for k, v in spec.set.items():
        info = key_info(k, src, "set.")
        v = _check_value(info, v, base0, src, "set.")
        _merge(fixed, info, v, base0)
        fixed_paths.add(info.key)
    paths = {}
    for k, info in infos.items():
        if info.key in fixed_paths or info.path in fixed_paths:
            raise ScenarioError(src, k, "is both fixed (set) and swept")
        other = paths.get(info.path)
        if other is not None and (other.index is None or info.index is None):
            raise ScenarioError(src, k, f"sweeps the same list as '{other.key}'")
        paths[info.path] = info
    data = copy.deepcopy(base_data)
    for path_, value in fixed.items():
        set_path(data, path_, copy.deepcopy(value))
    base = scenario_from_data(data, source=f"{src} (base scenario with set)",
                              base_dir=base_path.parent)

    if spec.seeds is not None and "seed" in infos:
        raise ScenarioError(src, "seeds", "the seed is also a swept key: sweep it in one place")
    seeds = None
    if spec.seeds is not None:
        if spec.seeds.count is not None:
            seeds = [base.seed + i for i in range(spec.seeds.count)]
            if seeds[-1] > SEED_RANGE[1]:
                raise ScenarioError(src, "seeds", f"seeds {seeds[0]}..{seeds[-1]} pass "
                                    f"{SEED_RANGE[1]}")
        else:
            seeds = list(spec.seeds.values)

    if spec.grid:
        axes = [_grid_values(infos[k], spec.grid[k], base, src) for k in swept]
        points = [(dict(zip(swept, combo, strict=True)), None)
                  for combo in itertools.product(*axes)]
    elif spec.monte_carlo is not None:
        mc = spec.monte_carlo
        rng = np.random.default_rng(mc.seed)
        cols = {k: _sample(infos[k], mc.parameters[k], mc.count, rng, base, src)
                for k in swept}
        points = [({k: cols[k][j] for k in swept}, j) for j in range(mc.count)]
    else:
        points = [({}, None)]
    n = len(points) * (len(seeds) if seeds else 1)
    if n > MAX_LAUNCHES:
        raise ScenarioError(src, "<top level>", f"{n} launches: more than {MAX_LAUNCHES}")

    launches = []
    seen = set()
    for params, sample in points:
        for seed in (seeds or [None]):
            ov = dict(fixed)
            for k, v in params.items():
                _merge(ov, infos[k], v, base)
            if seed is not None:
                ov["seed"] = seed
            lid = launch_id(ov, sample)
            if lid in seen:  # grid values are distinct, so only a hash collision lands here
                raise ScenarioError(src, "<top level>", f"two launches share the id {lid}")
            seen.add(lid)
            launches.append(Launch(index=len(launches), launch_id=lid, params=dict(params),
                                   seed=int(ov.get("seed", base.seed)), overrides=ov,
                                   sample=sample))
    sweep_hash = hashlib.sha256(_canonical({
        "format": FORMAT_VERSION,
        "base": dump_scenario(base),
        "keep_timeseries": spec.output.keep_timeseries,
        "launches": [launch.launch_id for launch in launches],
    }).encode()).hexdigest()
    return Sweep(path=p, spec=spec, name=spec.name or p.stem, base_path=base_path,
                 base_data=base_data, base=base, parameters=[k for k in swept if k != "seed"],
                 seeds=seeds, launches=launches,
                 shape=tuple(len(a) for a in axes) if spec.grid else (),
                 sweep_hash=sweep_hash)
