"""drake-launch's speed in the table the project's targets are stated in: the launches' speed
and their cost per evaluation against Drake's floor, their accuracy, the panel kernel
against Capytaine, and sweeps.

    python benchmarks/run.py [--quick] [--repeat 5] [--sweep-launches 40]

Rows (measured on this machine, in this run; nothing is read from earlier runs):

- **Launches** (scenario 1 with the paper's model, scenario 1 with BEM, the rough head seas
  Hs 3 m with 200 components):
  - simulated / wall: the MEDIAN of --repeat runs of the CLI, ``drake-launch run SCENARIO
    --out <tmp> --no-progress --no-figures``, each a process of its own, after one
    warm-up run (so the numba kernels load from their cache); read from each run's
    ``summary.json`` (``simulated_to_wall_time_ratio``: the simulation alone, the
    start-up excluded; ``integrator.num_derivative_evaluations``). The CLI runs this
    checkout's code (its folder first on PYTHONPATH). Targets 60x, 45x, 15x.
  - one evaluation / floor (b): one `EvalTimeDerivatives` of the launch Diagram, in this
    process at 20 plant states recorded in a run (`floor.recorded_states`), as a multiple
    of the floor (b) of `floor.py` (the plant and one Python system writing a zero
    generalized force) measured in the same alternating blocks (`floor.drake_floor`, best
    block of each). Targets 10x, 12x, 25x. Printed with it: floor (a) (the plant alone),
    the compiled kernels' time (`floor.KernelTimer`) and each effect's cost
    (`bench_scenario1.per_effect_cost`).
- **Accuracy** (skipped with --quick): the in-process run at the default settings against
  a tight-tolerance reference (runge_kutta5, accuracy 1e-7, max step 0.01 s): the
  water-entry time, the exit velocity (at the end of the last ramp contact), the peak
  accelerations, the peak specific force and the peak contact force, as relative
  differences; within 1 %.
- **Hydrostatics against Capytaine**: a 2,912-panel ellipsoid hull (6 x 2.8 x 1.5 m
  semi-axes) at 20 random poses (heel and trim to 25 deg, heave +-1 m) clipped at the
  still-water plane: the immersed volume and the centre of buoyancy's horizontal
  position (the line of action of the buoyancy) from the package's panel kernel
  (`geometry.panels.clip_triangles` + `integrate_linear_pressure`) and from Capytaine
  (`Mesh.immersed_part()`, `disp_volume`, `center_of_buoyancy`), each timed per pose;
  agreement asked: volume 1e-6 relative, centre 1 mm.
- **Sweeps** (skipped with --quick): launches per minute per worker on 1 and 2 local Dask
  workers (`bench_sweep.throughput`, 1 s launches of scenario 1); 2 workers >= 1.8 x
  one. The machine's load average is printed with it: a busy machine lowers the ratio.

The machine is shared and its speed drifts: the load average is printed at the start.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))

from bench_scenario1 import per_effect_cost  # noqa: E402
from floor import drake_floor, recorded_states  # noqa: E402

SCENARIOS = REPO / "scenarios"
# (label, file, simulated / wall at least, one evaluation / floor (b) at most)
LAUNCHES = (
    ("scenario 1, paper model", "scenario1_still_water.yaml", 60.0, 10.0),
    ("scenario 1, BEM model", "scenario1_bem.yaml", 45.0, 12.0),
    ("rough head seas Hs 3 m, 200 components", "rough_head_seas_hs3.yaml", 15.0, 25.0),
)
REFERENCE = ["simulation.integrator=runge_kutta5", "simulation.accuracy=1e-7",
             "simulation.max_step=0.01"]
ACCURACY_LIMIT = 0.01


def cli_command() -> list[str]:
    """The ``drake-launch`` console script beside this interpreter (or on PATH); else the
    CLI module run by this interpreter."""
    exe = Path(sys.executable).with_name("drake-launch")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("drake-launch")
    return [found] if found else [sys.executable, "-m", "drake_launch.cli"]


def cli_env() -> dict:
    """This process's environment with the checkout first on PYTHONPATH, so that the CLI
    runs this checkout's code (not an installed copy's)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH")]))
    return env


def cli_package_path() -> str:
    """Where this interpreter imports drake_launch from with `cli_env` (the CLI's)."""
    code = "import drake_launch; print(drake_launch.__file__)"
    out = subprocess.run([sys.executable, "-c", code], env=cli_env(), capture_output=True,
                         text=True, check=True)
    return out.stdout.strip()


def cli_run(path: Path, out: Path) -> dict:
    """One ``drake-launch run`` of ``path`` into ``out``; its ``summary.json``."""
    cmd = cli_command() + ["run", str(path), "--out", str(out), "--no-progress",
                           "--no-figures"]
    p = subprocess.run(cmd, env=cli_env(), capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr[-2000:]}")
    return json.loads((out / "summary.json").read_text())


