"""`run_sweep`: the driver of a sweep on a Dask cluster.

1. Check the output folder (`check_sweep_folder`): absent, empty, or holding only a sweep's
   files; resume only when asked and the sweep hash matches; an advisory ``sweep.lock``.
2. Skip the launches that have a part file; connect to a `distributed.LocalCluster` (one
   thread per worker) or an existing scheduler; resolve the launches with the scenario
   loader (a refused combination is a "bad input" row at once).
3. Submit them (keys ``drake-launch-<launch id>``) and write each result as its part file
   as it arrives (`table.write_part`, atomic), so an interruption loses at most the
   launches in flight.
4. Assemble ``results.parquet`` from the parts (atomic).

Remote workers must import this package and see the scenario's files at the same paths.
Theory: docs/sweeps.md.
"""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import logging
import os
import re
import shutil
import time
from collections import Counter
from pathlib import Path

from drake_launch.errors import DrakeLaunchError, ScenarioError
from drake_launch.output.write import (
    OutputError,
    atomic_write_bytes,
    check_output_folder,
    make_folders,
    remove_folders,
    signals_held,
)
from drake_launch.sweep import table as tbl
from drake_launch.sweep.definition import Sweep
from drake_launch.sweep.worker import run_launch_task

#: The local cluster: worker processes with one thread each (a launch is mostly Python
#: holding the GIL, so launches run side by side in processes, not threads), all on
#: 127.0.0.1, no dashboard; the scheduler's HTTP routes (health, metrics) on a free
#: port of 127.0.0.1 instead of 8787 (taken by any other Dask on the machine).
LOCAL_CLUSTER = dict(threads_per_worker=1, processes=True, host="127.0.0.1",
                     dashboard_address=None, silence_logs=logging.ERROR,
                     scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})


class SweepAborted(DrakeLaunchError):
    """The cluster went away mid-sweep; the finished launches are kept (resume)."""


@dataclasses.dataclass
class SweepReport:
    """What a sweep did.

    Attributes:
        out: the sweep folder.
        table: ``results.parquet``.
        counts: status -> number of launches (all of the sweep's).
        num_launches: the sweep's launches.
        ran: launches run (or resolved as bad input) by this call.
        resumed: launches finished before this call.
        wall_time: this call's wall time [s].
    """

    out: Path
    table: Path
    counts: dict
    num_launches: int
    ran: int
    resumed: int
    wall_time: float


@contextlib.contextmanager
def _folder_lock(out: Path):
    f = open(out / "sweep.lock", "w")  # noqa: SIM115 (held for the whole sweep)
    try:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise DrakeLaunchError(f"{out}: another sweep driver is writing into this "
                                   "folder") from None
        yield
    finally:
        f.close()


_SWEEP_FILES = frozenset({tbl.MANIFEST, tbl.TABLE, "sweep.lock"})
_SWEEP_FOLDERS = frozenset({tbl.PARTS, tbl.TIMESERIES})
#: `atomic_write_bytes`'s temporary file of the manifest or the table (a killed driver's).
_SWEEP_TMP = re.compile(r"^\.(sweep\.json|results\.parquet)\..+$")
#: The figures `drake-launch sweep-plot` writes into the sweep's folder by default
#: (`sweep.plots.sweep_pngs`): a sweep plotted before it is resumed is still a sweep's.
_SWEEP_PLOTS = re.compile(r"^(operability_map|exceedance|parameters)_.+\.png$")


def _is_sweep_output(entry: os.DirEntry) -> bool:
    if entry.is_symlink():
        return False
    if entry.is_dir():
        return entry.name in _SWEEP_FOLDERS
    return entry.is_file() and (entry.name in _SWEEP_FILES or bool(_SWEEP_TMP.match(entry.name))
                                or bool(_SWEEP_PLOTS.match(entry.name)))


def check_sweep_folder(out, flag: str = "--out") -> Path:
    """``out`` as a Path if a sweep may write into it (module docstring, step 1), else
    OutputError naming ``flag``; the checks of `output.write.check_output_folder` (not a
    file, a symbolic link, the current folder or a root; a writable place). Nothing is
    created."""
    return check_output_folder(out, flag, kind="sweep", is_output=_is_sweep_output,
                               reason="a sweep folder holds one sweep's files only")


def _make_folder(out: Path, flag: str) -> list[Path]:
    """Create ``out`` and its missing parents; the folders created, outermost first."""
    created: list[Path] = []
    try:
        make_folders(out, created)
    except OSError as exc:
        remove_folders(created)
        raise OutputError(f"{flag} {out}: cannot write there ({exc.strerror or exc})") from None
    return created


def _undo(out: Path, before: set[str]) -> None:
    """Remove what this call added to ``out`` (it kept no launch)."""
    with signals_held():
        for name in set(os.listdir(out)) - before:
            p = out / name
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
            else:
                with contextlib.suppress(OSError):
                    p.unlink()


