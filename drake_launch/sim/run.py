"""`run_launch(scenario)`: simulate a launch with Drake's integrators and return results.

The Simulator is configured from `scenario.simulation` with `ApplySimulatorConfig`
(Drake's integrator names). A monitor checks every step for divergence (non-finite state,
a body faster than `simulation.max_speed`) and stops with the time, the body and the cause;
it also tells the recorder each step end (`diagram/recorder.py`) and drives the optional
progress bar. The start-up (the Diagram build and one evaluation of every system, where
kernels compile on a first run) is timed apart from the simulation (`warm_up`).
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import EventStatus

from drake_launch.cache import compile_notice, kernel_cache_dir
from drake_launch.diagram.inputs import check_inputs
from drake_launch.diagram.launch_diagram import LaunchDiagram, make_launch_diagram
from drake_launch.errors import ScenarioError, SimulationDiverged
from drake_launch.scenario.load import check_key_value, short_repr, validate_scenario
from drake_launch.scenario.schema import Scenario
from drake_launch.sim.results import LaunchResult, build_result

#: Output budget of one run: samples x values per sample. A sample holds ~120 numbers
#: (53 timeseries columns and 4 body poses of 16 in trajectory.npz); building them takes
#: ~1.6 kB of memory per sample and timeseries.csv ~11 bytes per value, so 5e7 values are
#: ~0.7 GB of memory and ~0.3 GB of CSV (the default run: 1e3 samples).
OUTPUT_BUDGET_VALUES = 5e7
VALUES_PER_SAMPLE = 120
#: Every integrator step is recorded (~2.5 kB: state, derivative, accelerations,
#: diagnostics) and a step is at most simulation.max_step long, so a run records at least
#: duration / max_step steps; 1e6 of them are ~2.5 GB.
MAX_RECORDED_STEPS = 1e6


def simulator_config(s: Scenario) -> SimulatorConfig:
    sim = s.simulation
    return SimulatorConfig(
        integration_scheme=sim.integrator,
        max_step_size=sim.max_step,
        accuracy=sim.accuracy,
        use_error_control=sim.use_error_control,
        target_realtime_rate=0.0,
        publish_every_time_step=False,
    )


def _diverged(ld: LaunchDiagram, x: np.ndarray, t: float):
    """(body, cause) if the plant state is unphysical, else None."""
    plant = ld.plant
    nq = plant.num_positions()
    s = ld.scenario
    for name in ("module", "ramp"):
        if name not in ld.bodies:
            continue
        body = ld.bodies[name]
        if name == "ramp" and ld.hinge is not None:
            q = x[ld.hinge.position_start()]
            v = x[nq + ld.hinge.velocity_start()]
            if not (np.isfinite(q) and np.isfinite(v)):
                return name, "non-finite hinge angle or rate"
            reach = s.ramp.length
            if abs(v) * reach > s.simulation.max_speed:
                return name, (f"ramp tip speed {abs(v) * reach:.3g} m/s exceeds "
                              f"simulation.max_speed = {s.simulation.max_speed:g} m/s")
            continue
        if name == "module":
            qs = body.floating_positions_start()
            vs = body.floating_velocities_start_in_v()
            q = x[qs:qs + 7]
            v = x[nq + vs:nq + vs + 6]
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
                return name, "non-finite pose or velocity"
            speed = float(np.linalg.norm(v[3:]))
            if speed > s.simulation.max_speed:
                return name, (f"speed {speed:.3g} m/s exceeds simulation.max_speed = "
                              f"{s.simulation.max_speed:g} m/s")
            depth = -float(q[6])
            if depth > 200.0:
                return name, f"sank to {depth:.0f} m below the surface"
    if not np.all(np.isfinite(x)):
        return "plant", "non-finite state"
    return None


def check_duration(duration, source: str = "run_launch") -> float:
    """``duration`` as a float in simulation.duration's range; ScenarioError otherwise
    (NaN, inf, <= 0, too long, not a number) — before anything reaches Drake."""
    if isinstance(duration, str):  # check_key_value reads YAML's '1e3' strings as numbers
        raise ScenarioError(f"{source} duration", "simulation.duration",
                            f"expected a number, got {short_repr(duration)}")
    return float(check_key_value("simulation.duration", duration, f"{source} duration"))


#: Explicit schemes Drake runs without error control (their steps are max_step), and
#: those run so when simulation.use_error_control is false.
FIXED_STEP_EXPLICIT = ("explicit_euler", "semi_explicit_euler", "runge_kutta2")
EXPLICIT = FIXED_STEP_EXPLICIT + ("runge_kutta3", "runge_kutta5", "bogacki_shampine3")
#: Largest h ω of a fixed explicit step on the module's contact oscillation without a
#: warning: explicit Euler and RK2 are unstable on an undamped oscillator at any step and
#: need h ω well below 1 for the contact's damping to hold them.
FIXED_STEP_MAX_H_OMEGA = 0.5


class IntegratorWarning(UserWarning):
    """An integration setting that will not resolve the launch's fastest motion."""


