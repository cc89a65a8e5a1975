"""The command line of playback: every new option in --help, `play` serving a recorded
run on localhost until Ctrl-C, and bad input (not a run folder, a bad port) → exit 2
with a message and no traceback."""

from __future__ import annotations

import subprocess
import time

import pytest

from tests.conftest import SCENARIO1
from tests.viz.conftest import CLI


def run(*args):
    return subprocess.run([*CLI, *map(str, args)], capture_output=True, text=True)


def test_help_explains_the_playback_options():
    out = run("run", "--help").stdout
    for opt in ("--playback", "--playback-forces", "--meshcat-host", "playback.html",
                "trajectory.npz", "localhost"):
        assert opt in out
    out = run("--help").stdout
    assert "play" in out
    out = run("play", "--help").stdout
    for opt in ("DIR", "--host", "--port", "--forces", "localhost", "Ctrl-C"):
        assert opt in out


@pytest.mark.slow
def test_play_without_a_recorded_run_exits_2(tmp_path):
    p = run("play", tmp_path)
    assert p.returncode == 2
    assert "trajectory.npz" in p.stderr and "Traceback" not in p.stderr
    p = run("play", tmp_path / "nowhere")
    assert p.returncode == 2 and "no such run folder" in p.stderr


def test_play_with_a_bad_port_exits_2(recorded_run):
    p = run("play", recorded_run, "--port", "80")
    assert p.returncode == 2 and "port 80" in p.stderr and "Traceback" not in p.stderr


@pytest.mark.slow
@pytest.mark.parametrize("host", ["999.0.0.1"])
def test_run_with_an_unusable_meshcat_host_exits_2_before_simulating(tmp_path, host):
    t0 = time.monotonic()
    p = run("run", SCENARIO1, "--playback", "--meshcat-host", host, "--out", tmp_path / "o",
            "--no-progress")
    assert p.returncode == 2 and host in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "o").exists()
    assert time.monotonic() - t0 < 30  # refused before the 10 s launch is simulated


def test_run_playback_writes_every_output(recorded_run):
    names = {p.name for p in recorded_run.iterdir()}
    assert {"timeseries.csv", "summary.json", "scenario_resolved.yaml", "trajectory.npz",
            "playback.html"} <= names
    assert not [n for n in names if n.startswith(".")]
    size = (recorded_run / "playback.html").stat().st_size
    assert 1e6 < size < 5e6
