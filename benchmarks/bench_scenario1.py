"""Speed of a launch run: wall time, simulated/wall ratio, derivative evaluations, and the
cost per evaluation of each force system.

    python benchmarks/bench_scenario1.py [SCENARIO] [--set key=value ...] [--repeat N]

Measured on this machine's one core; the issue's target for scenario 1 is a
simulated/wall ratio of at least 20. The per-system figures are the time of one output
evaluation with the system's inputs fixed at states recorded during the run (so the
upstream systems are not counted), averaged over those states.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch

HERE = Path(__file__).resolve().parent
DEFAULT = HERE.parent / "scenarios" / "scenario1_still_water.yaml"


def per_system_cost(ld, states, repeat=50):
    """µs per output calculation of each force system, inputs fixed from the Diagram.

    Each force system's wrench calculation (and ``WettedSurface.CalcWettedSurface``) is
    called directly on a context with fixed inputs, so only the system's own work is
    timed: no cache, no upstream system.
    """
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    out = {}
    calcs = {}
    for name, sys_ in ld.systems.items():
        if hasattr(sys_, "_calc_cache"):  # the work sits in a cache shared by two ports
            calcs[name] = (None, "_calc_cache")
        elif hasattr(sys_, "_calc_solution"):  # the added-mass solve's cache entry
            calcs[name] = (None, "_calc_solution")
        elif hasattr(sys_, "calc_wrenches"):  # returns the wrench rows, no output
            calcs[name] = ("", "calc_wrenches")
        elif name == "wrench_sum":
            calcs[name] = ("", "sum")
        elif hasattr(sys_, "CalcGeneralizedForce"):
            calcs[name] = ("generalized_force", "CalcGeneralizedForce")
        elif hasattr(sys_, "CalcWettedSurface"):
            calcs[name] = ("wetted_surface", "CalcWettedSurface")
    for name, (port_name, method) in calcs.items():
        sys_ = ld.systems[name]
        if port_name is None:
            value = AbstractValue.Make(())
        elif port_name == "":
            value = None
        else:
            value = sys_.GetOutputPort(port_name).Allocate()
            if port_name == "generalized_force":  # a vector port's calc takes the vector
                value = value.get_mutable_value()
        calc = getattr(sys_, method)
        contexts = []
        for x in states:
            ld.plant.SetPositionsAndVelocities(pc, x)
            sc = sys_.GetMyContextFromRoot(ctx)
            own = sys_.CreateDefaultContext()
            for i in range(sys_.num_input_ports()):
                sys_.get_input_port(i).FixValue(own, sys_.get_input_port(i).EvalAbstract(sc))
            contexts.append(own)
        t0 = time.perf_counter()
        for _ in range(repeat):
            for own in contexts:
                if value is None:
                    calc(own)
                else:
                    calc(own, value)
        out[name] = (time.perf_counter() - t0) / (repeat * len(contexts)) * 1e6
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", type=Path, default=DEFAULT)
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--repeat", type=int, default=3, help="runs; the best is reported")
    args = ap.parse_args()
    s = load_scenario(args.scenario, args.overrides)
    ld = make_launch_diagram(s)
    run_launch(launch=ld, duration=0.2)  # warm-up: numba kernels loaded, caches built
    best = None
    for _ in range(args.repeat):
        r = run_launch(launch=ld)
        if best is None or r.stats["wall_time"] < best.stats["wall_time"]:
            best = r
    st = best.stats
    n_samples = len(best.time)
    # The step ends are recorded from the next step's first-stage evaluation (recorder.py):
    # only the last one costs an evaluation of its own.
    evals = st["num_derivative_evaluations"] + 1
    print(f"scenario: {s.name}  ({args.scenario.name})")
    print(f"integrator: {s.simulation.integrator}, accuracy {s.simulation.accuracy:g}, "
          f"max step {s.simulation.max_step:g} s, sampling {s.simulation.sample_rate:g} Hz")
    print(f"simulated time          {st['simulated_time']:10.2f} s")
    print(f"wall time (best of {args.repeat})    {st['wall_time']:10.3f} s")
    print(f"simulated / wall        {st['simulated_time'] / st['wall_time']:10.2f}")
    print(f"integrator steps        {st['num_steps']:10d}")
    print(f"derivative evaluations  {st['num_derivative_evaluations']:10d}  "
          "(the step ends recorded from them, + 1 for the last)")
    print(f"wall time / evaluation  {st['wall_time'] / evals * 1e6:10.1f} µs (everything)")
    print(f"output samples          {n_samples:10d}  (interpolated, no evaluations)")
    rec = ld.systems["recorder"]
    states = [rec.x[i] for i in np.linspace(0, len(rec.x) - 1, 40).astype(int)]
    print("cost of one calculation per system (inputs fixed, 40 states of the run):")
    for name, us in per_system_cost(ld, states).items():
        print(f"  {name:26s} {us:8.1f} µs")


if __name__ == "__main__":
    main()