def warn_fixed_step(s: Scenario) -> None:
    """Warn (IntegratorWarning) of an explicit scheme at fixed steps of max_step whose
    h ω exceeds `FIXED_STEP_MAX_H_OMEGA`, ω = √(n k / m) the module's heave on its n
    contact nodes of stiffness k (contact.stiffness; 40 rad/s for the paper's module)."""
    import warnings

    sim = s.simulation
    fixed = sim.integrator in FIXED_STEP_EXPLICIT or (
        sim.integrator in EXPLICIT and not sim.use_error_control)
    if not (fixed and s.module.present and s.effects.contact):
        return
    n = s.contact.nodes_along * s.contact.nodes_across
    w = math.sqrt(n * s.contact.stiffness / s.module.mass)
    if sim.max_step * w > FIXED_STEP_MAX_H_OMEGA:
        warnings.warn(IntegratorWarning(
            f"simulation.integrator = {sim.integrator} takes fixed steps of "
            f"simulation.max_step = {sim.max_step:g} s, but the module on its contact nodes "
            f"oscillates at {w:.3g} rad/s (period {2 * math.pi / w:.3g} s): h w = "
            f"{sim.max_step * w:.2g}, above {FIXED_STEP_MAX_H_OMEGA:g}, so the results are not "
            f"resolved; use max_step <= {FIXED_STEP_MAX_H_OMEGA / w:.2g} s or an "
            "error-controlled scheme (runge_kutta3, the default)"), stacklevel=2)


def check_run_budget(s: Scenario, duration: float | None = None, source: str = "") -> None:
    """Refuse (ScenarioError) a run whose outputs or step records would not fit: samples
    x values per sample above OUTPUT_BUDGET_VALUES, or more than MAX_RECORDED_STEPS
    steps of at most simulation.max_step."""
    sim = s.simulation
    T = float(sim.duration if duration is None else duration)
    samples = T * sim.sample_rate + 1
    values = samples * VALUES_PER_SAMPLE
    if values > OUTPUT_BUDGET_VALUES:
        raise ScenarioError(source, "simulation.sample_rate",
                            f"{T:g} s x {sim.sample_rate:g} Hz = {samples:.3g} samples x "
                            f"~{VALUES_PER_SAMPLE} values = {values:.3g} values, more than the "
                            f"output budget of {OUTPUT_BUDGET_VALUES:.0e} (~0.7 GB of memory); "
                            "lower simulation.sample_rate or simulation.duration")
    warn_fixed_step(s)
    steps = T / sim.max_step
    if steps > MAX_RECORDED_STEPS:
        raise ScenarioError(source, "simulation.max_step",
                            f"{T:g} s / {sim.max_step:g} s = at least {steps:.3g} recorded "
                            f"steps, more than {MAX_RECORDED_STEPS:.0e} (~2.5 kB each); raise "
                            "simulation.max_step or lower simulation.duration")


def warm_up(ld: LaunchDiagram) -> None:
    """Evaluate every system of ``ld`` once, on a throwaway context at the initial state:
    the time derivatives and everything the recorder records. This compiles (or loads
    from the cache) every numba kernel the run calls, so that no compilation falls into
    the timed simulation. A failure here is left for the simulation to report."""
    recorder = ld.systems["recorder"]
    context = ld.create_context()
    try:
        ld.diagram.EvalTimeDerivatives(context)
        recorder.record(context)
    except RuntimeError:
        pass
    finally:
        recorder.clear()


