"""The Drake floor of a launch's evaluation: what one `EvalTimeDerivatives` costs with Drake's
part alone, beside what the real launch Diagram costs at the same states.

    python benchmarks/floor.py [SCENARIO] [--set key=value ...] [--states 20] [--blocks 5]
                               [--repeat 10]

Three Diagrams, each evaluated at the same plant states recorded in a run of SCENARIO
(and at their times), with the cache invalidated before every evaluation (the plant's
state is set anew each time, as an integrator's stage sets it):

- **real**: the launch Diagram (`make_launch_diagram`: the plant, the sea, the force host
  `HullForces` with every effect and the inertia solve, the recorder). The host's own
  continuous states (a radiation memory) stay at their initial values: the recorder keeps
  the plant's states only.
- **(a) plant alone**: `model.plant.build_plant` into a DiagramBuilder (the plant and its
  SceneGraph), nothing on the plant's inputs: Drake's multibody dynamics for this model.
- **(b) plant + one Python system**: (a) and ONE Python LeafSystem that reads the plant's
  state vector port and writes a zero vector to its `applied_generalized_force` input (one
  cached output, as the host's τ is): the least any Python force model costs in Drake,
  the plant's dynamics and one pybind crossing each way. This is the project's floor: the
  launch's targets are stated as the real evaluation's cost as a multiple of it.

Beside them, `KernelTimer` measures the time the real Diagram spends inside the package's
compiled (numba) kernels, their calls from Python included: (b) plus that time is what one
evaluation would cost with the same kernel calls and no Python at all between them. The
four (real, (a), (b), real with the timer installed) are run in alternating blocks (the
machine's speed drifts) and the best block of each counts.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem

HERE = Path(__file__).resolve().parent
DEFAULT = HERE.parent / "scenarios" / "scenario1_still_water.yaml"


class ZeroGeneralizedForce(LeafSystem):
    """Reads the plant's state (a vector input) and writes zeros: the floor's one Python
    system (module docstring). Its output is computed once per state, as the force host's
    is (a cache on the state input)."""

    def __init__(self, num_states: int, num_velocities: int):
        super().__init__()
        self.set_name("zero_generalized_force")
        self._zero = np.zeros(num_velocities)
        self._state = self.DeclareVectorInputPort("state", BasicVector(num_states))
        self.DeclareVectorOutputPort(
            "generalized_force", BasicVector(num_velocities), self._calc,
            prerequisites_of_calc={self.input_port_ticket(self._state.get_index())})

    def _calc(self, context, out):
        self._state.Eval(context)
        out.SetFromVector(self._zero)


def plant_alone(scenario):
    """(Diagram, plant) of floor (a): the launch plant and its SceneGraph, inputs free."""
    from drake_launch.model.plant import build_plant

    b = DiagramBuilder()
    plant = build_plant(b, scenario).plant
    return b.Build(), plant


def plant_and_one_system(scenario):
    """(Diagram, plant) of floor (b): (a) with `ZeroGeneralizedForce` on the plant's
    `applied_generalized_force`."""
    from drake_launch.model.plant import build_plant

    b = DiagramBuilder()
    plant = build_plant(b, scenario).plant
    zero = b.AddSystem(ZeroGeneralizedForce(plant.num_multibody_states(),
                                            plant.num_velocities()))
    b.Connect(plant.get_state_output_port(), zero.get_input_port(0))
    b.Connect(zero.get_output_port(0), plant.get_applied_generalized_force_input_port())
    return b.Build(), plant


def recorded_states(ld, count: int = 20):
    """(states, times): ``count`` plant states [q; v] of the last run of ``ld``, evenly
    spread over its recorded step ends, and their times."""
    rec = ld.systems["recorder"]
    if not rec.x:
        raise RuntimeError("recorded_states: the launch has not been run (nothing recorded)")
    pick = np.unique(np.linspace(0, len(rec.x) - 1, count).astype(int))
    return [np.array(rec.x[i]) for i in pick], [float(rec.t[i]) for i in pick]


def drake_floor(ld, states, times, blocks: int = 5, repeat: int = 10) -> dict:
    """µs per `EvalTimeDerivatives` at plant states ``states`` (times ``times``) of the
    launch Diagram ``ld`` (``real_us``), of floor (a) (``plant_us``) and floor (b)
    (``floor_us``), and the real evaluation's time inside the compiled kernels
    (``kernel_us``; ``kernel_calls`` per evaluation), best block of ``blocks`` of
    ``repeat`` passes over the states each (module docstring); ``real_per_floor`` =
    real_us / floor_us."""
    a, a_plant = plant_alone(ld.scenario)
    b, b_plant = plant_and_one_system(ld.scenario)
    cases = {"real": (ld.diagram, ld.plant, ld.create_context()),
             "plant": (a, a_plant, a.CreateDefaultContext()),
             "floor": (b, b_plant, b.CreateDefaultContext()),
             "kernel": (ld.diagram, ld.plant, ld.create_context())}
    timer = KernelTimer()
    best = dict.fromkeys(cases, np.inf)
    calls = 0.0
    n = repeat * len(states)
    for _ in range(blocks):
        for key, (diagram, plant, ctx) in cases.items():
            pc = plant.GetMyMutableContextFromRoot(ctx)
            if key == "kernel":
                timer.install()
            try:
                t0 = time.perf_counter()
                for _ in range(repeat):
                    for t, x in zip(times, states, strict=True):
                        ctx.SetTime(t)
                        plant.SetPositionsAndVelocities(pc, x)
                        diagram.EvalTimeDerivatives(ctx)
                wall = time.perf_counter() - t0
            finally:
                if key == "kernel":
                    spent, count = timer.remove()
            if key == "kernel":
                if spent / n < best[key]:
                    best[key], calls = spent / n, count / n
            else:
                best[key] = min(best[key], wall / n)
    out = {f"{k}_us": v * 1e6 for k, v in best.items()}
    out.update(kernel_calls=calls, real_per_floor=best["real"] / best["floor"])
    return out


class KernelTimer:
    """Times every call of the package's compiled (numba) kernels from Python, their call
    overhead included, while installed: each numba dispatcher bound in a ``drake_launch``
    module (the effects' modules, ``geometry``, ``waves``, ``forces.wrench_sum`` of the host,
    ``hydro.added_mass`` of the solve, wherever the module sits) is replaced by a timing
    wrapper; kernels called from compiled code run natively, so nothing is counted twice.
    The wrapper's own intrusion, measured on a compiled function that does nothing, is
    subtracted per call. Modules are found at `install`: build (and evaluate) the Diagram
    first, so that every module it calls is imported."""

    def __init__(self):
        from numba import njit

        self._spent = [0.0, 0]
        nothing = njit(lambda a, b: a)
        x = np.zeros(3)
        nothing(x, 1.0)
        probe = self._timed(nothing)
        n = 20000
        bare = np.inf  # a plain call, the loop's own cost taken off
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(n):
                pass
            t1 = time.perf_counter()
            for _ in range(n):
                nothing(x, 1.0)
            t2 = time.perf_counter()
            bare = min(bare, ((t2 - t1) - (t1 - t0)) / n)
        timed = np.inf  # the same call as the wrapper times it
        for _ in range(5):
            self._spent[:] = [0.0, 0]
            for _ in range(n):
                probe(x, 1.0)
            timed = min(timed, self._spent[0] / n)
        # What the timed interval adds to a call (the clock's own read): positive; a
        # negative calibration is the machine's noise and is not subtracted.
        self.overhead = max(timed - bare, 0.0)
        self._patched = []

    def _timed(self, kernel):
        spent = self._spent

        def call(*args, **kwargs):
            t0 = time.perf_counter()
            out = kernel(*args, **kwargs)
            spent[0] += time.perf_counter() - t0
            spent[1] += 1
            return out

        return call

    def install(self):
        from numba.core.registry import CPUDispatcher

        self._spent[:] = [0.0, 0]
        for name, module in list(sys.modules.items()):
            if module is None or not (name == "drake_launch"
                                      or name.startswith("drake_launch.")):
                continue
            for attr, obj in list(vars(module).items()):
                if isinstance(obj, CPUDispatcher):
                    self._patched.append((module, attr, obj))
                    setattr(module, attr, self._timed(obj))
        if not self._patched:
            raise RuntimeError("KernelTimer: no numba kernel found in the drake_launch "
                               "modules (nothing would be timed)")

    def remove(self) -> tuple[float, int]:
        """Uninstall; (seconds spent in the kernels less the wrappers' intrusion, calls)."""
        for module, attr, obj in self._patched:
            setattr(module, attr, obj)
        self._patched = []
        spent, count = self._spent
        return spent - count * self.overhead, count


def main(argv=None) -> int:
    from drake_launch.diagram.launch_diagram import make_launch_diagram
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default=str(DEFAULT))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--states", type=int, default=20, help="recorded states evaluated")
    ap.add_argument("--blocks", type=int, default=5, help="alternating blocks; best counts")
    ap.add_argument("--repeat", type=int, default=10, help="passes over the states per block")
    args = ap.parse_args(argv)
    ld = make_launch_diagram(load_scenario(args.scenario, args.set))
    r = run_launch(launch=ld)
    states, times = recorded_states(ld, args.states)
    f = drake_floor(ld, states, times, blocks=args.blocks, repeat=args.repeat)
    st = r.stats
    n = st["num_derivative_evaluations"]
    print(f"{Path(args.scenario).name}: {len(states)} recorded states, best of "
          f"{args.blocks} blocks of {args.repeat * len(states)} evaluations each")
    print(f"  real launch Diagram          {f['real_us']:8.0f} µs per evaluation "
          f"({f['real_per_floor']:.1f} x floor (b))")
    print(f"  (a) plant alone              {f['plant_us']:8.0f} µs")
    print(f"  (b) plant + one Python system{f['floor_us']:8.0f} µs  (the floor)")
    print(f"  compiled kernels in the real {f['kernel_us']:8.0f} µs "
          f"({f['kernel_calls']:.0f} calls per evaluation)")
    print(f"  the run: {n} evaluations, x{st['simulated_time'] / st['wall_time']:.1f} "
          f"simulated / wall; at {n} evaluations (b) alone allows at most "
          f"x{st['simulated_time'] / (f['floor_us'] * 1e-6 * n):.0f}, (b) and the kernels "
          f"x{st['simulated_time'] / ((f['floor_us'] + f['kernel_us']) * 1e-6 * n):.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
