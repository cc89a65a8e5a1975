"""drake-launch's speed in one table: the launches, their accuracy, the panel kernel against
Capytaine, and sweeps.

    python benchmarks/run.py [--quick] [--repeat 3] [--sweep-launches 40]

Rows (measured on this machine, in this run; nothing is read from earlier runs):

- **Launches** (scenario 1 with the paper's model, scenario 1 with BEM, the rough head seas
  Hs 3 m with 200 components): simulated / wall time of the simulation (best of
  --repeat; the start-up, i.e. the Diagram build and the kernels' first evaluation, is
  excluded and shown apart), integrator steps, derivative evaluations (the recorder reads
  each step end from the next step's first stage: +1 for the last), wall time per
  evaluation, and the cost of one calculation of each system
  with its inputs fixed (`bench_scenario1.per_system_cost`). Beside them, the floor of the
  Diagram's wiring (`floor.py`: the same Diagram with every Python system reduced to
  reading its inputs and writing stored outputs) and the highest ratio it allows at the
  run's evaluation count, whatever the physics costs; and the time spent inside the
  compiled kernels (`floor.KernelTimer`, in the same alternating blocks), with which that
  floor gives the highest ratio any rewriting of the Python between the systems could
  reach at this evaluation count with the same kernel calls.
- **Accuracy** (skipped with --quick): each launch at its default settings against a
  tight-tolerance reference (runge_kutta5, accuracy 1e-7, max step 0.01 s): the
  water-entry time, the exit velocity (at the end of the last ramp contact), the peak
  accelerations, the peak specific force and the peak contact force, as relative
  differences; the issue asks for 1 %.
- **Hydrostatics against Capytaine**: a 2,912-panel ellipsoid hull (6 x 2.8 x 1.5 m
  semi-axes) at 20 random poses (heel and trim to 25 deg, heave +-1 m) clipped at the
  still-water plane: the immersed volume and the centre of buoyancy's horizontal
  position (the line of action of the buoyancy) from the package's panel kernel
  (`geometry.panels.clip_triangles` + `integrate_linear_pressure`) and from Capytaine
  (`Mesh.immersed_part()`, `disp_volume`, `center_of_buoyancy`), each timed per pose;
  agreement asked: volume 1e-6 relative, centre 1 mm.
- **Sweeps** (skipped with --quick): launches per minute on 1 and 2 local Dask workers
  (`bench_sweep.throughput`, 1 s launches of scenario 1); the issue asks 2 workers >= 1.8 x
  one. The machine's load average is printed with it: a busy machine lowers the ratio.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from bench_scenario1 import per_system_cost  # noqa: E402
from floor import topology_floor  # noqa: E402

SCENARIOS = HERE.parent / "scenarios"
LAUNCHES = (
    ("scenario 1, paper model", "scenario1_still_water.yaml", 50.0),
    ("scenario 1, BEM model", "scenario1_bem.yaml", 40.0),
    ("rough head seas Hs 3 m, 200 components", "rough_head_seas_hs3.yaml", 15.0),
)
REFERENCE = ["simulation.integrator=runge_kutta5", "simulation.accuracy=1e-7",
             "simulation.max_step=0.01"]
ACCURACY_LIMIT = 0.01


def launch_figures(path: Path, repeat: int) -> dict:
    from drake_launch.diagram.launch_diagram import make_launch_diagram
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    s = load_scenario(path)
    t0 = time.perf_counter()
    ld = make_launch_diagram(s)
    startup = time.perf_counter() - t0  # + the first run's warm-up evaluation, below
    best = None
    for k in range(repeat):
        r = run_launch(launch=ld)
        if k == 0:
            startup += r.stats["startup_time"]
        if best is None or r.stats["wall_time"] < best.stats["wall_time"]:
            best = r
    st = best.stats
    rec = ld.systems["recorder"]
    pick = np.linspace(0, len(rec.x) - 1, 20).astype(int)
    states = [rec.x[i] for i in pick]
    times = [rec.t[i] for i in pick]
    floor = topology_floor(ld, states, times)
    bound_us = floor["floor_us"] + floor["kernel_us"]
    return dict(result=best, ratio=st["simulated_time"] / st["wall_time"],
                eval_us=floor["real_us"], floor_us=floor["floor_us"],
                # the floor's time for this run's evaluations: the highest ratio the
                # wiring allows at this evaluation count, with the physics free
                floor_ratio=st["simulated_time"] / (floor["floor_us"] * 1e-6
                                                    * st["num_derivative_evaluations"]),
                kernel_us=floor["kernel_us"], kernel_calls=floor["kernel_calls"],
                # ... and with the compiled kernels' own time added: the highest ratio
                # any Python glue between the systems could reach with the same calls
                bound_ratio=st["simulated_time"] / (bound_us * 1e-6
                                                    * st["num_derivative_evaluations"]),
                wall=st["wall_time"], steps=st["num_steps"],
                evals=st["num_derivative_evaluations"],
                # the step ends are recorded from the next step's first stage
                # (recorder.py): only the last costs an evaluation of its own
                us_per_eval=st["wall_time"] / (st["num_derivative_evaluations"] + 1) * 1e6,
                startup=startup,
                systems=per_system_cost(ld, states, repeat=20))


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
    ap.add_argument("--repeat", type=int, default=3, help="runs per launch; the best counts")
    ap.add_argument("--sweep-launches", type=int, default=40,
                    help="launches per sweep throughput figure")
    args = ap.parse_args(argv)
    rows = []  # (what, figure, target, met)
    print(f"load average at start: {os.getloadavg()[0]:.2f} (2-core machine: 0 is idle)\n")

    for label, name, target in LAUNCHES:
        f = launch_figures(SCENARIOS / name, args.repeat)
        rows.append((f"{label}: simulated / wall", f"{f['ratio']:.1f}", f">= {target:g}",
                     f["ratio"] >= target))
        print(f"{label} ({name}): x{f['ratio']:.1f}, {f['wall']:.3f} s wall, "
              f"{f['steps']} steps, {f['evals']} evaluations (+1 to record the last step), "
              f"{f['us_per_eval']:.0f} µs per evaluation, start-up {f['startup']:.1f} s")
        print("  µs per calculation: " + ", ".join(
            f"{k} {v:.0f}" for k, v in sorted(f["systems"].items(), key=lambda kv: -kv[1])))
        print(f"  one evaluation outside the Simulator {f['eval_us']:.0f} µs; the Diagram's "
              f"wiring with no work in its systems (benchmarks/floor.py) {f['floor_us']:.0f} "
              f"µs, which at {f['evals']} evaluations allows at most x{f['floor_ratio']:.0f}; "
              f"the compiled kernels {f['kernel_us']:.0f} µs ({f['kernel_calls']:.0f} calls), "
              f"with which the wiring allows at most x{f['bound_ratio']:.0f}")
        rows.append((f"{label}: ratio the wiring alone allows", f"{f['floor_ratio']:.0f}",
                     "—", None))
        rows.append((f"{label}: ratio the wiring and the kernels allow",
                     f"{f['bound_ratio']:.0f}", "—", None))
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
            rows.append((f"sweep, {r['workers']} worker(s): launches / min",
                         f"{r['per_min']:.0f}", "—", None))
            print(f"sweep {r['workers']} worker(s): {r['count']} launches in {r['wall']:.1f} s "
                  f"({r['load']}; the launches had {r['core']:.0%} of a core)")
        speedup = tp[1]["per_min"] / tp[0]["per_min"]
        rows.append(("sweep: 2 workers / 1", f"{speedup:.2f}", ">= 1.8", speedup >= 1.8))

    w = max(len(r[0]) for r in rows)
    print(f"\n{'':{w}}  {'figure':>32}  {'target':>10}  met")
    for what, fig, target, met in rows:
        mark = "—" if met is None else ("yes" if met else "NO")
        print(f"{what:{w}}  {fig:>32}  {target:>10}  {mark}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
