"""Added mass as inertia: natural periods against T = 2π √((M + A)/C), a body with three
times its mass in added mass against the analytic motion, the ramp's pitch about its
hinge against the independent hinge moment balance, and the inertia solve alone on
hand-built arrays against Newton's law."""

from __future__ import annotations

import math
import types

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from scipy.optimize import brentq

from drake_launch.diagram.hull_forces import Evaluation
from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.hydro.added_mass import AddedMass
from drake_launch.hydro.reference import AddedMassHull
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario
from tests.helpers import hinge_inertia, hinge_moment


def periods(t, y):
    """Times between upward zero crossings of y − mean(y), linearly interpolated."""
    y = y - np.mean(y)
    i = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return np.diff(tc)


def afloat(*extra):
    # The module alone (ramp locked out of reach), centre of mass at mid-length so heave and
    # pitch decouple, no drag and no slamming: an undamped oscillator with added mass.
    return make_scenario(
        "ramp.lock_angle_deg=20", "effects.contact=false", "effects.drag=false",
        "effects.slamming=false", "initial.module.placement=pose",
        "module.center_of_mass=[6.15, 0.0, 1.09]", "simulation.sample_rate=200", *extra)


def module_hull(ld):
    (h,) = [h for h in ld.effects["added_mass"].hulls if h.name == "module"]
    return h


def test_heave_period_of_the_floating_module():
    s = afloat("simulation.duration=20")
    m, env = s.module, s.environment
    T = m.mass / (env.water_density * m.length * m.breadth)
    s.initial.module.position = [60.0, 0.0, -T - 0.02]
    ld = make_launch_diagram(s)
    A33 = module_hull(ld).A0[5, 5]
    assert A33 > 3 * m.mass  # strip theory: a flat barge entrains ~4 times its mass
    C33 = env.water_density * env.gravity * m.length * m.breadth
    expected = 2 * math.pi * math.sqrt((m.mass + A33) / C33)
    r = run_launch(launch=ld)
    measured = periods(r.time, r["module_z"])
    assert len(measured) >= 4
    assert np.mean(measured) == pytest.approx(expected, rel=0.02)
    # Without the added mass it would be 1.57 s: the test can tell.
    assert expected > 2 * 2 * math.pi * math.sqrt(m.mass / C33)


def test_pitch_period_of_the_floating_module():
    s = afloat("simulation.duration=20", "initial.module.rpy_deg=[0, 0.5, 0]")
    m, env = s.module, s.environment
    T = m.mass / (env.water_density * m.length * m.breadth)
    s.initial.module.position = [60.0, 0.0, -T]
    ld = make_launch_diagram(s)
    A55 = module_hull(ld).A0[1, 1]
    V = m.mass / env.water_density
    GM_L = T / 2 + (m.breadth * m.length**3 / 12) / V - m.center_of_mass[2]
    C55 = env.water_density * env.gravity * V * GM_L
    expected = 2 * math.pi * math.sqrt((m.inertia[1] + A55) / C55)
    r = run_launch(launch=ld)
    measured = periods(r.time, r["module_pitch_deg"])
    assert len(measured) >= 4
    assert np.mean(measured) == pytest.approx(expected, rel=0.02)


def test_ramp_pitch_period_about_the_hinge():
    s = make_scenario("module.present=false", "effects.drag=false", "effects.slamming=false",
                      "simulation.duration=30", "simulation.sample_rate=200")
    # Stiffness from the independent hinge moment balance (trimesh volumes): C = −dM/dθ.
    theta = brentq(lambda a: hinge_moment(a, s), math.radians(1), math.radians(35))
    d = 1e-4
    C = -(hinge_moment(theta + d, s) - hinge_moment(theta - d, s)) / (2 * d)
    ld = make_launch_diagram(s)
    I, A = hinge_inertia(ld, s)
    expected = 2 * math.pi * math.sqrt((I + A) / C)
    s.initial.ramp_angle_deg = math.degrees(theta) + 0.3
    r = run_launch(launch=make_launch_diagram(s))
    measured = periods(r.time, r["ramp_angle_deg"])
    assert len(measured) >= 4
    assert np.mean(measured) == pytest.approx(expected, rel=0.02)
    assert A > I  # the pontoon's added inertia dominates: the test can tell