def run_launch(scenario: Scenario | None = None, *, launch: LaunchDiagram | None = None,
               progress: bool = False, duration: float | None = None) -> LaunchResult:
    """Simulate a launch.

    Args:
        scenario: the scenario (ignored when ``launch`` is given).
        launch: an already built `LaunchDiagram` (to reuse or to inspect afterwards).
        progress: show a tqdm progress bar on stderr.
        duration: override `scenario.simulation.duration` [s].

    Returns:
        A `LaunchResult` (samples at `simulation.sample_rate`, summary figures).

    Raises:
        ScenarioError: a bad argument (duration NaN, inf, <= 0, beyond simulation.duration's
            range; not a Scenario or LaunchDiagram; a scenario changed in Python to an
            invalid value; a run beyond the output budget), before anything reaches Drake.
        SimulationDiverged: with the time, the body and the cause.
    """
    src = "run_launch"
    if launch is not None:
        if not isinstance(launch, LaunchDiagram):
            raise ScenarioError(src, "launch", f"expected a LaunchDiagram (from "
                                f"make_launch_diagram), got {short_repr(launch)}")
        validate_scenario(launch.scenario, src)  # its files were read to build it
    elif scenario is None:
        raise ScenarioError(src, "scenario", "give a Scenario or launch=LaunchDiagram")
    else:
        validate_scenario(scenario, src)
        check_inputs(scenario, src)
    sc = launch.scenario if launch is not None else scenario
    T = check_duration(duration, src) if duration is not None else sc.simulation.duration
    check_run_budget(sc, T, src)
    # Start-up, timed apart from the simulation: the Diagram (unless given) and one
    # evaluation of every system at the initial state, which compiles any kernel not yet
    # in the cache (announced when it happens: a first run's "compiling kernels, once").
    t_start = time.perf_counter()

    def announce():
        if progress:
            print(f"drake-launch: compiling kernels, once (cached in {kernel_cache_dir()})",
                  file=sys.stderr, flush=True)

    with compile_notice(announce) as compiled:
        ld = launch if launch is not None else make_launch_diagram(scenario)
        recorder = ld.systems["recorder"]
        warm_up(ld)
    startup = time.perf_counter() - t_start
    if compiled and progress:
        print(f"drake-launch: kernels compiled and start-up done in {startup:.1f} s",
              file=sys.stderr, flush=True)
    s = ld.scenario
    recorder.clear()
    simulator = Simulator(ld.diagram, ld.create_context())
    ApplySimulatorConfig(simulator_config(s), simulator)
    context = simulator.get_mutable_context()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=round(T, 3), unit="sim s", desc=s.name, leave=False,
                   bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}<{remaining}]")
    problem = {}

    def monitor(root_context):
        t = root_context.get_time()
        x = root_context.get_continuous_state_vector().CopyToVector()
        bad = _diverged(ld, x, t)
        if bad is not None:
            problem["t"], problem["body"], problem["cause"] = t, bad[0], bad[1]
            return EventStatus.Failed(ld.diagram, f"{bad[0]}: {bad[1]}")
        recorder.expect(root_context)
        if bar is not None:
            bar.n = round(min(t, T), 3)
            bar.refresh()
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    wall0 = time.perf_counter()
    try:
        simulator.Initialize()
        simulator.AdvanceTo(T)
        recorder.finish(context)
    except RuntimeError as exc:
        t = context.get_time()
        if problem:
            raise SimulationDiverged(problem["t"], problem["body"], problem["cause"]) from None
        raise SimulationDiverged(t, "plant", f"integrator failed: {exc}") from None
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0
    integrator = simulator.get_integrator()
    stats = dict(
        wall_time=wall,
        startup_time=startup,
        simulated_time=T,
        num_steps=int(integrator.get_num_steps_taken()),
        num_derivative_evaluations=int(integrator.get_num_derivative_evaluations()),
        largest_step=float(integrator.get_largest_step_size_taken()),
        smallest_step=float(integrator.get_smallest_adapted_step_size_taken())
        if s.simulation.use_error_control else float(s.simulation.max_step),
    )
    return build_result(ld, recorder, stats, T)
