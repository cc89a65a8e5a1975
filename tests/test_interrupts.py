"""SIGINT (Ctrl-C) and SIGTERM stop `drake-launch run` with exit 130 / 143, one
line and no traceback, and leave the output folder as it was (the previous run's complete
set, or nothing) with no temporary file or folder, both during the simulation and while
the outputs are being written.

Mid-simulation is made certain by the run's own progress bar: the signal is sent once the
bar shows simulated time past zero (the bar moves from the simulator's monitor, inside
Simulator.AdvanceTo), in a run far too long to end first. A fixed pause after the start
cannot tell where it lands: before the simulation on a first run (the kernels compile in
the start-up), or after it on a fast machine. Mid-write is made reproducible by the
writer's test hook DRAKE_LAUNCH_TEST_WRITE_DELAY (seconds of pause after each file written
into the temporary folder): the signal is sent once the first file is in the temporary
folder. Each test is one `drake-launch` process (~3 s of imports, a fraction of a second
simulated).
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from tests.conftest import SCENARIO1

CLI = [sys.executable, "-m", "drake_launch.cli"]
SIGNALS = [pytest.param(signal.SIGINT, 130, id="SIGINT"),
           pytest.param(signal.SIGTERM, 143, id="SIGTERM")]


def _tree(d: Path) -> dict:
    return {str(p.relative_to(d)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in d.rglob("*")}


def _temporaries(d: Path) -> list[Path]:
    return sorted(d.glob(".out.*"))


@pytest.fixture
def procs():
    """The processes a test starts, killed if the test fails before they end."""
    started = []
    yield started
    for proc in started:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


def _start(d: Path, duration: float, env=None, figures=False, procs=None, progress=False):
    args = [*CLI, "run", str(SCENARIO1), "--set", f"simulation.duration={duration}",
            "--out", str(d / "out")]
    if not progress:
        args.append("--no-progress")
    if not figures:
        args.append("--no-figures")
    proc = subprocess.Popen(args, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env={**os.environ, **(env or {})})
    if procs is not None:
        procs.append(proc)
    return proc


class _Stderr:
    """A process's stderr read as it comes, by a thread: a test can wait for what it says
    (the progress bar) and the pipe never fills."""

    def __init__(self, proc):
        self._chunks = []
        self._fd = proc.stderr.fileno()  # raw: the frames start with "\r" (text mode: "\n")
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self):
        while chunk := os.read(self._fd, 65536):
            self._chunks.append(chunk)

    def text(self) -> str:
        return b"".join(self._chunks).decode("utf-8", errors="replace")

    def finish(self, timeout=60.0) -> str:
        """Everything the process wrote, once it has closed its stderr."""
        self._thread.join(timeout)
        assert not self._thread.is_alive(), "the process kept its stderr open"
        return self.text()


#: A frame of the run's progress bar (`sim.run.run_launch`): "... | 1.23/600.00 s [...]".
BAR = re.compile(r"\| *(\d+\.\d\d)/(\d+\.\d\d) s \[")


def _simulated(err: str) -> float:
    """The simulated time [s] the last whole frame of the progress bar shows (0 before)."""
    frames = BAR.findall(err)
    return float(frames[-1][0]) if frames else 0.0


def _wait_for(predicate, proc, timeout=60.0):
    t0 = time.monotonic()
    while not predicate():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout, "the run never reached the point to interrupt"
        time.sleep(0.05)


def _stop(proc, sig, code):
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("drake-launch: interrupted by " + signal.Signals(sig).name)
    return lines[0]


def _previous_run(d: Path):
    p = subprocess.run([*CLI, "run", str(SCENARIO1), "--set", "simulation.duration=0.3",
                        "--out", str(d / "out"), "--no-progress"], cwd=d, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return _tree(d / "out")


@pytest.mark.slow
@pytest.mark.parametrize("sig,code", SIGNALS)
def test_interrupt_during_the_simulation_writes_nothing(tmp_path, sig, code, procs):
    # 600 s simulated: several seconds of simulation at the least, interrupted within a
    # fraction of a second of its start.
    proc = _start(tmp_path, 600.0, procs=procs, progress=True)
    err = _Stderr(proc)
    # Inside Simulator.AdvanceTo: the bar has moved past 0 s. The bound is generous: a
    # first run compiles its kernels in the start-up (tens of seconds on a busy machine).
    _wait_for(lambda: _simulated(err.text()) > 0.0, proc, timeout=300.0)
    # The temporary folder exists from before the simulation (the output path check).
    assert _temporaries(tmp_path)
    proc.send_signal(sig)
    proc.wait(timeout=60)
    text = err.finish()
    assert proc.returncode == code, text
    assert "Traceback" not in text, text
    assert 0.0 < _simulated(text) < 600.0  # stopped during the simulation
    # Before the bar: at most the start-up's notice of a first run's kernel compilation.
    first, last = text.index("\r"), text.rindex("\r")
    for ln in text[:first].splitlines():
        assert not ln.strip() or (ln.startswith("drake-launch: ") and "kernels" in ln), text
    # Between: the bar's frames only (and the blank that clears it when it closes).
    for frame in text[first + 1:last].split("\r"):
        assert not frame.strip() or BAR.search(frame), text
    # After it is cleared: one line.
    lines = [ln for ln in text[last + 1:].splitlines() if ln.strip()]
    assert len(lines) == 1, text
    assert lines[0].startswith("drake-launch: interrupted by " + signal.Signals(sig).name)
    assert "nothing written" in lines[0]
    assert list(tmp_path.iterdir()) == []  # no output folder, no temporary folder


@pytest.mark.slow
@pytest.mark.parametrize("sig,code", SIGNALS)
def test_interrupt_while_writing_keeps_the_previous_run_whole(tmp_path, sig, code, procs):
    before = _previous_run(tmp_path)
    assert "fig6_outlines.png" in before
    proc = _start(tmp_path, 0.3, env={"DRAKE_LAUNCH_TEST_WRITE_DELAY": "2"}, procs=procs)

    def mid_write():
        tmps = _temporaries(tmp_path)
        return bool(tmps) and any(p.is_file() for t in tmps for p in t.iterdir())

    _wait_for(mid_write, proc)
    _stop(proc, sig, code)
    assert _tree(tmp_path / "out") == before  # the earlier run's complete set, untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no temporaries


@pytest.mark.slow
def test_interrupt_while_writing_a_first_run_leaves_nothing(tmp_path, procs):
    proc = _start(tmp_path, 0.3, env={"DRAKE_LAUNCH_TEST_WRITE_DELAY": "2"}, procs=procs)
    _wait_for(lambda: any(p.is_file() for t in _temporaries(tmp_path) for p in t.iterdir()),
              proc)
    _stop(proc, signal.SIGTERM, 143)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_a_second_run_replaces_the_whole_set(tmp_path):
    before = _previous_run(tmp_path)
    assert {"fig6_outlines.png", "fig7_accelerations.png"} <= set(before)
    p = subprocess.run([*CLI, "run", str(SCENARIO1), "--set", "simulation.duration=0.2",
                        "--out", str(tmp_path / "out"), "--no-progress", "--no-figures"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    names = {f.name for f in (tmp_path / "out").iterdir()}
    # The earlier run's figures do not linger beside the new data.
    assert names == {"timeseries.csv", "summary.json", "scenario_resolved.yaml",
                     "trajectory.npz"}
    assert sorted(f.name for f in tmp_path.iterdir()) == ["out"]


def test_a_signal_a_library_swallows_while_loading_still_stops_the_run(tmp_path,
                                                                       monkeypatch, capsys):
    """A library's `except BaseException` (trimesh's import catches one) can swallow the
    Interrupted a SIGTERM raises while the scenario is loaded: the run still stops before
    its simulation (exit 143, nothing written), not after writing its outputs. In-process:
    the loading step is wrapped so that it sends itself SIGTERM and swallows it."""
    from drake_launch import cli

    real_load = cli._load

    def load_swallowing(args):
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.1)  # the handler runs here and raises Interrupted...
        except BaseException:  # ...which a library swallows
            pass
        return real_load(args)

    monkeypatch.setattr(cli, "_load", load_swallowing)
    out = tmp_path / "o"
    t0 = time.perf_counter()
    code = cli.main(["run", str(SCENARIO1), "--set", "simulation.duration=5",
                     "--out", str(out), "--no-progress", "--no-figures"])
    assert code == 143 and time.perf_counter() - t0 < 20.0
    assert "interrupted by SIGTERM" in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.iterdir())