def test_three_times_its_mass_in_added_mass_is_stable_and_exact():
    """A submerged box, buoyancy 1.2 × its weight, with heave (and surge, sway) added mass
    three times its mass: it rises with a = 0.2 g M/(M + 3M) = 0.05 g, at the default
    integrator settings, from a standing start."""
    s = make_scenario("ramp.lock_angle_deg=20", "effects.contact=false", "effects.drag=false",
                      "initial.module.placement=pose", "simulation.duration=3.0",
                      "module.center_of_mass=[6.15, 0.0, 1.25]")
    m, rho = s.module, s.environment.water_density
    volume = m.length * m.breadth * m.height
    s.module.mass = rho * volume / 1.2
    s.initial.module.position = [60.0, 0.0, -12.0]
    # A(S) = A0 S/S0 (eq. 18): choose A0 so that A = 3 M at the submerged wetted area.
    S_full = 2 * (m.length * m.breadth + m.length * m.height + m.breadth * m.height)
    ld0 = make_launch_diagram(s)
    S0 = module_hull(ld0).S0
    a = 3 * s.module.mass * S0 / S_full
    s.module.added_mass = [a, a, a, 0.0, 0.0, 0.0]
    ld = make_launch_diagram(s)
    r = run_launch(launch=ld)
    acc = 0.2 * s.module.mass * s.environment.gravity / (4 * s.module.mass)
    z0 = r["module_z"][0]
    np.testing.assert_allclose(r["module_z"] - z0, 0.5 * acc * r.time**2, atol=1e-5)
    np.testing.assert_allclose(r["module_az"], acc, rtol=1e-6)
    assert np.all(np.abs(r["module_vx"]) < 1e-9)


@pytest.mark.parametrize("wet", [1.0, 0.5, 0.0])
def test_inertia_solve_of_one_body_on_hand_built_arrays(wet):
    """The inertia solve (`AddedMass.solve`) alone, on an `Evaluation` built by hand: one
    free body (mass m, principal inertias I_i, centre of mass at its origin, level) with a
    diagonal added mass A0 held at its centre of mass, wetted to the fraction s = S/S0 of
    its reference area, at rest under gravity and a net wrench [M; F]. Newton per axis:
    ω̇_i = M_i / (I_i + s A_i), v̇ = (F + m g) / (m + s A), and the generalized force the
    plant needs to produce that with its own gravity is τ = [I ω̇; m (v̇ − g)]."""
    m, I = 5.0e3, np.array([2.0e3, 3.0e3, 4.0e3])
    A = np.array([1.0e3, 5.0e3, 2.0e3, 3.0e3, 6.0e3, 9.0e3])  # [rot; trans], body axes
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("box", SpatialInertia(m, np.zeros(3), UnitInertia(*(I / m))))
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    p = np.array([0.0, 0.0, -1.0])
    plant.SetFreeBodyPose(ctx, body, RigidTransform(p))
    x = plant.GetPositionsAndVelocities(ctx)
    S0 = 40.0
    i = int(body.index())
    solve = AddedMass(plant, [AddedMassHull("box", i, np.zeros(3), np.diag(A), S0, 0)])
    solve.bind([i])
    ev = Evaluation.of_arrays([np.eye(3)] * 2, [np.zeros(3), p], x=x, plant_context=ctx)
    ev.v = x[plant.num_positions():]  # of_arrays leaves the whole [q; v] there
    # The wetted surface's result as the solve reads it: area and centroid (here the
    # centre of mass, so A0 needs no shifting).
    ev.results["wetted_surface"] = types.SimpleNamespace(
        wetted_area=np.array([wet * S0]), wetted_centroid=p[None, :])
    wrench = np.array([[4.0e3, -2.0e3, 1.0e3, 3.0e4, -1.0e4, 2.0e4]])  # [M; F] at Bo, W
    sol = solve.solve(ev, wrench)
    g = np.array([0.0, 0.0, -9.81])
    alpha = wrench[0, :3] / (I + wet * A[:3])
    a = (wrench[0, 3:] + m * g) / (m + wet * A[3:])
    # A 6 x 6 solve of diagonal systems: round-off only.
    np.testing.assert_allclose(sol.vdot, [*alpha, *a], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(sol.tau, [*(I * alpha), *(m * (a - g))], rtol=1e-12,
                               atol=1e-9)
    np.testing.assert_allclose(solve.output("added_mass", sol), wet * A, rtol=1e-12)