def cli_figures(path: Path, repeat: int) -> dict:
    """The median simulated / wall ratio and evaluation count of ``repeat`` CLI runs of
    ``path``, after one warm-up run (module docstring); every run's ratio in ``ratios``."""
    with tempfile.TemporaryDirectory(prefix="bench_cli_") as d:
        cli_run(path, Path(d) / "warm-up")
        runs = [cli_run(path, Path(d) / f"run{k}") for k in range(repeat)]
    ratios = [r["simulated_to_wall_time_ratio"] for r in runs]
    evals = [r["integrator"]["num_derivative_evaluations"] for r in runs]
    return dict(ratio=statistics.median(ratios), ratios=ratios,
                evals=statistics.median(evals),
                steps=statistics.median(r["integrator"]["num_steps"] for r in runs),
                wall=statistics.median(r["wall_time_s"] for r in runs),
                startup=statistics.median(r["startup_time_s"] or 0.0 for r in runs))


def evaluation_figures(path: Path) -> dict:
    """In this process: one run of ``path`` (its result, for the accuracy rows), then at 20
    of its recorded states the real evaluation against the floors (`floor.drake_floor`)
    and each effect's cost (`bench_scenario1.per_effect_cost`)."""
    from drake_launch.diagram.launch_diagram import make_launch_diagram
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    ld = make_launch_diagram(load_scenario(path))
    result = run_launch(launch=ld)
    states, times = recorded_states(ld, 20)
    f = drake_floor(ld, states, times)
    f["effects"] = per_effect_cost(ld, states, times)
    f["result"] = result
    return f


def outcome_metrics(r) -> dict:
    """The quantities the accuracy check compares (module docstring)."""
    S = r.summary
    last = S["last_ramp_contact_end_time"]
    k = np.flatnonzero(r.steps["time"] >= (last if last is not None else np.inf))
    i = int(k[0]) if k.size else -1
    pa = S["peak_acceleration"]
    return {
        "water entry time": S["water_entry_time"],
        "exit velocity x": r.steps["module_vx"][i],
        "exit velocity z": r.steps["module_vz"][i],
        "peak |a|": pa["magnitude"]["value_m_s2"],
        "peak a_x": pa["ax"]["value_m_s2"],
        "peak a_z": pa["az"]["value_m_s2"],
        "peak specific force": S["peak_specific_force_g"]["value_g"],
        "peak contact force": S["peak_contact_force"]["value_N"],
    }


def accuracy(path: Path, default_result) -> dict:
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    ref = outcome_metrics(run_launch(load_scenario(path, REFERENCE)))
    got = outcome_metrics(default_result)
    return {k: (got[k] - ref[k]) / abs(ref[k]) if ref[k] else 0.0 for k in ref
            if ref[k] is not None and got[k] is not None}