def _check_folder(sweep: Sweep, out: Path, resume: bool) -> None:
    old = tbl.read_manifest(out)
    parts = out / tbl.PARTS
    has_parts = parts.is_dir() and any(parts.glob("*.parquet"))
    if old is None:
        if has_parts:
            raise DrakeLaunchError(f"{out}: holds part files but no {tbl.MANIFEST}; "
                                   "choose another --out")
        return
    if not has_parts:  # a sweep that never finished a launch: nothing to keep
        return
    if not resume:
        raise DrakeLaunchError(f"{out}: holds a sweep already ('{old.get('name')}'); resume "
                               "it with --resume or choose another --out")
    if old.get("sweep_hash") != sweep.sweep_hash:
        raise DrakeLaunchError(
            f"--resume: {out} holds another sweep definition (hash "
            f"{str(old.get('sweep_hash'))[:12]}, this one {sweep.sweep_hash[:12]}): the "
            "sweep file, its base scenario or the set overrides changed; choose another --out")


def _connect(workers: int, scheduler: str | None):
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            if Path(scheduler).is_file():
                return Client(scheduler_file=scheduler, timeout="20s"), None
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise DrakeLaunchError(f"--scheduler {scheduler}: cannot connect: {exc}") from None
    cluster = LocalCluster(**LOCAL_CLUSTER, n_workers=workers)
    return Client(cluster), cluster


def _previous_counts(out: Path, ids) -> Counter:
    c = Counter()
    for i in ids:
        part = tbl.read_parquet(tbl.part_path(out, i), "part file", columns=["status"])
        c[part.column(0)[0].as_py()] += 1
    return c


def run_sweep(sweep: Sweep, out: str | Path, *, workers: int = 2, scheduler: str | None = None,
              client=None, resume: bool = False, progress: bool = False) -> SweepReport:
    """Run (or resume) ``sweep`` into the folder ``out``.

    Args:
        sweep: from `load_sweep`.
        out: the sweep folder (created).
        workers: worker processes of the local cluster.
        scheduler: address (tcp://host:port) or scheduler file of an existing cluster.
        client: an existing `distributed.Client` (neither started nor closed here).
        resume: continue the sweep in ``out`` (same sweep hash); without it a folder
            that holds a sweep is refused.
        progress: show the tqdm bar on stderr.

    Raises:
        DrakeLaunchError: the folder is refused, or the scheduler cannot be reached.
        SweepAborted: the cluster went away mid-sweep.
        KeyboardInterrupt: passed on after the cluster is closed (finished launches kept).
    """
    t_start = time.perf_counter()
    if workers < 1:
        raise DrakeLaunchError("--workers: must be at least 1")
    out = check_sweep_folder(out)
    created = _make_folder(out, "--out")
    before = set(os.listdir(out))
    kept = Counter()  # status -> launches this call kept
    try:
        with _folder_lock(out):
            try:
                return _run_locked(sweep, out, workers, scheduler, client, resume, progress,
                                   t_start, kept)
            except BaseException:
                if not kept:
                    _undo(out, before)
                raise
    except BaseException:
        if not kept:
            remove_folders(created)
        raise


def _run_locked(sweep, out, workers, scheduler, client, resume, progress, t_start,
                kept: Counter) -> SweepReport:
    """`run_sweep` in its checked, created and locked folder; ``kept`` counts the
    launches kept."""
    _check_folder(sweep, out, resume)
    manifest = sweep.manifest()
    done = tbl.finished_ids(out)
    known = {launch.launch_id for launch in sweep.launches}
    if done - known:
        raise DrakeLaunchError(f"{out}: {len(done - known)} part files of launches this "
                               "sweep does not have")
    counts = _previous_counts(out, done)
    todo = [launch for launch in sweep.launches if launch.launch_id not in done]
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(sweep.launches), initial=len(done), unit="launch",
                   desc=sweep.name, dynamic_ncols=True, smoothing=0.1)
        bar.set_postfix_str(_not_ok(counts))

    def record(launch, status, reason, summary=None, wall=None, worker=None,
               finished=None, ts=None, cpu=None):
        ts_file = None
        if ts is not None:
            ts_file = f"{tbl.TIMESERIES}/{launch.launch_id}.parquet"
            atomic_write_bytes(out / ts_file, ts)
        tbl.write_part(out, tbl.make_row(launch, tbl.params_flat(launch), status, reason,
                                         summary, wall, worker, finished, ts_file, cpu))
        counts[status] += 1
        kept[status] += 1
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(_not_ok(counts))

    try:
        # The cluster starts first and its workers import Drake while the driver
        # resolves the launches; nothing is submitted before all are resolved.
        with _cluster(workers, scheduler, client, bool(todo)) as c:
            tbl.write_manifest(out, manifest)  # the cluster reached: the sweep starts
            jobs = []
            for launch in todo:
                try:
                    jobs.append((launch, sweep.scenario(launch)))
                except ScenarioError as exc:
                    record(launch, "bad input", str(exc), finished=time.time())
            _warn_steep_seas(jobs)
            if jobs:
                _run_jobs(c, jobs, sweep.keep_timeseries, record)
    finally:
        if bar is not None:
            bar.close()
    table = tbl.assemble(out, manifest, [launch.launch_id for launch in sweep.launches])
    path = tbl.write_table(out, table)
    return SweepReport(out=out, table=path, counts=dict(counts),
                       num_launches=len(sweep.launches), ran=len(todo), resumed=len(done),
                       wall_time=time.perf_counter() - t_start)


