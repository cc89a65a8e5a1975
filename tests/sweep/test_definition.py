"""Sweep files: expansion (grid order, ranges, list elements, seeds), Monte Carlo sampling
(reproducible, inside its bounds, clipped to the schema range, integers inclusive), stable
launch ids and sweep hash, and bad files refused with one line (exit 2). No simulation."""

from __future__ import annotations

import numpy as np
import pytest

from drake_launch.cli import main
from drake_launch.errors import ScenarioError
from drake_launch.scenario.load import load_scenario
from drake_launch.sweep.definition import load_sweep
from tests.conftest import SCENARIO1
from tests.sweep.conftest import write_sweep

GRID = """\
set:
  simulation.duration: 0.5
grid:
  initial.ramp_angle_deg: [24, 28]
  contact.friction: {start: 0.02, stop: 0.08, step: 0.03}
  module.center_of_mass[0]: [6.0, 6.6]
seeds: [5, 9]
"""


def test_grid_expansion_order_values_and_overrides(tmp_path):
    sw = load_sweep(write_sweep(tmp_path, GRID))
    assert sw.shape == (2, 3, 2) and sw.seeds == [5, 9]
    assert len(sw.launches) == 2 * 3 * 2 * 2
    first = sw.launches[0]
    # First key slowest, seeds innermost; ints of a float key are floats; the range is
    # inclusive of its stop (0.02 + 2 * 0.03 = 0.08, rounded to 10 digits).
    assert first.params == {"initial.ramp_angle_deg": 24.0, "contact.friction": 0.02,
                            "module.center_of_mass[0]": 6.0}
    assert isinstance(first.params["initial.ramp_angle_deg"], float)
    assert [launch.seed for launch in sw.launches[:4]] == [5, 9, 5, 9]
    assert sorted({launch.params["contact.friction"] for launch in sw.launches}) == \
        [0.02, 0.05, 0.08]
    assert sw.launches[-1].params["initial.ramp_angle_deg"] == 28.0
    # A list element keeps the base scenario's other elements.
    assert first.overrides["module.center_of_mass"] == [6.0, 0.0, 1.09]
    assert first.overrides["simulation.duration"] == 0.5 and first.overrides["seed"] == 5
    # Each launch's scenario is what `--set` gives (the scenario loader's own path).
    s = sw.scenario(sw.launches[7])
    ref = load_scenario(SCENARIO1, [f"{k}={v!r}" for k, v in
                                    sw.launches[7].overrides.items()])
    assert s == ref
    assert len({launch.launch_id for launch in sw.launches}) == len(sw.launches)


def test_ids_and_hash_are_stable_and_follow_the_definition(tmp_path):
    a = load_sweep(write_sweep(tmp_path, GRID, "a.yaml"))
    b = load_sweep(write_sweep(tmp_path, GRID, "b.yaml"))
    assert [x.launch_id for x in a.launches] == [x.launch_id for x in b.launches]
    assert a.sweep_hash == b.sweep_hash
    c = load_sweep(write_sweep(tmp_path, GRID.replace("0.5", "0.6"), "c.yaml"))
    assert c.sweep_hash != a.sweep_hash
    assert not {x.launch_id for x in a.launches} & {x.launch_id for x in c.launches}
    # One more grid value: the old launches keep their ids (what resume relies on).
    d = load_sweep(write_sweep(tmp_path, GRID.replace("[24, 28]", "[24, 28, 30]"), "d.yaml"))
    assert {x.launch_id for x in a.launches} < {x.launch_id for x in d.launches}
    assert d.sweep_hash != a.sweep_hash


MC = """\
monte_carlo:
  count: {count}
  seed: {seed}
  parameters:
    contact.stiffness: {{uniform: [2.5e+6, 2.0e+7]}}
    contact.damping: {{log_uniform: [1.0e+4, 1.6e+5]}}
    contact.friction: {{normal: [0.05, 1.0]}}
    contact.nodes_along: {{uniform: [5, 8]}}
    waves.spectrum.direction_deg: {{choice: [0.0, 30.0, 60.0]}}
{extra}"""


def _mc(tmp_path, count=300, seed=7, extra="", name="mc.yaml"):
    return load_sweep(write_sweep(tmp_path, MC.format(count=count, seed=seed, extra=extra),
                                  name))


def _column(sw, key):
    return np.array([launch.params[key] for launch in sw.launches])


