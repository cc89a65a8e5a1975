"""The command line: help, a short run writing every output, bad input → exit 2 with a
message and no traceback, a diverging run → exit 3 with time, body and cause."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import SCENARIO1

CLI = [sys.executable, "-m", "drake_launch.cli"]


def run(*args, cwd=None):
    return subprocess.run([*CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd)


def test_help_lists_commands_and_options():
    out = run("--help").stdout
    for word in ("run", "show", "model"):
        assert word in out
    out = run("run", "--help").stdout
    for opt in ("--set", "--out", "--no-progress", "--no-figures"):
        assert opt in out


@pytest.mark.slow
def test_run_writes_every_output(tmp_path):
    p = run("run", SCENARIO1, "--set", "simulation.duration=1.0", "--out", tmp_path / "o",
            "--no-progress")
    assert p.returncode == 0, p.stderr
    names = {f.name for f in (tmp_path / "o").iterdir()}
    assert {"timeseries.csv", "summary.json", "scenario_resolved.yaml", "fig6_outlines.png",
            "fig7_accelerations.png", "fig8_velocities.png"} <= names
    assert not [n for n in names if n.startswith(".")]  # no temporary files left
    assert [p.name for p in tmp_path.iterdir()] == ["o"]  # nor a temporary sibling folder
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    for key in ("last_ramp_contact_end_time", "peak_acceleration", "peak_contact_force",
                "peak_ramp_angle", "wall_time_s", "simulated_to_wall_time_ratio"):
        assert key in summary
    header = (tmp_path / "o" / "timeseries.csv").read_text().splitlines()[0].split(",")
    for col in ("time", "module_x", "module_pitch_deg", "module_vx", "module_ax",
                "module_alpha_y", "ramp_angle_deg", "ramp_rate", "contact_force",
                "module_wetted_area"):
        assert col in header


@pytest.mark.slow
def test_run_of_ramp_and_pontoon_alone(tmp_path):
    """`module.present: false` (the ramp and pontoon alone) runs and says so: the ramp's
    figures and columns, none of a module that is not there (no peaks of zeros)."""
    p = run("run", SCENARIO1, "--set", "module.present=false", "--set",
            "simulation.duration=1.0", "--out", tmp_path / "o", "--no-progress")
    assert p.returncode == 0, p.stderr
    assert "no module (module.present = false); peak ramp angle = 26.00 deg" in p.stdout
    names = {f.name for f in (tmp_path / "o").iterdir()}
    assert "fig6_outlines.png" in names and "fig7_accelerations.png" not in names
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert "peak_ramp_angle" in summary and "peak_acceleration" not in summary
    header = (tmp_path / "o" / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert "ramp_angle_deg" in header and not [c for c in header if c.startswith("module_")]


@pytest.mark.parametrize("args,expect", [
    (["--set", "ship.hinge_height=99"], "ship.hinge_height"),
    (["--set", "nonsense.key=1"], "unknown key"),
    (["--set", "module.hull_mesh=missing.stl"], "missing.stl"),
])
def test_bad_input_exits_2_without_traceback(tmp_path, args, expect):
    p = run("run", SCENARIO1, *args, "--out", tmp_path / "o", "--no-progress")
    assert p.returncode == 2
    assert expect in p.stderr
    assert "Traceback" not in p.stderr
    assert not (tmp_path / "o").exists()


def test_missing_scenario_file_exits_2(tmp_path):
    p = run("run", tmp_path / "nope.yaml")
    assert p.returncode == 2 and "not found" in p.stderr and "Traceback" not in p.stderr


@pytest.mark.slow
def test_diverging_run_exits_3_with_time_body_and_cause(tmp_path):
    # A module thrown at 5 m/s against a 2 m/s speed limit: stopped at once.
    p = run("run", SCENARIO1, "--set", "simulation.max_speed=2.0", "--set",
            "initial.module.velocity=[5.0, 0.0, 0.0]", "--out", tmp_path / "o",
            "--no-progress")
    assert p.returncode == 3
    assert "diverged at t =" in p.stderr and "'module'" in p.stderr and "speed" in p.stderr
    assert "Traceback" not in p.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_show_prints_all_keys():
    p = run("show", SCENARIO1)
    assert p.returncode == 0
    assert "hinge_height: 7.0" in p.stdout and "stiffness:" in p.stdout


@pytest.mark.slow
def test_model_writes_sdf_and_meshes(tmp_path):
    p = run("model", SCENARIO1, "--out", tmp_path / "m")
    assert p.returncode == 0
    assert (tmp_path / "m" / "launch_system.sdf").is_file()
    assert (tmp_path / "m" / "meshes" / "module_hull.obj").is_file()


@pytest.mark.parametrize("var", ["DRAKE_LAUNCH_CACHE", "NUMBA_CACHE_DIR"])
def test_an_unusable_cache_folder_is_refused_before_any_work(tmp_path, var):
    """A cache variable naming a file: exit 2 naming the variable, before a BEM solve could
    be lost at its end or numba fall back to writing kernels into the package's source."""
    import os

    blocker = tmp_path / "a_file"
    blocker.write_text("")
    env = {**os.environ, var: str(blocker)}
    if var == "DRAKE_LAUNCH_CACHE":
        env.pop("NUMBA_CACHE_DIR", None)
    p = subprocess.run([*CLI, "run", str(SCENARIO1), "--out", str(tmp_path / "o"),
                        "--no-progress"], capture_output=True, text=True, env=env)
    assert p.returncode == 2, p.stderr
    assert f"{var}={blocker}: the cache folder" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_summary_json_is_strict_json(tmp_path):
    """JSON has no NaN or Infinity: a fixed-step run's smallest error-controlled step (not
    a number) and a release never reached (t = inf) are written as null, and the file
    parses with a parser that refuses those tokens."""
    p = run("run", SCENARIO1, "--set", "simulation.integrator=explicit_euler", "--set",
            "simulation.max_step=0.001", "--set", "simulation.duration=0.05", "--set",
            "initial.module.release_time=.inf", "--out", tmp_path / "o", "--no-progress",
            "--no-figures")
    assert p.returncode == 0, p.stderr

    def refuse(token):
        raise ValueError(f"not JSON: {token}")

    s = json.loads((tmp_path / "o" / "summary.json").read_text(), parse_constant=refuse)
    assert s["release_time"] is None and s["integrator"]["smallest_step"] is None


@pytest.mark.slow
def test_a_module_held_to_the_end_has_the_peaks_of_the_whole_run(tmp_path):
    """A release after the run's end: the module is held throughout, and its peaks are
    those of the whole run (the contact's settling at about 0.1 s is the largest force,
    above its value at the end), not the last sample's."""
    p = run("run", SCENARIO1, "--set", "simulation.duration=1.0", "--set",
            "initial.module.release_time=5", "--out", tmp_path / "o", "--no-progress",
            "--no-figures")
    assert p.returncode == 0, p.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["peaks_from_time"] == 0.0
    assert s["peak_contact_force"]["time"] < 0.5