def _warn_steep_seas(jobs) -> None:
    """One warning for all the launches whose sea is steeper than observed seas
    (`diagram.inputs.steep_sea`); the workers leave it out of their launches."""
    import warnings

    from drake_launch.diagram.inputs import SeaStateWarning, steep_sea
    from drake_launch.waves.sea_states import SEA_STEEPNESS_WARN

    steep = []
    for launch, scenario in jobs:
        try:
            found = steep_sea(scenario)
        except DrakeLaunchError:  # an unreadable table: that launch's own bad-input row
            continue
        if found is not None:
            steep.append((launch.launch_id, found))
    if steep:
        first, (key, hs, tp, _) = steep[0]
        warnings.warn(SeaStateWarning(
            f"{len(steep)} of {len(jobs)} launches have a sea steeper than observed seas "
            f"(Hs/lambda_p above 1/{1 / SEA_STEEPNESS_WARN:.3g}, e.g. launch {first}: "
            f"{key} Hs {hs:.3g} m, Tp {tp:.3g} s); they run, but such seas break and linear "
            "waves do not describe them"), stacklevel=2)


def _not_ok(counts: Counter) -> str:
    bad = sum(n for s, n in counts.items() if s != "ok")
    parts = [f"{counts[s]} {s}" for s in ("diverged", "bad input", "failed") if counts[s]]
    return f"not ok {bad}" + (f" ({', '.join(parts)})" if parts else "")


async def _warm_up():
    """Run in each worker's event loop before the launches (`Client.run` without waiting
    takes coroutines only): import the simulator (Drake, the compiled Numba kernels from
    their cache) in a side thread, so the worker keeps answering the scheduler."""
    import asyncio
    import importlib

    await asyncio.to_thread(importlib.import_module, "drake_launch.sim.run")


@contextlib.contextmanager
def _cluster(workers, scheduler, client, needed: bool):
    """A client: the given one (kept open), one of ``scheduler``, or of a new local cluster
    (closed on the way out, also on KeyboardInterrupt); None when not ``needed``."""
    if not needed:
        yield None
        return
    cluster = None
    own = client is None
    if own:
        client, cluster = _connect(workers, scheduler)
    try:
        with contextlib.suppress(Exception):
            client.run(_warm_up, wait=False)
        yield client
    finally:
        if own:
            with contextlib.suppress(Exception):
                client.close(timeout=10)
            if cluster is not None:
                with contextlib.suppress(Exception):
                    cluster.close(timeout=20)


def _run_jobs(client, jobs, keep_timeseries, record):
    """Submit (launch, scenario) pairs and record each result as it arrives."""
    import asyncio
    from concurrent.futures import CancelledError

    from distributed import as_completed
    from distributed.comm.core import CommClosedError
    from distributed.scheduler import KilledWorker

    futures = {}
    for launch, scenario in jobs:
        f = client.submit(run_launch_task, launch.launch_id, scenario, keep_timeseries,
                          key=f"drake-launch-{launch.launch_id}")
        futures[f.key] = (f, launch)
    for f in as_completed([f for f, _ in futures.values()]):
        _, launch = futures.pop(f.key)
        try:
            res = f.result()
        except KilledWorker as exc:
            record(launch, "failed", "the launch's worker died each time it ran it "
                   f"(KilledWorker: {exc})", finished=time.time())
            continue
        except (CancelledError, asyncio.CancelledError, CommClosedError) as exc:
            # The cluster, not the launch, failed: no row, so a resume runs it.
            raise SweepAborted(f"the Dask cluster went away ({type(exc).__name__}: {exc}); "
                               f"{len(futures) + 1} launches unfinished: resume with "
                               "--resume") from None
        except Exception as exc:  # e.g. the result could not be sent back
            record(launch, "failed", f"{type(exc).__name__}: {exc}", finished=time.time())
            continue
        finally:
            f.release()
        record(launch, res["status"], res["reason"], res["summary"], res["wall_time"],
               res["worker"], res["finished_at"], res["timeseries"], res["cpu_time"])


__all__ = ["SweepAborted", "SweepReport", "run_sweep"]
