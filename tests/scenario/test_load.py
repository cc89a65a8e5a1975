"""Scenario loading: defaults, overrides, and errors that name the file, the key and the
allowed range."""

from __future__ import annotations

import pytest

from drake_launch.errors import ScenarioError
from drake_launch.scenario.load import dump_scenario, load_scenario, scenario_from_data
from drake_launch.scenario.schema import Scenario
from tests.conftest import SCENARIO1


def test_scenario1_is_the_papers():
    s = load_scenario(SCENARIO1)
    assert s.ship.hinge_height == 7.0
    assert s.initial.ramp_angle_deg == 26.0
    assert s.module.length == 12.30  # docs/paper_data.md, not the table's 6.30
    assert s.module.mass == 43626.0
    assert s.module.inertia == [125000.0, 334000.0, 334000.0]
    assert (s.pontoon.length, s.pontoon.breadth, s.pontoon.height) == (6.7, 6.5, 1.2)
    assert s.ramp.max_angle_deg == 36.0
    assert s.waves.regular.height == 0.0


def test_overrides_merge_over_file_and_defaults():
    s = load_scenario(SCENARIO1, ["initial.ramp_angle_deg=30", "contact.friction=0.1",
                                  "simulation.accuracy=1e-4", "ramp.lock_angle_deg=20"])
    assert s.initial.ramp_angle_deg == 30.0
    assert s.contact.friction == 0.1
    assert s.simulation.accuracy == 1e-4
    assert s.ramp.lock_angle_deg == 20.0
    assert s.module.breadth == 5.65  # untouched default


def test_a_section_override_merges_into_the_file_s_section():
    """`--set 'module={mass: 40000}'` sets the module's mass and keeps the file's other
    module keys (scenario 1 sets hydrodynamic_model: paper, not the default bem); nested
    sections merge too, and a list is replaced whole."""
    s = load_scenario(SCENARIO1, ["module={mass: 40000}"])
    assert s.module.mass == 40000.0
    assert s.module.hydrodynamic_model == "paper"  # the file's, not the default bem
    s = load_scenario(SCENARIO1, ["initial={module: {station: 2.0}}",
                                  "module={center_of_mass: [6.0, 0.0, 1.0]}"])
    base = load_scenario(SCENARIO1)
    assert s.initial.module.station == 2.0
    assert s.initial.ramp_angle_deg == base.initial.ramp_angle_deg
    assert s.initial.module.placement == base.initial.module.placement
    assert s.module.center_of_mass == [6.0, 0.0, 1.0]


def test_dump_and_reload_is_identity(tmp_path):
    s = load_scenario(SCENARIO1)
    p = tmp_path / "again.yaml"
    p.write_text(dump_scenario(s))
    assert load_scenario(p) == s


def _error(tmp_path, text, overrides=()):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(ScenarioError) as e:
        load_scenario(p, overrides)
    return str(e.value)


def test_unknown_key_names_file_and_key(tmp_path):
    msg = _error(tmp_path, "ramp:\n  lenght: 18.3\n")
    assert "bad.yaml" in msg and "ramp.lenght" in msg and "unknown key" in msg
    assert "length" in msg  # the allowed keys are listed


def test_out_of_range_names_the_range(tmp_path):
    msg = _error(tmp_path, "ship:\n  hinge_height: 100\n")
    assert "bad.yaml" in msg and "ship.hinge_height" in msg and "[-5, 40] m" in msg
    msg = _error(tmp_path, "module:\n  mass: 0\n")
    assert "module.mass" in msg and "(1, 1e+06] kg" in msg


def test_wrong_type_choice_and_length(tmp_path):
    assert "expected a number" in _error(tmp_path, "contact:\n  stiffness: stiff\n")
    msg = _error(tmp_path, "simulation:\n  integrator: rk4\n")
    assert "simulation.integrator" in msg and "runge_kutta3" in msg
    assert "list of 3" in _error(tmp_path, "module:\n  center_of_mass: [1, 2]\n")


def test_ramp_angle_outside_the_stops(tmp_path):
    msg = _error(tmp_path, "initial:\n  ramp_angle_deg: 40\n")
    assert "initial.ramp_angle_deg" in msg and "[0, 36] deg" in msg


def test_bad_override_names_the_override():
    with pytest.raises(ScenarioError, match=r"--set contact.friction.*contact.friction"):
        scenario_from_data({}, overrides=["contact.friction=-1"])
    with pytest.raises(ScenarioError, match="key.path=value"):
        scenario_from_data({}, overrides=["contact.friction"])


def test_missing_file_and_bad_yaml(tmp_path):
    with pytest.raises(ScenarioError, match="not found"):
        load_scenario(tmp_path / "none.yaml")
    assert "not valid YAML" in _error(tmp_path, "a: [1, 2\n")


def test_inconsistent_effects_are_refused(tmp_path):
    msg = _error(tmp_path, "effects:\n  added_mass: false\n  slamming: true\n")
    assert "effects.slamming" in msg and "added_mass" in msg
    msg = _error(tmp_path, "effects:\n  waves: true\nwaves:\n  sea: table\n")
    assert "waves.table" in msg


def test_every_numeric_default_is_inside_its_own_range():
    # A default outside its range would make `show` output unloadable.
    s = Scenario()
    assert scenario_from_data({}, source="defaults") == s
