"""The force host's one read of the plant: the `Evaluation` holds exactly the poses and
spatial velocities the plant's own `body_poses` / `body_spatial_velocities` outputs give
(the reference: Drake's output ports, evaluated on the Diagram's plant context), at
random states, with the ship fixed, driven by its RAOs and free; and its one cache entry
is computed once per evaluation of the Diagram."""

from __future__ import annotations

import numpy as np
import pytest

from drake_launch.diagram.hull_forces import HullForces
from drake_launch.diagram.launch_diagram import make_launch_diagram
from tests.conftest import REPO, make_scenario

SHIPS = {
    "fixed": (),
    "rao": ("ship.motion=rao", "ship.rao_table=rao/box_ship_150m.csv",
            "ship.rao_origin=[-75.0, 0.0, -3.0]", "effects.waves=true", "waves.sea=regular",
            "waves.regular.height=1.0", "waves.regular.period=8.0"),
    "free": ("ship.motion=free",),
}


def _random_state(ld, rng):
    """A random plant state: every position and velocity perturbed (quaternions normalised
    by the plant), the ship free or prescribed included."""
    plant = ld.plant
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    q = plant.GetPositions(pc) + rng.normal(scale=0.2, size=plant.num_positions())
    v = rng.normal(scale=1.0, size=plant.num_velocities())
    plant.SetPositions(pc, q)  # (a quaternion's norm is the plant's business)
    plant.SetVelocities(pc, v)
    ctx.SetTime(float(rng.uniform(0.0, 5.0)))
    return ctx


@pytest.mark.parametrize("ship", SHIPS)
def test_the_evaluation_holds_the_plants_own_kinematics(ship):
    overrides = [o.replace("rao/", f"{REPO / 'scenarios' / 'rao'}/") for o in SHIPS[ship]]
    ld = make_launch_diagram(make_scenario(*overrides), record=False)
    plant = ld.plant
    rng = np.random.default_rng(7)
    for _ in range(10):
        ctx = _random_state(ld, rng)
        pc = ld.plant_context(ctx)
        poses = plant.get_body_poses_output_port().Eval(pc)
        vels = plant.get_body_spatial_velocities_output_port().Eval(pc)
        host = ld.forces
        ev = host.evaluate(host.GetMyContextFromRoot(ctx)).ev
        assert ev.t == ctx.get_time()
        for i in range(plant.num_bodies()):
            X = poses[i].GetAsMatrix34()
            V = vels[i].get_coeffs()
            # The same numbers, bit for bit: both are Drake's kinematics of one state.
            np.testing.assert_array_equal(ev.X_WB[i], X)
            np.testing.assert_array_equal(ev.R_WB[i], X[:, :3])
            np.testing.assert_array_equal(ev.p_WBo[i], X[:, 3])
            np.testing.assert_array_equal(ev.V_WB[i], V)
            np.testing.assert_array_equal(ev.w_WB[i], V[:3])
            np.testing.assert_array_equal(ev.v_WBo[i], V[3:])
        np.testing.assert_array_equal(ev.x, plant.GetPositionsAndVelocities(pc))


def test_one_pass_per_evaluation_of_the_diagram():
    """The derivative path reads the host's cache entry once: one `calc_pass` per
    `EvalTimeDerivatives`, and none for a second read of any output at the same state."""
    ld = make_launch_diagram(make_scenario(), record=False)
    calls = []
    host = ld.forces
    orig = HullForces.calc_pass

    def counted(self, context):
        calls.append(context.get_time())
        return orig(self, context)

    HullForces.calc_pass = counted
    try:
        ctx = ld.create_context()
        ld.diagram.EvalTimeDerivatives(ctx)
        assert len(calls) == 1
        ld.output(ctx, "spatial_force")
        ld.output(ctx, "wetted_surface.wetted_area")
        ld.applied_spatial_forces(ctx)
        assert len(calls) == 1
        pc = ld.plant_context(ctx)
        v = ld.plant.GetVelocities(pc)
        ld.plant.SetVelocities(pc, v + 0.1)  # a new state: one more pass
        ld.diagram.EvalTimeDerivatives(ctx)
        assert len(calls) == 2
    finally:
        HullForces.calc_pass = orig
    assert host.NAME in ld.systems