def test_monte_carlo_is_reproducible_and_respects_bounds(tmp_path):
    a, b = _mc(tmp_path, name="a.yaml"), _mc(tmp_path, name="b.yaml")
    assert [x.params for x in a.launches] == [x.params for x in b.launches]
    other = _mc(tmp_path, seed=8, name="c.yaml")
    assert _column(other, "contact.stiffness").tolist() != \
        _column(a, "contact.stiffness").tolist()
    k = _column(a, "contact.stiffness")
    assert k.min() >= 2.5e6 and k.max() <= 2.0e7
    c = _column(a, "contact.damping")
    assert c.min() >= 1e4 and c.max() <= 1.6e5
    # log-uniform: log c uniform, so its median is the geometric mean of the bounds;
    # 300 samples give the median's log within ~0.1 (sd of the sample median of a
    # uniform of width ln 16 = 2.77: 2.77 / (2 sqrt(300)) = 0.08); 0.3 is 3.7 sd.
    assert abs(np.log(np.median(c)) - 0.5 * np.log(1e4 * 1.6e5)) < 0.3
    # normal(0.05, 1.0) is clipped to contact.friction's schema range [0, 2]:
    # P(x < 0) = 0.48 and P(x > 2) = 0.025, so both ends are hit among 300.
    f = _column(a, "contact.friction")
    assert f.min() == 0.0 and f.max() == 2.0 and np.all((f >= 0.0) & (f <= 2.0))
    # Integers: lo..hi inclusive, all four values drawn (miss chance 4 * 0.75^300 ~ 0).
    n = _column(a, "contact.nodes_along")
    assert set(n.tolist()) == {5, 6, 7, 8} and n.dtype.kind == "i"
    assert set(_column(a, "waves.spectrum.direction_deg").tolist()) == {0.0, 30.0, 60.0}
    assert len({x.launch_id for x in a.launches}) == 300


def test_adding_a_parameter_keeps_the_earlier_samples(tmp_path):
    a = _mc(tmp_path, count=20)
    b = _mc(tmp_path, count=20, extra="    ship.hinge_height: {uniform: [6.5, 7.5]}\n",
            name="b.yaml")
    for key in ("contact.stiffness", "contact.friction", "waves.spectrum.direction_deg"):
        assert _column(a, key).tolist() == _column(b, key).tolist()


def test_null_is_a_value_of_an_optional_key(tmp_path):
    sw = load_sweep(write_sweep(tmp_path, "grid:\n  ramp.lock_angle_deg: [null, 26]\n"
                                "  environment.water_depth: [null, 50]\n"))
    got = [(sw.scenario(x).ramp.lock_angle_deg, sw.scenario(x).environment.water_depth)
           for x in sw.launches]
    assert got == [(None, None), (None, 50.0), (26.0, None), (26.0, 50.0)]
    with pytest.raises(ScenarioError, match="must not be null"):
        load_sweep(write_sweep(tmp_path, "grid:\n  contact.friction: [null]\n", "b.yaml"))


def test_seed_count_starts_at_the_base_seed(tmp_path):
    sw = load_sweep(write_sweep(tmp_path, "set:\n  seed: 40\nseeds: 3\n"))
    assert [x.seed for x in sw.launches] == [40, 41, 42]
    assert [sw.scenario(x).seed for x in sw.launches] == [40, 41, 42]


@pytest.mark.parametrize("body,key,words", [
    ("grid:\n  contact.stifness: [1.0e+6]\n", "grid.contact.stifness", "unknown"),
    ("grid:\n  contact.friction: [0.05, 3.0]\n", "grid.contact.friction", "[0, 2]"),
    ("grid: {}\n", "grid", "empty grid"),
    ("grid:\n  contact.friction: []\n", "grid.contact.friction", "empty list"),
    ("grid:\n  contact.friction: {start: 0.1, stop: 0.0, step: 0.1}\n",
     "grid.contact.friction", "stop >= start"),
    ("grid:\n  contact.friction: [0.05, 0.05]\n", "grid.contact.friction", "duplicate"),
    ("grid:\n  waves.sea: [regular, sideways]\n", "grid.waves.sea", "not one of"),
    ("grid:\n  contact: [1]\n", "grid.contact", "section"),
    ("set:\n  simulation.duration: -1\n", "set.simulation.duration", "outside"),
    ("set:\n  contact.friction: 0.1\ngrid:\n  contact.friction: [0.05]\n",
     "contact.friction", "both fixed"),
    ("gird:\n  contact.friction: [0.05]\n", "gird", "unknown key"),
    ("grid:\n  contact.friction: [0.1]\nmonte_carlo: {count: 2, parameters: {}}\n",
     "grid", "not both"),
    ("monte_carlo:\n  count: 4\n  parameters:\n    contact.friction: {uniform: [0.0, 5.0]}\n",
     "monte_carlo.parameters.contact.friction.uniform", "hi"),
    ("monte_carlo:\n  count: 4\n  parameters:\n    contact.friction: {gamma: [1, 2]}\n",
     "monte_carlo.parameters.contact.friction.gamma", "unknown"),
    ("monte_carlo:\n  count: 4\n  parameters:\n    waves.sea: {uniform: [0, 1]}\n",
     "monte_carlo.parameters.waves.sea", "choice only"),
    ("monte_carlo:\n  count: 0\n  parameters:\n    contact.friction: {uniform: [0, 1]}\n",
     "monte_carlo.count", "outside"),
    ("grid:\n  module.center_of_mass[3]: [1.0]\n", "grid.module.center_of_mass[3]", "index"),
    ("seeds: [1, 1]\n", "seeds", "duplicate"),
    ("output:\n  keep_timeseries: maybe\n", "output.keep_timeseries", "true or false"),
])
def test_bad_sweep_files_exit_2_with_one_line(tmp_path, capsys, body, key, words):
    path = write_sweep(tmp_path, body)
    with pytest.raises(ScenarioError) as e:
        load_sweep(path)
    assert e.value.key == key and words in e.value.problem
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert str(path) in err and f"'{key}'" in err
    assert not (tmp_path / "o").exists()  # nothing written before the file is accepted


