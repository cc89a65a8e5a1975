"""The recorder holds every integrator step end, and what it holds there is what a fresh
evaluation of the Diagram at that time and state gives, for every integration scheme a
scenario may name.

The recorder reads a step end from the next step's first-stage evaluation
(`diagram/recorder.py`); a scheme that does not start its steps with an evaluation at the
step end must still be recorded, through the recorder's own full evaluation. The
reference here is independent of that reading: the integrator's own step count, and a
new context of the same Diagram set to each recorded (t, x) and evaluated from scratch.
"""

from __future__ import annotations

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.scenario.schema import INTEGRATORS
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario

#: Implicit schemes under error control take thousands of tiny steps in contact (their
#: error estimate is the difference of two low-order results); they are checked with
#: fixed steps, the explicit ones both ways.
IMPLICIT = {"implicit_euler", "radau1", "radau3", "velocity_implicit_euler"}
CASES = [(name, ec) for name in INTEGRATORS for ec in (True, False)
         if not (ec and name in IMPLICIT)]


@pytest.fixture(scope="module")
def launch():
    s = make_scenario("simulation.duration=0.04", "simulation.max_step=0.01")
    return make_launch_diagram(s)


@pytest.mark.parametrize("integrator, error_control", CASES)
def test_every_step_end_is_recorded_as_a_fresh_evaluation_gives_it(launch, integrator,
                                                                   error_control):
    import dataclasses

    s = launch.scenario
    sim = dataclasses.replace(s.simulation, integrator=integrator,
                              use_error_control=error_control)
    ld = dataclasses.replace(launch, model=dataclasses.replace(
        launch.model, scenario=dataclasses.replace(s, simulation=sim)))
    r = run_launch(launch=ld)
    rec = ld.systems["recorder"]
    t = np.array(rec.t)
    # One record per step and the initial state; strictly increasing times, ending at T.
    assert len(t) == r.stats["num_steps"] + 1
    assert t[0] == 0.0 and np.all(np.diff(t) > 0.0)
    assert t[-1] == pytest.approx(0.04, abs=1e-12)
    if not error_control:
        np.testing.assert_allclose(np.diff(t), 0.01, rtol=1e-9)
    # What is recorded at each step end: a fresh evaluation at (t, x). The paper model
    # has no state beyond the plant's and the recorder's constant, so (t, x) fixes it.
    ctx = ld.create_context()
    plant, nq = ld.plant, ld.plant.num_positions()
    pc = plant.GetMyMutableContextFromRoot(ctx)
    for k in range(len(t)):
        ctx.SetTime(t[k])
        plant.SetPositionsAndVelocities(pc, rec.x[k])
        vdot = plant.get_generalized_acceleration_output_port().Eval(pc)
        np.testing.assert_array_equal(rec.xdot[k][nq:], vdot)
        acc = plant.get_body_spatial_accelerations_output_port().Eval(pc)
        np.testing.assert_array_equal(rec.acc[k], [a.get_coeffs() for a in acc])
