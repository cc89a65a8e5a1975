"""Interrupt and resume: `drake-launch sweep` (a subprocess on a 2-worker local cluster)
gets SIGINT mid-sweep, is resumed with --resume (on an existing cluster, --scheduler)
and gets SIGTERM mid-sweep, then is resumed to the end. No launch is lost or
duplicated, the launches finished before an interruption are not run again (their
worker pid and finish time are unchanged), a stray temporary file of a killed writer is
swept away, the driver leaves no worker process behind, and --resume refuses another
sweep definition with one line. The sweep mixes ok, diverged and bad-input launches
(their rows survive the resumes too). The first subprocess starts its own local cluster
(the CLI's default); the second and the last resume run on the session's `local_client`
(its workers are warm: seconds saved)."""

from __future__ import annotations

import os
import signal

import psutil
import pyarrow.parquet as pq
import pytest

from drake_launch.cli import main
from drake_launch.sweep import load_sweep, read_results, run_sweep
from tests.sweep.conftest import parts, start_cli, wait_for, write_sweep

BODY = """\
set:
  simulation.duration: 0.5
grid:
  initial.ramp_angle_deg: [22.0, 24.0, 26.0, 28.0, 40.0]   # 40: beyond the 36 deg stop
  simulation.max_speed: [1.1, 100.0]   # 1.1 m/s: passed before 0.5 s, "diverged"
  contact.friction: [0.03, 0.06, 0.09]
"""
N, N_BAD_INPUT, N_DIVERGED = 30, 6, 12


def _finished(out) -> dict:
    """launch id -> (worker, finished_at) of the part files."""
    got = {}
    for p in parts(out):
        row = pq.read_table(p, columns=["launch_id", "worker", "finished_at"]).to_pylist()[0]
        got[row["launch_id"]] = (row["worker"], row["finished_at"])
    return got


def _interrupt(path, out, sig, at_least, *extra):
    """Start the sweep, send ``sig`` to the driver once ``at_least`` launches are kept;
    returns (return code, stderr, the driver's child processes)."""
    proc = start_cli("sweep", path, "--out", out, *(extra or ("--workers", "2")))
    try:
        wait_for(lambda: len(parts(out)) >= at_least, 120, f"{at_least} kept launches",
                 proc=proc)
        children = psutil.Process(proc.pid).children(recursive=True)
        os.kill(proc.pid, sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, err, children


def _gone(p: psutil.Process) -> bool:
    try:
        return not p.is_running() or p.status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:  # reaped between the two looks
        return True


def _all_gone(procs) -> bool:
    return all(_gone(p) for p in procs)


@pytest.mark.slow
def test_interrupted_sweep_resumes_without_loss_or_duplicates(tmp_path, capsys, local_client):
    path = write_sweep(tmp_path, BODY)
    sw = load_sweep(path)
    assert len(sw.launches) == N
    out = tmp_path / "out"

    rc, err, children = _interrupt(path, out, signal.SIGINT, N_BAD_INPUT + 4)
    assert rc == 130, err
    assert "--resume" in err and "not ok" in err  # the message, and the progress bar
    assert children and wait_for(lambda: _all_gone(children), 20, "the workers to end") is None
    first = _finished(out)
    assert N_BAD_INPUT + 4 <= len(first) < N
    assert not (out / "results.parquet").exists()
    stray = out / "parts" / ".deadbeef00000000.parquet.tmp1234"
    stray.write_bytes(b"half a file")  # what a writer killed mid-write leaves

    # The second run on the session's (warm) cluster, through --scheduler.
    rc, err, _ = _interrupt(path, out, signal.SIGTERM, len(first) + 3, "--resume",
                            "--no-progress", "--scheduler", local_client.scheduler.address)
    assert rc == 143, err
    second = _finished(out)
    assert len(first) < len(second) < N
    assert not stray.exists()
    assert all(second[k] == v for k, v in first.items())  # not run again

    # Another definition, or no --resume, is refused with one line.
    changed = write_sweep(tmp_path, BODY.replace("0.09", "0.1"), "changed.yaml")
    capsys.readouterr()
    assert main(["sweep", str(changed), "--out", str(out), "--resume", "--no-progress"]) == 2
    msg = capsys.readouterr().err.strip()
    assert "another sweep definition" in msg and len(msg.splitlines()) == 1
    assert main(["sweep", str(path), "--out", str(out), "--no-progress"]) == 2
    assert "--resume" in capsys.readouterr().err

    # The last resume on the session's cluster (the CLI's own start was tested above).
    report = run_sweep(sw, out, client=local_client, resume=True)
    assert report.resumed == len(second) and report.ran == N - len(second)
    df, manifest = read_results(out)
    assert manifest["complete"] and len(df) == N
    assert sorted(df.launch_id) == sorted(x.launch_id for x in sw.launches)
    assert df.launch_index.tolist() == list(range(N))
    final = _finished(out)
    assert all(final[k] == v for k, v in second.items())
    counts = df.status.value_counts().to_dict()
    assert counts == {"ok": N - N_BAD_INPUT - N_DIVERGED, "diverged": N_DIVERGED,
                      "bad input": N_BAD_INPUT}
    assert df[df.status == "diverged"].reason.str.contains("max_speed").all()
    assert df[df.status == "bad input"].reason.str.contains("ramp's range").all()
    assert df[df.status != "ok"]["peak_specific_force_g.value_g"].isna().all()


def test_a_folder_with_parts_but_no_manifest_is_refused(tmp_path, capsys):
    path = write_sweep(tmp_path, BODY)
    (tmp_path / "out" / "parts").mkdir(parents=True)
    (tmp_path / "out" / "parts" / "0123456789abcdef.parquet").write_bytes(b"x")
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    assert "no sweep.json" in capsys.readouterr().err