def hydrostatics_vs_capytaine(poses: int = 20, seed: int = 1) -> dict:
    import capytaine as cpt
    import trimesh
    from scipy.spatial.transform import Rotation

    from drake_launch.geometry.panels import clip_triangles, integrate_linear_pressure

    hull = trimesh.creation.uv_sphere(radius=1.0, count=[28, 28])
    hull.apply_scale([6.0, 2.8, 1.5])
    V, F = np.asarray(hull.vertices), np.asarray(hull.faces)
    rng = np.random.default_rng(seed)
    X = [(Rotation.from_euler("xyz", rng.uniform(-25, 25, 3), degrees=True).as_matrix(),
          np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)]))
         for _ in range(poses)]

    def ours(R, p):
        tri = (V @ R.T + p)[F]
        wp = clip_triangles(tri, -tri[..., 2])  # depth below z_W = 0
        f, m = integrate_linear_pressure(wp.sub_vertices, wp.sub_area_vectors,
                                         wp.sub_depths, np.zeros(3))
        return f[2], -m[1] / f[2], m[0] / f[2]  # V; x, y of the buoyancy's line of action

    def capytaine(R, p):
        im = cpt.Mesh(vertices=V @ R.T + p, faces=F).immersed_part()
        return (im.disp_volume, *im.center_of_buoyancy[:2])

    ours(*X[0])
    capytaine(*X[0])
    t0 = time.perf_counter()
    a = np.array([ours(*x) for x in X])
    t_ours = (time.perf_counter() - t0) / poses
    t0 = time.perf_counter()
    b = np.array([capytaine(*x) for x in X])
    t_cpt = (time.perf_counter() - t0) / poses
    return dict(panels=len(F), poses=poses, ours_ms=t_ours * 1e3, capytaine_ms=t_cpt * 1e3,
                ratio=t_cpt / t_ours, volume_rel=float(np.max(np.abs(a[:, 0] - b[:, 0])
                                                              / b[:, 0])),
                centre_m=float(np.max(np.abs(a[:, 1:] - b[:, 1:]))))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="launches and hydrostatics only (no reference runs, no sweeps)")
    ap.add_argument("--repeat", type=int, default=5,
                    help="CLI runs per launch after one warm-up; the median counts")
    ap.add_argument("--sweep-launches", type=int, default=40,
                    help="launches per sweep throughput figure")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")
    rows = []  # (what, figure, target, met)
    print(f"load average at start: {os.getloadavg()[0]:.2f} (2-core machine: 0 is idle)")
    print(f"CLI: {' '.join(cli_command())} (drake_launch from {cli_package_path()})\n")

    for label, name, target, multiple in LAUNCHES:
        c = cli_figures(SCENARIOS / name, args.repeat)
        rows.append((f"{label}: simulated / wall", f"{c['ratio']:.1f}", f">= {target:g}",
                     c["ratio"] >= target))
        print(f"{label} ({name}): x{c['ratio']:.1f} median of {args.repeat} CLI runs ("
              + ", ".join(f"{r:.1f}" for r in c["ratios"])
              + f"), {c['wall']:.3f} s wall, {c['steps']:.0f} steps, {c['evals']:.0f} "
              f"evaluations, start-up {c['startup']:.1f} s (not in the ratio)")
        f = evaluation_figures(SCENARIOS / name)
        rows.append((f"{label}: one evaluation / floor (b)",
                     f"{f['real_per_floor']:.1f} ({f['real_us']:.0f} / {f['floor_us']:.0f} µs)",
                     f"<= {multiple:g}", f["real_per_floor"] <= multiple))
        evals_s = c["evals"] * 1e-6
        print(f"  one evaluation in-process {f['real_us']:.0f} µs; floor (a) the plant alone "
              f"{f['plant_us']:.0f} µs, (b) the plant + one Python system {f['floor_us']:.0f} "
              f"µs; the compiled kernels {f['kernel_us']:.0f} µs ({f['kernel_calls']:.0f} "
              f"calls); at {c['evals']:.0f} evaluations (b) alone allows at most "
              f"x{f['result'].stats['simulated_time'] / (f['floor_us'] * evals_s):.0f}")
        print("  µs per call: " + ", ".join(
            f"{k} {v:.0f}" for k, v in sorted(f["effects"].items(), key=lambda kv: -kv[1])))
        if not args.quick:
            acc = accuracy(SCENARIOS / name, f["result"])
            worst = max(acc, key=lambda k: abs(acc[k]))
            rows.append((f"{label}: worst difference to the tight reference",
                         f"{100 * acc[worst]:+.2f} % ({worst})",
                         f"<= {100 * ACCURACY_LIMIT:g} %",
                         abs(acc[worst]) <= ACCURACY_LIMIT))
            print("  against runge_kutta5 at 1e-7: " + ", ".join(
                f"{k} {100 * v:+.2f} %" for k, v in acc.items()))

    h = hydrostatics_vs_capytaine()
    rows.append((f"hydrostatics, {h['panels']} panels: Capytaine time / ours",
                 f"{h['ratio']:.0f} ({h['capytaine_ms']:.1f} / {h['ours_ms']:.2f} ms)", "—",
                 None))
    rows.append(("hydrostatics: volume, centre against Capytaine",
                 f"{h['volume_rel']:.1e} rel, {h['centre_m'] * 1e3:.2f} mm",
                 "1e-6, 1 mm", h["volume_rel"] <= 1e-6 and h["centre_m"] <= 1e-3))

    if not args.quick:
        from bench_sweep import throughput

        with tempfile.TemporaryDirectory() as d:
            tp = [throughput(w, args.sweep_launches, 1.0, Path(d)) for w in (1, 2)]
        for r in tp:
            rows.append((f"sweep, {r['workers']} worker(s): launches / min per worker",
                         f"{r['per_min'] / r['workers']:.0f}", "—", None))
            print(f"sweep {r['workers']} worker(s): {r['count']} launches in {r['wall']:.1f} s "
                  f"= {r['per_min']:.0f} launches / min ({r['load']}; the launches had "
                  f"{r['core']:.0%} of a core)")
        speedup = tp[1]["per_min"] / tp[0]["per_min"]
        rows.append(("sweep: 2 workers / 1", f"{speedup:.2f}", ">= 1.8", speedup >= 1.8))

    print(f"\nload average at the end: {os.getloadavg()[0]:.2f}")
    w = max(len(r[0]) for r in rows)
    f = max(len(r[1]) for r in rows)
    print(f"\n{'what':{w}}  {'figure':>{f}}  {'target':>10}  met")
    for what, fig, target, met in rows:
        mark = "—" if met is None else ("yes" if met else "NO")
        print(f"{what:{w}}  {fig:>{f}}  {target:>10}  {mark}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