def test_missing_base_scenario_is_refused(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text("scenario: nowhere.yaml\nseeds: 2\n")
    assert main(["sweep", str(path), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert "'scenario'" in err and "not found" in err and len(err.splitlines()) == 1


def test_an_inconsistent_combination_is_a_bad_input_launch_not_a_bad_file(tmp_path):
    """Each value is inside its own range, but 40 deg is beyond the ramp's 36 deg stop:
    only the whole scenario refuses it (the launch's "bad input" row)."""
    sw = load_sweep(write_sweep(tmp_path, "grid:\n  initial.ramp_angle_deg: [26, 40]\n"))
    sw.scenario(sw.launches[0])
    with pytest.raises(ScenarioError, match="ramp's range"):
        sw.scenario(sw.launches[1])


@pytest.mark.parametrize("name,n", [("head_seas_hs_tp", 48), ("contact_sensitivity", 100)])
def test_example_sweeps_load_and_every_launch_resolves(name, n):
    sw = load_sweep(SCENARIO1.parent / "sweeps" / f"{name}.yaml")
    assert len(sw.launches) == n
    for launch in sw.launches:
        sw.scenario(launch)  # none is a bad input


@pytest.mark.parametrize("body,key,words", [
    ("name: {tmp}/escaped\n", "name", "one plain folder name"),
    ("name: ../../escaped\n", "name", "must not contain '/'"),
    ("name: .hidden\n", "name", "must not start with '.'"),
    ("grid:\n  module.mass: [40000, 45000]\n  module.mass: [50000]\n", "grid.module.mass",
     "duplicate key (lines 3 and 4)"),
    ("set:\n  simulation.duration: 1.0\ngrid:\n  module.mass: [40000]\n"
     "set:\n  simulation.duration: 2.0\n", "set", "duplicate key (lines 2 and 6)"),
    ("set:\n  simulation.duration: 1.0\n  module: {mass: 40000}\n", "set.module",
     "give its keys one by one as dotted keys (module.mass: 40000)"),
    ("grid:\n  module.mass: [{a: 1}]\n", "grid.module.mass", "is not a value here"),
    ("grid:\n  module.center_of_mass: [[6.0, 0.0, x]]\n", "grid.module.center_of_mass[2]",
     "numbers only"),
])
def test_sweep_file_refused_as_a_scenario_file_is(tmp_path, monkeypatch, capsys, body, key,
                                                  words):
    """The sweep file is read by the scenario files' reader (duplicate keys refused, with
    their lines), its name is checked as a scenario's (it names runs/<name>_sweep), a
    section is no value of `set`; exit 2, one line, nothing written (the default --out
    of the name either)."""
    path = write_sweep(tmp_path, body.replace("{tmp}", str(tmp_path)))
    with pytest.raises(ScenarioError) as e:
        load_sweep(path)
    assert e.value.key == key and words in e.value.problem, e.value
    work = tmp_path / "cwd"
    work.mkdir()
    monkeypatch.chdir(work)
    assert main(["sweep", str(path), "--no-progress", "--scheduler", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err and f"'{key}'" in err, err
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["cwd", "sweep.yaml"]


def test_a_duplicate_key_in_the_base_scenario_is_refused(tmp_path, capsys):
    base = tmp_path / "base.yaml"
    base.write_text("name: b\nseed: 1\nseed: 2\n")
    path = write_sweep(tmp_path, "seeds: 2\n", scenario=base)
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert f"{base}: key 'seed': duplicate key" in err and len(err.splitlines()) == 1


def test_a_folder_is_not_a_sweep_file(tmp_path, capsys):
    assert main(["sweep", str(tmp_path), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert f"{tmp_path}: key '<file>': is a folder, not a sweep file" in err
    assert list(tmp_path.iterdir()) == []
