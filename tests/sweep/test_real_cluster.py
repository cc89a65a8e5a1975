"""A real Dask cluster: `dask scheduler` and two `dask worker` processes (no nanny, so a
killed worker stays dead) on 127.0.0.1, started here as subprocesses; `drake-launch
sweep --scheduler` runs 24 short launches on it, and one worker is killed (SIGKILL)
mid-sweep. Dask reruns the lost worker's launches on the other one; every launch is in
the table exactly once, and the launches after the kill ran on the surviving worker."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from drake_launch.scenario.load import load_scenario
from drake_launch.sweep import load_sweep, read_results
from drake_launch.sweep.worker import run_launch_task
from tests.conftest import REPO, SCENARIO1
from tests.sweep.conftest import env, parts, start_cli, wait_for, write_sweep

BODY = """\
set:
  simulation.duration: 0.5
grid:
  initial.ramp_angle_deg: [23.0, 24.0, 25.0, 26.0, 27.0, 28.0]
  contact.friction: [0.03, 0.05, 0.07, 0.09]
"""

def _dask_cli(what: str) -> list[str]:
    exe = Path(sys.executable).with_name("dask")
    if exe.is_file():
        return [str(exe), what]
    found = shutil.which("dask")
    if found is None:
        pytest.skip("the `dask` command line is not installed")
    return [found, what]


@pytest.fixture
def cluster(tmp_path):
    """(scheduler address, {worker name: Popen}) of a scheduler and two workers."""
    sfile = tmp_path / "scheduler.json"
    procs = []

    def start(args, log):
        p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=open(log, "w"),
                             env=env(), cwd=REPO, start_new_session=True)
        procs.append(p)
        return p

    try:
        sched = start([*_dask_cli("scheduler"), "--host", "127.0.0.1", "--port", "0",
                       "--scheduler-file", str(sfile), "--no-dashboard"],
                      tmp_path / "scheduler.log")
        wait_for(lambda: sfile.is_file() and sfile.stat().st_size > 0, 30,
                 "the scheduler file", proc=sched)
        address = json.loads(sfile.read_text())["address"]
        workers = {}
        for name in ("w1", "w2"):
            workers[name] = start([*_dask_cli("worker"), address, "--nthreads", "1",
                                   "--nworkers", "1", "--no-nanny", "--host", "127.0.0.1",
                                   "--no-dashboard", "--memory-limit", "0", "--name", name],
                                  tmp_path / f"{name}.log")
        from distributed import Client

        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
            # One short launch on each worker first, so that neither is still importing
            # Drake or loading (or, on a cold cache, compiling) kernels when the sweep
            # starts: else one worker can finish nearly the whole sweep during the other's
            # first launch, and the kill would come after the end.
            warm = load_scenario(SCENARIO1, ["simulation.duration=0.05"])
            runs = [c.submit(run_launch_task, f"warm-{a}", warm, False, workers=[a],
                             pure=False) for a in c.scheduler_info()["workers"]]
            assert [r["status"] for r in c.gather(runs)] == ["ok", "ok"]
        yield address, workers
    finally:
        # Workers first: a worker whose scheduler is gone waits for it before closing.
        for p in reversed(procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait()


def part_pids(out: Path) -> set[str]:
    """The process ids of the workers that ran the launches finished so far."""
    import pyarrow.parquet as pq

    pids = set()
    for p in parts(out):
        try:
            worker = pq.read_table(p, columns=["worker"]).column("worker")[0].as_py()
        except (OSError, ValueError):  # a part being written as we look
            continue
        if worker:  # null for a launch refused before it ran
            pids.add(worker.split(":")[1])
    return pids


@pytest.mark.slow
def test_sweep_on_a_real_cluster_survives_a_killed_worker(tmp_path, cluster):
    address, workers = cluster
    path = write_sweep(tmp_path, BODY)
    sw = load_sweep(path)
    out = tmp_path / "out"
    t0 = time.perf_counter()
    proc = start_cli("sweep", path, "--scheduler", address, "--out", out, "--no-progress")
    try:
        # Both workers must have finished a launch before the kill: on a cold checkout one
        # worker can be slow at its first launch (Numba's cache is being written) while the
        # other finishes several, and a kill before the first would test no lost work.
        w1 = str(workers["w1"].pid)
        wait_for(lambda: len(parts(out)) >= 4 and w1 in part_pids(out), 120,
                 "4 finished launches, one of them by w1", proc=proc)
        n_at_kill = len(parts(out))
        t_kill = time.time()
        os.killpg(workers["w1"].pid, signal.SIGKILL)
        workers["w1"].wait(timeout=10)
        stdout, stderr = proc.communicate(timeout=180)
    finally:
        if proc.poll() is None:
            proc.kill()
    wall = time.perf_counter() - t0
    assert proc.returncode == 0, stderr
    assert n_at_kill < len(sw.launches)  # the kill came mid-sweep
    df, manifest = read_results(out)
    assert manifest["complete"]
    ids = df.launch_id.tolist()
    assert len(ids) == len(sw.launches) == 24
    assert sorted(ids) == sorted(x.launch_id for x in sw.launches)  # each once, none lost
    assert len(parts(out)) == 24
    assert (df.status == "ok").all(), df.reason[df.status != "ok"].tolist()
    pids = {w.split(":")[1] for w in df.worker}
    assert str(workers["w1"].pid) in pids and str(workers["w2"].pid) in pids
    after = df[df.finished_at > t_kill + 1.0]  # finished well after the kill
    assert set(after.worker.str.split(":").str[1]) <= {str(workers["w2"].pid)}
    print(f"\n24 launches through --scheduler, worker killed after {n_at_kill}: {wall:.1f} s "
          f"(CLI start included); {int((df.worker.str.endswith(str(workers['w1'].pid))).sum())}"
          " launches by the killed worker")
