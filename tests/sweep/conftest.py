"""Helpers of the sweep tests: sweep files of short scenario-1 launches, the CLI, waits."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import REPO, SCENARIO1

CLI = [sys.executable, "-m", "drake_launch.cli"]


def write_sweep(folder: Path, body: str, name: str = "sweep.yaml",
                scenario: Path = SCENARIO1) -> Path:
    """A sweep file in ``folder`` over ``scenario`` (absolute path) with ``body``."""
    p = Path(folder) / name
    p.write_text(f"scenario: {scenario}\n{body}")
    return p


def env() -> dict:
    """The environment of a subprocess: this worktree first on the path."""
    e = dict(os.environ)
    e["PYTHONPATH"] = str(REPO) + (os.pathsep + e["PYTHONPATH"] if e.get("PYTHONPATH") else "")
    return e


def start_cli(*args, **kw) -> subprocess.Popen:
    return subprocess.Popen([*CLI, *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env(), cwd=REPO, **kw)


def wait_for(predicate, timeout: float, what: str, poll: float = 0.05, proc=None):
    """Poll ``predicate`` until true; AssertionError after ``timeout`` s (or when ``proc``
    ends first)."""
    t0 = time.monotonic()
    while not predicate():
        if proc is not None and proc.poll() is not None:
            out, err = proc.communicate()
            raise AssertionError(f"process ended (rc {proc.returncode}) before {what}:\n{err}")
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(poll)


def refused_sweep(folder: Path, body: str):
    """(sweep file, Sweep, output folder) of a sweep over ``body`` whose every launch is
    already kept in ``folder/out`` as a bad-input row: a finished sweep's folder, made
    without a cluster."""
    from drake_launch.sweep import load_sweep
    from drake_launch.sweep import table as tbl

    path = write_sweep(folder, body)
    sw = load_sweep(path)
    out = Path(folder) / "out"
    tbl.write_manifest(out, sw.manifest())
    for launch in sw.launches:
        tbl.write_part(out, tbl.make_row(launch, tbl.params_flat(launch), "bad input",
                                         "refused", None, None, None, 0.0, None))
    return path, sw, out


def parts(out: Path) -> list[Path]:
    d = Path(out) / "parts"
    return sorted(d.glob("*.parquet")) if d.is_dir() else []


@pytest.fixture(scope="session")
def local_client():
    """A 2-worker local Dask cluster (as `run_sweep` starts one) shared by the tests that
    do not test the start itself: its workers import Drake and load Numba's cache once."""
    from distributed import Client, LocalCluster

    from drake_launch.sweep.run import LOCAL_CLUSTER

    cluster = LocalCluster(**LOCAL_CLUSTER, n_workers=2)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()
