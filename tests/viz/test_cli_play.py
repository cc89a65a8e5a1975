"""The command line of playback: every new option in --help, `play` serving a recorded
run on localhost until Ctrl-C, and bad input (not a run folder, a bad port) → exit 2
with a message and no traceback."""

from __future__ import annotations

import contextlib
import re
import select
import signal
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


@contextlib.contextmanager
def serving(run_dir, *extra, timeout=90.0):
    """`drake-launch play run_dir --port 0` running; yields the URL it prints. On exit it
    is stopped with SIGINT (Ctrl-C) and must end with status 0."""
    proc = subprocess.Popen([*CLI, "play", str(run_dir), "--port", "0", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + timeout
        url, seen = None, ""
        while url is None and time.monotonic() < deadline and proc.poll() is None:
            ready, _, _ = select.select([proc.stdout], [], [], 0.5)
            if ready:
                line = proc.stdout.readline()
                seen += line
                m = re.search(r"(http://\S+)", line)
                url = m.group(1) if m else None
        assert url, f"no URL printed; stdout {seen!r}, exit {proc.poll()}"
        yield url
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        assert proc.returncode == 0, err
        assert "Traceback" not in err and "stopped" in out
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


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
