"""Every force acts once: the plant's accelerations against Drake's own inverse dynamics.

With an added-mass solve the plant receives no spatial force, only the solve's τ
(`hydro/added_mass.py`). Drake's `CalcInverseDynamics` with gravity, joint damping and
the force host's net spatial force on each body (`LaunchDiagram.applied_spatial_forces`,
each applied once) gives the generalized force that the plant's v̇ still lacks: zero on every body
without added mass, and −(M_a v̇ + Jᵀβ) of the hulls' added mass (the inertia and
velocity terms of the module docstring, rebuilt here from Drake's Jacobians and bias
accelerations) where there is some. A force counted twice, or left out, shows as its own
size in the residual.
"""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.tree import BodyIndex, JacobianWrtVariable, MultibodyForces

from drake_launch.diagram.launch_diagram import make_launch_diagram
from tests.conftest import make_scenario

kV = JacobianWrtVariable.kV


def wet_moving_state(ld, seed=1):
    """The launch's Diagram context with the module 8.5 m lower (wet, pitched as on the
    ramp), random velocities and t = 0.37 s."""
    ctx = ld.create_context()
    plant, pc = ld.plant, ld.plant_context(ctx)
    module = ld.bodies["module"]
    X = plant.EvalBodyPoseInWorld(pc, module)
    plant.SetFreeBodyPose(pc, module, RigidTransform(X.rotation(),
                                                     X.translation() + [3.0, 0.0, -8.5]))
    rng = np.random.default_rng(seed)
    plant.SetVelocities(pc, plant.GetVelocities(pc)
                        + rng.normal(scale=0.3, size=plant.num_velocities()))
    ctx.SetTime(0.37)
    return ctx


def residual(ld, ctx):
    """(r, v̇): Drake's inverse dynamics of the plant's v̇ with every force applied once,
    r = M v̇ + C v − τ_g − τ_D − Σ Jᵀ F."""
    plant, pc = ld.plant, ld.plant_context(ctx)
    vdot = plant.get_generalized_acceleration_output_port().Eval(pc)
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(pc, forces)  # gravity and joint damping
    for F in ld.applied_spatial_forces(ctx):
        body = plant.get_body(F.body_index)
        R = plant.EvalBodyPoseInWorld(pc, body).rotation()
        F_Bo = F.F_Bq_W.Shift(-R.multiply(F.p_BoBq_B))
        body.AddInForce(pc, np.zeros(3), F_Bo, plant.world_frame(), forces)
    return plant.CalcInverseDynamics(pc, vdot, forces), vdot


def added_mass_forces(ld, ctx, vdot):
    """M_a v̇ + Jᵀβ of the hulls (paper model, `kirchhoff_munk` false): per hull k with its
    current A_k about Bcm in body axes, J_B = diag(R, R)ᵀ J_Bcm, V = J_B v,
    β = A_k Tᵀ J̇v + [ω × (A_rr ω); 0]."""
    plant, pc = ld.plant, ld.plant_context(ctx)
    am = ld.effects["added_mass"]
    ws = ld.result(ctx, "wetted_surface")
    A = am.current(plant.GetPositionsAndVelocities(pc), ws.wetted_area, ws.wetted_centroid)
    v = plant.GetVelocities(pc)
    out = np.zeros(plant.num_velocities())
    for h, Ak in zip(am.hulls, A, strict=True):
        body = plant.get_body(BodyIndex(int(h.body_index)))
        J = plant.CalcJacobianSpatialVelocity(pc, kV, body.body_frame(), h.p_BoBcm_B,
                                              plant.world_frame(), plant.world_frame())
        R = plant.EvalBodyPoseInWorld(pc, body).rotation().matrix()
        T = np.zeros((6, 6))
        T[:3, :3] = T[3:, 3:] = R
        JB = T.T @ J
        bias = plant.CalcBiasSpatialAcceleration(pc, kV, body.body_frame(), h.p_BoBcm_B,
                                                 plant.world_frame(),
                                                 plant.world_frame()).get_coeffs()
        w = (JB @ v)[:3]
        beta = Ak @ (T.T @ bias)
        beta[:3] += np.cross(w, Ak[:3, :3] @ w)
        out += JB.T @ (Ak @ (JB @ vdot) + beta)
    return out


@pytest.mark.parametrize("overrides", [
    (),                                                  # scenario 1, paper model
    ("ship.forward_speed=2.0",),                         # a prescribed (sailing) ship
    ("module.hydrodynamic_model=bem", "pontoon.hydrodynamic_model=bem"),  # radiation
])
def test_every_force_acts_once(overrides):
    ld = make_launch_diagram(make_scenario(*overrides))
    assert not ld.plant.get_applied_spatial_force_input_port().HasValue(
        ld.plant_context(ld.create_context()))  # τ carries the forces
    ctx = wet_moving_state(ld)
    assert ld.output(ctx, "wetted_surface.wetted_area")[0] > 0.0  # module wet
    r, vdot = residual(ld, ctx)
    am = ld.effects["added_mass"]
    if am.prescribed is not None:  # the ship's rows hold it on its path: not compared
        start = am.prescribed[0].floating_velocities_start_in_v()
        keep = np.r_[0:start, start + 6:len(r)]
    else:
        keep = np.arange(len(r))
    expected = -added_mass_forces(ld, ctx, vdot)
    # Rounding of the M v̇ terms (~1e6 N on these rows): 1e-9 of the largest residual row;
    # a force counted twice or left out would leave its own size (the module's buoyancy
    # and contact forces, 1e4 to 1e6 N).
    scale = np.abs(r[keep]).max()
    np.testing.assert_allclose(r[keep], expected[keep], rtol=0, atol=1e-9 * scale)
    assert np.abs(expected[keep]).max() > 1e3  # the module's added mass is acting


def test_a_prescribed_ship_follows_the_time_alone():
    # Still water: no input of the solve depends on time, but a sailing ship's prescribed
    # acceleration does. Changing only the time must give what a fresh context at that
    # time gives (a stale cache gave the t = 0 acceleration).
    ld = make_launch_diagram(make_scenario("ship.forward_speed=2.0"))
    ctx = ld.create_context()
    x = ctx.get_continuous_state_vector().CopyToVector()
    ld.diagram.EvalTimeDerivatives(ctx)
    ctx.SetTime(1.0)
    got = ld.diagram.EvalTimeDerivatives(ctx).CopyToVector()
    fresh = ld.diagram.CreateDefaultContext()
    fresh.SetTime(1.0)
    fresh.SetContinuousState(x)
    want = ld.diagram.EvalTimeDerivatives(fresh).CopyToVector()
    np.testing.assert_array_equal(got, want)
    assert np.abs(got - ld.diagram.EvalTimeDerivatives(ld.create_context()).CopyToVector()
                  ).max() > 1.0  # the time matters here
