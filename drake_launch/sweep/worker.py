"""What a Dask worker runs for one launch: `run_launch_task`.

The task receives the launch's resolved `Scenario` (a plain dataclass, pickled by Dask)
and builds its own Diagram; no Drake object crosses a process boundary. It never raises:
a divergence, a refused input or any exception becomes the status and reason of the
returned outcome, so one launch cannot stop a sweep. (A worker process that dies is
Dask's business: it reruns the task elsewhere, and the driver turns a task that killed
too many workers into a "failed" row.)
"""

from __future__ import annotations

import functools
import os
import socket
import time


def worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


@functools.cache
def _quiet_sea_warnings() -> None:
    """Leave the steep-sea warning out of this worker's launches: the driver gives it once
    for the sweep (`run._warn_steep_seas`). Installed once per process (`functools.cache`):
    changing the filters again would make every other warning (a radiation fit, a BEM
    range) show again at every launch."""
    import warnings

    from drake_launch.diagram.inputs import SeaStateWarning

    warnings.filterwarnings("ignore", category=SeaStateWarning)


def run_launch_task(launch_id: str, scenario, keep_timeseries: bool) -> dict:
    """Run one launch.

    Returns:
        dict with ``status`` (ok / diverged / bad input / failed), ``reason`` (str),
        ``summary`` (the run summary, or None), ``wall_time`` [s] (Diagram build to
        summary), ``cpu_time`` [s] (this thread's CPU time over the same span),
        ``worker`` ("host:pid"), ``finished_at`` (Unix time) and ``timeseries`` (Parquet
        bytes of the sampled columns when asked and ok, else None).
    """
    from drake_launch.errors import DrakeLaunchError, SimulationDiverged
    from drake_launch.sim.run import run_launch

    t0, c0 = time.perf_counter(), time.thread_time()
    summary = ts = None
    status, reason = "ok", ""
    _quiet_sea_warnings()
    try:
        result = run_launch(scenario)
        summary = result.summary
        if keep_timeseries:
            from drake_launch.sweep.table import timeseries_bytes

            ts = timeseries_bytes(result.columns, launch_id)
    except SimulationDiverged as exc:
        status, reason = "diverged", str(exc)
    except DrakeLaunchError as exc:  # a scenario, mesh or model the builder refuses
        status, reason = "bad input", str(exc)
    except Exception as exc:  # any other failure is this launch's row, not the sweep's end
        status, reason = "failed", f"{type(exc).__name__}: {exc}"
    return {"status": status, "reason": reason, "summary": summary,
            "wall_time": time.perf_counter() - t0, "cpu_time": time.thread_time() - c0,
            "worker": worker_name(),
            "finished_at": time.time(), "timeseries": ts}
