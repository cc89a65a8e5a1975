"""Cost of the waves in a rough-sea run: the wave kinematics at the panel count in use
for 50, 200 and 1000 components, and a rough-sea scenario's simulated/wall ratio.

    python benchmarks/bench_waves.py [SCENARIO] [--set key=value ...]

The issue's target: a simulated/wall ratio of at least 5 with 200 components.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from drake_launch.waves.sea import wave_field_for

HERE = Path(__file__).resolve().parent
DEFAULT = HERE.parent / "scenarios" / "rough_head_seas_hs3.yaml"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", type=Path, default=DEFAULT)
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    args = ap.parse_args()
    s = load_scenario(args.scenario, args.overrides)
    ld = make_launch_diagram(s)
    ws = ld.effects["wetted_surface"]
    nv = len(ws.panel_set.p_BV_B)
    nf = len(ws.panel_set.faces)
    print(f"scenario: {s.name}: {nf} panels, {nv} vertices on {len(ws.bodies)} hulls")
    rng = np.random.default_rng(0)
    # Vertices spread over the hulls' region, half of them below the surface.
    P = np.column_stack([rng.uniform(-5, 25, nv), rng.uniform(-4, 4, nv),
                         rng.uniform(-3, 3, nv)])
    print("wave kinematics at every vertex (elevation, its rates, Froude-Krylov pressure, "
          "water velocity):")
    for n in (50, 200, 1000):
        s.waves.spectrum.components = n
        f = wave_field_for(s)
        f.surface(P, 20.0)
        reps = 200 if n < 1000 else 50
        t0 = time.perf_counter()
        for i in range(reps):
            f.surface(P, 20.0 + 0.01 * i)
        us = (time.perf_counter() - t0) / reps * 1e6
        print(f"  {n:5d} components: {us:9.1f} µs per evaluation "
              f"({us / (n * nv) * 1e3:.2f} ns per vertex-component)")
    s = load_scenario(args.scenario, args.overrides)
    ld = make_launch_diagram(s)
    run_launch(launch=ld, duration=0.2)
    r = run_launch(launch=ld)
    st = r.stats
    print(f"rough-sea run ({s.waves.spectrum.components} components, "
          f"{st['simulated_time']:.0f} s): wall {st['wall_time']:.2f} s, simulated/wall "
          f"{st['simulated_time'] / st['wall_time']:.2f}, {st['num_steps']} steps, "
          f"{st['num_derivative_evaluations']} derivative evaluations")


if __name__ == "__main__":
    main()
