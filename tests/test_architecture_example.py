"""The worked example of ARCHITECTURE.md ("Adding an effect") is real code: run as written,
its hinge friction makes the ramp swing exactly as the same damping does when Drake's
joint applies it (an independent implementation of the same moment)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from drake_launch.diagram.effects import EFFECTS
from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario

DOC = Path(__file__).resolve().parents[1] / "ARCHITECTURE.md"


def example_namespace() -> dict:
    block = re.search(r"## The shape of an effect.*?```python\n(.*?)```", DOC.read_text(),
                      re.S).group(1)
    ns: dict = {}
    exec(compile(block, str(DOC), "exec"), ns)  # noqa: S102 - our own documentation
    return ns


def test_the_worked_example_runs_and_matches_joint_damping():
    ns = example_namespace()
    c = 4.0e6  # N m s/rad: a visible decay over the 6 s run
    base = ("module.present=false", "simulation.duration=6", "effects.slamming=false",
            "initial.ramp_angle_deg=20")
    # Reference: Drake's joint damping (the scenario key puts it on the revolute joint).
    ref = run_launch(make_scenario(*base, f"ramp.hinge_damping={c}"))

    class Example(ns["HingeFriction"]):
        @staticmethod
        def from_scenario(s, model):
            return ns["HingeFrictionSpec"](c)

    ld = make_launch_diagram(make_scenario(*base, "ramp.hinge_damping=0"),
                             effects=EFFECTS + (Example,))
    # An effect of the host, not a system of the Diagram; its rows are a host output.
    assert "hinge_friction" in ld.effects and "hinge_friction" not in ld.systems
    assert ld.forces.HasOutputPort("hinge_friction.wrenches")
    got = run_launch(launch=ld)
    theta_ref, theta = ref["ramp_angle_deg"], got["ramp_angle_deg"]
    assert np.ptp(theta_ref) > 1.0  # the ramp does swing
    # Same moment, same solve: equal to the integrator's tolerance (1e-3 relative at the
    # default accuracy over a 6 s swing of several degrees).
    np.testing.assert_allclose(theta, theta_ref, atol=2e-3 * np.ptp(theta_ref))
    # Its record is the moment −c θ̇ at every step (the timeseries interpolates records
    # linearly between steps, the states by Hermite splines: compare at the steps).
    tau, rate = got.steps["hinge_friction_moment"], got.steps["ramp_rate"]
    np.testing.assert_allclose(tau, -c * rate, rtol=1e-12, atol=1e-9)
