"""Speed of sweeps: launches per minute on 1 and 2 local Dask workers, and the wall time of
a 200-launch sweep of short launches.

    python benchmarks/bench_sweep.py [--duration 1.0] [--throughput 60] [--launches 200]

The launches are scenario 1 cut to ``--duration`` simulated seconds, a Monte Carlo set
over the initial ramp angle (22-30 deg) and the friction (0.02-0.10), so every launch
differs and none is refused.

- Throughput: a local cluster of N workers (`run.LOCAL_CLUSTER`) is started and its
  workers warmed (each runs one launch, so Drake's import and Numba's cache loading are
  not counted); then a sweep of ``--throughput`` launches runs on it through `run_sweep`
  (resolution, submission, part files and the table included). launches/min = count /
  wall time x 60. The issue asks 2 workers >= 1.8 x one.
- The 200-launch sweep: `run_sweep` end to end on 2 workers, as the CLI runs it
  (resolving every launch, starting the cluster, the workers' first imports, closing).

The machine is shared: the load average before and after each figure is printed, with
the median wall time of one launch inside its worker and the share of a core it had
(CPU time / wall time of the launch's thread: below 100 % when the workers do not get a
core each), the workers' busy share, and the driver's CPU time per launch (the
driver process runs the local scheduler too).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parent / "scenarios" / "scenario1_still_water.yaml"


def sweep_file(folder: Path, count: int, duration: float, seed: int) -> Path:
    p = folder / f"bench_{count}_{seed}.yaml"
    p.write_text(f"""\
scenario: {SCENARIO}
name: bench_{count}
set:
  simulation.duration: {duration}
monte_carlo:
  count: {count}
  seed: {seed}
  parameters:
    initial.ramp_angle_deg: {{uniform: [22.0, 30.0]}}
    contact.friction: {{uniform: [0.02, 0.10]}}
""")
    return p


def _warm(duration):
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    run_launch(load_scenario(SCENARIO, [f"simulation.duration={duration}"]))
    return os.getpid()


def load() -> str:
    return "load {:.1f}/{:.1f}/{:.1f}".format(*os.getloadavg())


def throughput(workers: int, count: int, duration: float, tmp: Path) -> dict:
    from distributed import Client, LocalCluster

    from drake_launch.sweep import load_sweep, read_results, run_sweep
    from drake_launch.sweep.run import LOCAL_CLUSTER

    sw = load_sweep(sweep_file(tmp, count, duration, seed=workers))
    with LocalCluster(**LOCAL_CLUSTER, n_workers=workers) as cluster, Client(cluster) as c:
        c.run(_warm, duration)  # on every worker
        before = load()
        t0, cpu0 = time.perf_counter(), time.process_time()
        report = run_sweep(sw, tmp / f"tp{workers}", client=c)
        wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    df, _ = read_results(tmp / f"tp{workers}")
    assert report.counts.get("ok") == count, report.counts
    # busy: the workers' share of the wall time spent inside launches (1 = no idle time).
    return dict(workers=workers, count=count, wall=wall, per_min=count / wall * 60.0,
                in_worker=statistics.median(df.launch_wall_time_s),
                core=df.launch_cpu_time_s.sum() / df.launch_wall_time_s.sum(),
                busy=df.launch_wall_time_s.sum() / (workers * wall),
                driver_ms=cpu / count * 1e3, load=f"{before} -> {load()}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=1.0, help="simulated s per launch")
    ap.add_argument("--throughput", type=int, default=60, help="launches per throughput run")
    ap.add_argument("--launches", type=int, default=200, help="launches of the full sweep")
    args = ap.parse_args()

    from drake_launch.sweep import load_sweep, run_sweep

    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        rows = [throughput(w, args.throughput, args.duration, tmp) for w in (1, 2)]
        for r in rows:
            print(f"{r['workers']} worker(s): {r['count']} launches of {args.duration:g} s in "
                  f"{r['wall']:.1f} s = {r['per_min']:.0f} launches/min (median "
                  f"{r['in_worker']:.3f} s per launch in its worker, which had "
                  f"{r['core']:.0%} of a core; workers busy {r['busy']:.0%}, driver CPU "
                  f"{r['driver_ms']:.1f} ms per launch; "
                  f"{r['load']})")
        print(f"speed-up 2 vs 1 worker: {rows[1]['per_min'] / rows[0]['per_min']:.2f} "
              "(target: >= 1.8)")
        # The same ratio per share of a core the launches had: what the sweep machinery
        # gives when each worker has a core (an extrapolation, labelled as such).
        per_core = [r["per_min"] / (r["workers"] * r["core"]) for r in rows]
        print(f"  per core the launches had: {per_core[0]:.0f} vs {per_core[1]:.0f} "
              f"launches/min per worker-core, i.e. {2 * per_core[1] / per_core[0]:.2f} x "
              "with a core for each worker (extrapolated)")

        sw = load_sweep(sweep_file(tmp, args.launches, args.duration, seed=7))
        t0 = time.perf_counter()
        for launch in sw.launches:
            sw.scenario(launch)
        resolve = time.perf_counter() - t0
        before = load()
        t0 = time.perf_counter()
        report = run_sweep(sw, tmp / "full", workers=2)
        wall = time.perf_counter() - t0
        print(f"{args.launches}-launch sweep on 2 workers, end to end: {wall:.1f} s "
              f"({report.counts}); of which resolving the launches on the driver "
              f"~{resolve:.1f} s; {before} -> {load()}")


if __name__ == "__main__":
    main()
