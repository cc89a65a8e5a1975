"""The per-evaluation floor of a launch Diagram's wiring: what one evaluation would cost if
every Python system of the package did no work at all.

    python benchmarks/floor.py [SCENARIO] [--set key=value ...]

The floor Diagram has the real plant and SceneGraph (built by the same `build_plant`) and
the same connections; each of the package's systems is replaced by a stand-in with the
same ports and continuous-state size that reads each connected input once per evaluation
(one cache entry, as a real system reads them) and writes, to every output, the value the
real system gave at one recorded state. A stand-in with continuous states gives zero
derivatives. The recorder's stand-in reads nothing (the real one reads at step ends only).
What such a Diagram costs per `EvalTimeDerivatives` is Drake's Diagram, plant, cache and
pybind port machinery for this wiring: no speed-up inside the systems goes below it.

Beside the floor, `KernelTimer` measures the time the real Diagram spends inside the
package's compiled kernels (their calls from Python included): the floor plus that time is
what one evaluation would cost with the same kernel calls and no Python glue at all between
the systems. The real Diagram, the floor Diagram and the timed real Diagram are evaluated
at the same recorded states, in alternating blocks (the machine's speed drifts), and the
best block of each counts.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import (
    BasicVector,
    DiagramBuilder,
    LeafSystem,
    PortDataType,
    ValueProducer,
)

HERE = Path(__file__).resolve().parent
DEFAULT = HERE.parent / "scenarios" / "scenario1_still_water.yaml"


class StandIn(LeafSystem):
    """A system's ports with none of its work: every output is the value ``real`` gave in
    ``real_context``, after the connected inputs are read once (module docstring)."""

    def __init__(self, real, real_context, reads_inputs: bool = True):
        super().__init__()
        self.set_name(real.get_name())
        self.connected = []  # filled as the floor Diagram is wired
        self.reads_inputs = reads_inputs
        inputs = []
        for i in range(real.num_input_ports()):
            p = real.get_input_port(i)
            if p.get_data_type() == PortDataType.kVectorValued:
                inputs.append(self.DeclareVectorInputPort(p.get_name(), BasicVector(p.size())))
            else:
                inputs.append(self.DeclareAbstractInputPort(p.get_name(), p.Allocate()))
        prereq = {self.input_port_ticket(p.get_index()) for p in inputs}
        self._read = self.DeclareCacheEntry(
            "read", ValueProducer(lambda: AbstractValue.Make(0), self._read_inputs),
            prerequisites_of_calc=prereq or {self.nothing_ticket()})
        ticket = {self._read.ticket()}
        for i in range(real.num_output_ports()):
            p = real.get_output_port(i)
            value = p.Eval(real_context)
            if p.get_data_type() == PortDataType.kVectorValued:
                v = np.array(value, float)
                self.DeclareVectorOutputPort(
                    p.get_name(), BasicVector(p.size()),
                    lambda c, o, v=v: (self._read.Eval(c), o.SetFromVector(v)),
                    prerequisites_of_calc=ticket)
            else:
                model = p.Allocate()
                self.DeclareAbstractOutputPort(
                    p.get_name(), lambda model=model: model.Clone(),
                    # set_value, as the real systems do (SetFrom would deep-copy)
                    lambda c, o, value=value: (self._read.Eval(c), o.set_value(value)),
                    prerequisites_of_calc=ticket)
        if real.num_continuous_states():
            self.DeclareContinuousState(real.num_continuous_states())

    def _read_inputs(self, context, value):
        if self.reads_inputs:
            for port in self.connected:
                port.Eval(context)


class StateStandIn(StandIn):
    """A stand-in with continuous states: zero derivatives, after reading its inputs.
    (Only a class that overrides the derivative is called for it, as with the real
    systems, hence the subclass.)"""

    def DoCalcTimeDerivatives(self, context, derivatives):
        self._read.Eval(context)
        derivatives.get_mutable_vector().SetZero()


def floor_diagram(ld, state):
    """(floor Diagram, its plant) for launch Diagram ``ld``, the stand-ins' outputs taken
    at plant state ``state``."""
    from drake_launch.model.plant import build_plant

    real_ctx = ld.create_context()
    ld.plant.SetPositionsAndVelocities(ld.plant_context(real_ctx), state)
    ld.diagram.EvalTimeDerivatives(real_ctx)
    b = DiagramBuilder()
    plant = build_plant(b, ld.scenario).plant
    drake_own = {sys_.get_name() for sys_ in b.GetMutableSystems()}
    new = {sys_.get_name(): sys_ for sys_ in b.GetMutableSystems()}
    for sys_ in ld.diagram.GetSystems():
        name = sys_.get_name()
        if name in new:
            continue
        if type(sys_).__module__.startswith("pydrake"):
            raise RuntimeError(f"no stand-in for Drake's own system {name!r}")
        cls = StateStandIn if sys_.num_continuous_states() else StandIn
        new[name] = b.AddSystem(cls(sys_, sys_.GetMyContextFromRoot(real_ctx),
                                    reads_inputs=name != "recorder"))
    for (dst, i), (src, o) in ld.diagram.connection_map().items():
        if dst.get_name() in drake_own and src.get_name() in drake_own:
            continue  # build_plant wired them
        d, s = new[dst.get_name()], new[src.get_name()]
        b.Connect(s.get_output_port(o), d.get_input_port(i))
        if isinstance(d, StandIn):
            d.connected.append(d.get_input_port(i))
    return b.Build(), plant


def topology_floor(ld, states, times, blocks: int = 5, repeat: int = 10) -> dict:
    """µs per `EvalTimeDerivatives` at plant states ``states`` and their times ``times``:
    of the launch Diagram ``ld`` (``real_us``), of its floor Diagram (``floor_us``), and
    the part of the real one spent inside the package's compiled kernels (``kernel_us``,
    `KernelTimer`; ``kernel_calls`` per evaluation). The three are measured in
    alternating blocks (the machine's speed drifts), and the best block of each counts."""
    floor, floor_plant = floor_diagram(ld, states[len(states) // 2])
    cases = [(ld.diagram, ld.plant, ld.create_context()),
             (floor, floor_plant, floor.CreateDefaultContext()),
             (ld.diagram, ld.plant, ld.create_context())]
    timer = KernelTimer()
    best = [np.inf, np.inf, np.inf]
    calls = 0.0
    n = repeat * len(states)
    for _ in range(blocks):
        for k, (diagram, plant, ctx) in enumerate(cases):
            pc = plant.GetMyMutableContextFromRoot(ctx)
            if k == 2:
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
                if k == 2:
                    spent, count = timer.remove()
            if k == 2:
                if spent / n < best[2]:
                    best[2], calls = spent / n, count / n
            else:
                best[k] = min(best[k], wall / n)
    return dict(real_us=best[0] * 1e6, floor_us=best[1] * 1e6, kernel_us=best[2] * 1e6,
                kernel_calls=calls)


class KernelTimer:
    """Times every call of the package's compiled (numba) kernels from Python, their call
    overhead included, while installed: each numba dispatcher bound in a ``drake_launch``
    module is replaced by a timing wrapper (kernels called from compiled code run
    natively, so nothing is counted twice). The wrapper's own intrusion, measured on a
    compiled function that does nothing, is subtracted per call. With the floor this is
    what no rewriting of the Python glue between the systems goes below while it keeps
    the same kernel calls (fusing calls would also save their dispatch)."""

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
    args = ap.parse_args(argv)
    ld = make_launch_diagram(load_scenario(args.scenario, args.set))
    r = run_launch(launch=ld)
    rec = ld.systems["recorder"]
    pick = np.linspace(0, len(rec.x) - 1, 20).astype(int)
    states, times = [rec.x[i] for i in pick], [rec.t[i] for i in pick]
    f = topology_floor(ld, states, times)
    st = r.stats
    n = st["num_derivative_evaluations"]
    print(f"{Path(args.scenario).name}: {n} evaluations, "
          f"x{st['simulated_time'] / st['wall_time']:.1f} in the run; one evaluation "
          f"{f['real_us']:.0f} µs, its Diagram's floor {f['floor_us']:.0f} µs, the compiled "
          f"kernels {f['kernel_us']:.0f} µs ({f['kernel_calls']:.0f} calls); at this evaluation "
          f"count the floor alone allows at most "
          f"x{st['simulated_time'] / (f['floor_us'] * 1e-6 * n):.0f}, the floor and the "
          f"kernels x{st['simulated_time'] / ((f['floor_us'] + f['kernel_us']) * 1e-6 * n):.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
