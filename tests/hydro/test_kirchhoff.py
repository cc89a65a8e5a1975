"""The Kirchhoff/Munk terms of the added mass (`hydrodynamics.kirchhoff_munk`)
item 5: against the Munk moment of a body in steady translation at an incidence, and
against the conservation of ½ Vᵀ (M + A) V of a body coasting in ideal fluid.

The body is the module box fully submerged, neutrally buoyant with its centre of mass at
its centre of buoyancy (gravity and buoyancy cancel at any attitude), no drag, no
slamming: only the added mass acts. Fully wetted, its added mass is constant: the
reference A0 scaled by S/S0 and carried to the box's centre (`added_mass.py`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario

L, B, H = 12.3, 5.65, 2.5
A11, A22, A33, A44, A55, A66 = 2.0e4, 6.0e4, 1.5e5, 4.0e4, 9.0e5, 7.0e5


def submerged(*extra):
    s = make_scenario(
        "ramp.lock_angle_deg=20", "effects.contact=false", "effects.drag=false",
        "effects.slamming=false", "initial.module.placement=pose",
        f"module.center_of_mass=[{L / 2}, 0.0, {H / 2}]",
        f"module.added_mass=[{A11}, {A22}, {A33}, {A44}, {A55}, {A66}]",
        "module.inertia=[1.5e5, 6.0e5, 6.5e5]", *extra)
    s.module.mass = s.environment.water_density * L * B * H
    s.initial.module.position = [60.0, 0.0, -20.0]  # keel 20 m down
    return s


def body_inertia(s, ld):
    """(M_rb, A): the rigid inertia and the added mass about the centre of mass, body axes,
    Drake order [rot; trans], at the initial state."""
    M_rb = np.diag([*s.module.inertia, s.module.mass, s.module.mass, s.module.mass])
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    x = ld.plant.GetPositionsAndVelocities(pc)
    A = ld.effects["added_mass"].current(x, ld.output(ctx, "wetted_surface.wetted_area"),
                                         ld.output(ctx, "wetted_surface.wetted_centroid"))[0]
    return M_rb, A


@pytest.mark.parametrize("kirchhoff", [True, False])
def test_munk_moment_of_a_body_translating_at_an_incidence(kirchhoff):
    """At speed U at incidence α in its x–z plane (ω = 0), Kirchhoff's equations give the
    Munk moment M_y = (A33 − A11) U² sin α cos α about the centre of mass (a destabilising
    moment turning the body broadside), s(A33 − A11) with the area factor s = S/S0, and
    (M + A) V̇ = [M_munk; 0]; the paper's model has no such moment."""
    U, alpha = 4.0, math.radians(20.0)
    v = [U * math.cos(alpha), 0.0, U * math.sin(alpha)]
    s = submerged(f"hydrodynamics.kirchhoff_munk={'true' if kirchhoff else 'false'}",
                  "simulation.duration=0.01", f"initial.module.velocity={v}")
    ld = make_launch_diagram(s)
    M_rb, A = body_inertia(s, ld)
    r = run_launch(launch=ld)
    h = ld.effects["added_mass"].hulls[0]
    scale = A[3, 3] / A11  # the translational block is carried unchanged: s · diag(A0_tt)
    np.testing.assert_allclose(np.diag(A)[3:], scale * np.array([A11, A22, A33]), rtol=1e-12)
    assert scale == pytest.approx(2 * (L * B + L * H + B * H) / h.S0, rel=1e-6)
    v_B = np.array(v)
    munk = -np.cross(v_B, A[3:, 3:] @ v_B) if kirchhoff else np.zeros(3)
    if kirchhoff:
        assert munk[1] == pytest.approx(scale * (A33 - A11) * U**2 * math.sin(alpha)
                                        * math.cos(alpha), rel=1e-12)
    Vdot = np.linalg.solve(M_rb + A, np.r_[munk, 0.0, 0.0, 0.0])
    # The recorder's first step holds the accelerations at t = 0 (module level: body axes
    # are world axes). Centre-of-mass accelerations from the timeseries at t = 0.
    alpha0 = np.array([r.steps[f"module_alpha_{ax}"][0] for ax in "xyz"])
    a0 = np.array([r.steps[f"module_a{ax}"][0] for ax in "xyz"])
    np.testing.assert_allclose(alpha0, Vdot[:3], atol=1e-9 + 1e-9 * np.abs(Vdot[:3]).max())
    np.testing.assert_allclose(a0, Vdot[3:], atol=1e-9 + 1e-9 * np.abs(Vdot[3:]).max())
    if kirchhoff:
        assert Vdot[1] > 1e-3  # a real moment: the test can tell the switch apart


@pytest.mark.parametrize("kirchhoff", [True, False])
def test_coasting_in_ideal_fluid_keeps_its_kinetic_energy(kirchhoff):
    """Tumbling and drifting with constant added mass and nothing else acting, Kirchhoff's
    equations conserve T = ½ Vᵀ (M + A) V (body axes at the centre of mass); the paper's
    simplified form does not for an anisotropic A."""
    s = submerged(f"hydrodynamics.kirchhoff_munk={'true' if kirchhoff else 'false'}",
                  "simulation.duration=6.0", "simulation.integrator=runge_kutta5",
                  "simulation.accuracy=1e-9", "simulation.max_step=0.01",
                  "initial.module.velocity=[1.5, -0.5, 0.8]",
                  "initial.module.angular_velocity=[0.2, 0.4, -0.3]")
    ld = make_launch_diagram(s)
    M_rb, A = body_inertia(s, ld)
    r = run_launch(launch=ld)
    R = r.poses["module"][:, :3, :3]
    w_B = np.einsum("nji,nj->ni", R, np.column_stack([r[f"module_w{ax}"] for ax in "xyz"]))
    v_B = np.einsum("nji,nj->ni", R, np.column_stack([r[f"module_v{ax}"] for ax in "xyz"]))
    V = np.hstack([w_B, v_B])
    T = 0.5 * np.einsum("ni,ij,nj->n", V, M_rb + A, V)
    drift = np.max(np.abs(T - T[0])) / T[0]
    if kirchhoff:
        assert drift < 1e-6  # integrator accuracy 1e-9 over 6 s
    else:
        assert drift > 1e-3  # the switch matters for this motion
