"""Speed of a launch run: wall time, simulated/wall ratio, derivative evaluations, and the
cost per evaluation of each effect of the force host.

    python benchmarks/bench_scenario1.py [SCENARIO] [--set key=value ...] [--repeat N]

Measured on this machine (the targets are in `run.py`'s table). The per-effect figures
(`per_effect_cost`) are the host's own pass (`HullForces.calc_pass`) taken apart at plant
states recorded during the run: for each state the host builds the `Evaluation`
(`HullForces.evaluation`, timed as "(host) evaluation"), then every effect's ``calc``
(and its ``wrenches``) is called in the host's order on it, with the earlier effects'
results in ``ev.results`` as in a real pass, and timed by itself; then the rows are
summed ("(host) rows and sum"), the inertia solve is timed ("added_mass"), and the
derivatives of an effect's own states ("radiation derivatives": the memory's state
equation, which the host's `DoCalcTimeDerivatives` takes from the same pass). A pose or
velocity gather that several effects share (`Evaluation.pose`) is counted in the first
effect that asks, as in the real pass. An effect's own states (the memory) are at their
initial values: the recorder keeps the plant's. No cache, no Diagram, no port: only the
host's and the effects' own work (their total is about one host pass and its
derivatives; the Diagram around it adds Drake's part, `floor.py`). The pass taken apart
is checked against `HullForces.calc_pass` (the same sums and τ, bit for bit).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch

HERE = Path(__file__).resolve().parent
DEFAULT = HERE.parent / "scenarios" / "scenario1_still_water.yaml"


def per_effect_cost(ld, states, times=None, repeat: int = 5) -> dict:
    """µs per call of each effect of ``ld``'s force host at plant states ``states`` (at
    times ``times``; 0 when None), in the host's order: ``{"(host) evaluation": µs,
    <effect name>: µs, ..., "(host) rows and sum": µs, "added_mass": µs}`` (module
    docstring); the best of ``repeat`` passes over the states, each the mean over them."""
    from drake_launch.forces.wrench_sum import sum_rows

    host = ld.forces
    times = [0.0] * len(states) if times is None else list(times)
    contexts = []
    for t, x in zip(times, states, strict=True):
        root = ld.create_context()
        root.SetTime(t)
        ld.plant.SetPositionsAndVelocities(ld.plant_context(root), x)
        contexts.append(host.GetMyContextFromRoot(root))
    host.calc_pass(contexts[0])  # every kernel loaded
    clock = time.perf_counter
    t0 = clock()
    for _ in range(1000):
        clock()
    tick = (clock() - t0) / 1000  # one read of the clock: taken off each timed call
    with_states = [e for e in host.effects if e.num_states]
    names = (["(host) evaluation"] + [e.NAME for e in host.effects] + ["(host) rows and sum"]
             + ([host.solve.NAME] if host.solve is not None else [])
             + [f"{e.NAME} derivatives" for e in with_states])
    best = dict.fromkeys(names, np.inf)

    def one_pass(hc, spent):
        """The host's `calc_pass`, step by step, each step's time added to ``spent``."""
        t0 = clock()
        ev = host.evaluation(hc)
        spent["(host) evaluation"] += clock() - t0 - tick
        parts = []
        for e in host.effects:
            with_rows = len(e.body_indices) > 0  # as the host: an effect with rows
            t0 = clock()
            result = e.calc(ev)
            rows = e.wrenches(result) if with_rows else None
            spent[e.NAME] += clock() - t0 - tick
            ev.results[e.NAME] = result
            if with_rows:
                parts.append(rows)
        t0 = clock()
        for port, _, _ in host._extra:  # users' systems' rows, read from the Diagram
            parts.append(port.Eval(hc).reshape(-1, 6))
        rows = np.concatenate(parts) if parts else np.zeros((0, 6))
        net = sum_rows(rows, host._slot, host._nb)
        spent["(host) rows and sum"] += clock() - t0 - tick
        solution = None
        if host.solve is not None:
            lists = host._lists.Eval(hc) if host._lists is not None else ()
            t0 = clock()
            solution = host.solve.solve(ev, net, lists)
            spent[host.solve.NAME] += clock() - t0 - tick
        for e in with_states:  # the host's DoCalcTimeDerivatives, from the same pass
            t0 = clock()
            e.derivatives(ev, ev.results[e.NAME])
            spent[f"{e.NAME} derivatives"] += clock() - t0 - tick
        return net, solution

    # The pass taken apart is the host's own: the same sums and solution, bit for bit.
    net, solution = one_pass(contexts[0], dict.fromkeys(names, 0.0))
    ref = host.calc_pass(contexts[0])
    same = np.array_equal(net, ref.net) and (solution is None or np.array_equal(
        solution.tau, ref.solution.tau))
    if not same:
        raise RuntimeError("per_effect_cost: the pass taken apart differs from "
                           "HullForces.calc_pass (the host changed: update one_pass)")
    for _ in range(repeat):
        spent = dict.fromkeys(names, 0.0)
        for hc in contexts:
            one_pass(hc, spent)
        for k in names:
            best[k] = min(best[k], spent[k] / len(contexts) * 1e6)
    return best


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
    # The recorder holds the last run's step ends (the best run's equal them: same steps).
    rec = ld.systems["recorder"]
    pick = np.linspace(0, len(rec.x) - 1, 40).astype(int)
    cost = per_effect_cost(ld, [rec.x[i] for i in pick], [rec.t[i] for i in pick])
    print(f"cost of one call per effect (the host's pass taken apart, {len(pick)} states of "
          "the run, best of 5):")
    for name, us in cost.items():
        print(f"  {name:26s} {us:8.1f} µs")
    print(f"  {'total':26s} {sum(cost.values()):8.1f} µs")


if __name__ == "__main__":
    main()
