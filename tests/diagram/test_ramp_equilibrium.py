"""The ramp with its pontoon and no module comes to rest where an independent moment
balance about the hinge says it should.

Reference (computed here, not by the model): the pontoon and the flooded ramp structure
are boxes built with trimesh at the ramp angle θ; trimesh slices them at z = 0 for the
immersed volume and its centroid; the hinge moment of gravity (ramp and pontoon masses at
their centres of mass) and buoyancy is solved for zero with scipy's brentq.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import Ry, box_mesh, make_scenario, sliced_volume, transform


def hinge_moment(theta: float, s) -> float:
    """Moment about +y at the hinge [N m] (positive lowers the free end)."""
    r, p, env = s.ramp, s.pontoon, s.environment
    rho, g = env.water_density, env.gravity
    R = Ry(theta)
    o = np.array([0.0, 0.0, s.ship.hinge_height])
    x_p = r.length - p.end_offset - p.length / 2
    c_p = np.array([x_p, 0.0, -r.structure_depth - p.height / 2])
    pontoon = transform(box_mesh([-p.length / 2, -p.breadth / 2, -p.height / 2],
                                 [p.length / 2, p.breadth / 2, p.height / 2]), R, R @ c_p + o)
    structure = transform(box_mesh([0, -r.breadth / 2, -r.structure_depth],
                                   [r.length, r.breadth / 2, 0.0]), R, o)
    fraction = (r.mass / r.steel_density) / (r.length * r.breadth * r.structure_depth)

    def my(point, f):  # y-moment about the hinge of a vertical force f at point
        return -(point[0] - o[0]) * f  # (r × F)_y = r_z F_x − r_x F_z with F = (0, 0, f)

    m = my(R @ np.array([r.length / 2, 0, -r.structure_depth / 2]) + o, -r.mass * g)
    m += my(R @ c_p + o, -p.mass * g)
    v, c = sliced_volume(pontoon)
    m += my(c, rho * g * v)
    v, c = sliced_volume(structure)
    m += my(c, rho * g * v * fraction)
    return m


def hinge_inertia(ld, s) -> tuple[float, float]:
    """(I, A) about the hinge axis [kg m²]: the rigid inertia of ramp and pontoon (parallel
    axes from the scenario's inertias and the layout's centres of mass) and the added
    inertia of pontoon and structure, A0 of each (body axes = ramp axes, about its centre
    of mass) seen by the hinge rotation V = [e_y; e_y × r]."""
    lay = ld.layout
    r_cm, p_cm = lay.ramp_com_R, lay.X_RP.translation()
    I = (s.ramp.inertia[1] + s.ramp.mass * (r_cm[0] ** 2 + r_cm[2] ** 2)
         + s.pontoon.inertia[1] + s.pontoon.mass * (p_cm[0] ** 2 + p_cm[2] ** 2))
    A = 0.0
    ey = np.array([0.0, 1.0, 0.0])
    for h in ld.effects["added_mass"].hulls:
        rc = r_cm if h.name == "ramp_structure" else p_cm
        V = np.concatenate([ey, np.cross(ey, rc)])
        A += V @ h.A0 @ V
    return I, A


def hinge_acceleration(ld, context, theta: float) -> float:
    """The Diagram's angular acceleration of the hinge at angle θ, at rest."""
    pc = ld.plant_context(context)
    ld.hinge.set_angle(pc, theta)
    ld.hinge.set_angular_rate(pc, 0.0)
    xdot = ld.diagram.EvalTimeDerivatives(context).CopyToVector()
    nq = ld.plant.num_positions()
    return xdot[nq + ld.hinge.velocity_start()]


@pytest.mark.parametrize("hinge_height", [5.0, 7.0, 9.0])
def test_static_equilibrium_of_the_diagram_matches_the_moment_balance(hinge_height):
    s = make_scenario("module.present=false", f"ship.hinge_height={hinge_height}")
    theta_ref = brentq(lambda th: hinge_moment(th, s), math.radians(0.5),
                       math.radians(35.9), xtol=1e-12)
    ld = make_launch_diagram(s)
    ctx = ld.create_context()
    theta = brentq(lambda th: hinge_acceleration(ld, ctx, th), math.radians(0.5),
                   math.radians(35.9), xtol=1e-12)
    # Both sides are exact integrals of the same physics; the difference is round-off and
    # the root tolerance. 1e-6 deg is far below anything a user could notice.
    assert math.degrees(theta) == pytest.approx(math.degrees(theta_ref), abs=1e-6)


def test_a_damped_ramp_settles_on_the_moment_balance():
    """Released 1.7 deg away, the ramp swings about the balance angle with decaying
    amplitude (panel drag and slamming are the only damping, both weak at small
    amplitude: the swing still has a tenth of its first size after 50 s)."""
    s = make_scenario("module.present=false", "ship.hinge_height=7.0",
                      "initial.ramp_angle_deg=20", "simulation.duration=60",
                      "simulation.sample_rate=20")
    theta_ref = math.degrees(brentq(lambda th: hinge_moment(th, s), math.radians(0.5),
                                    math.radians(35.9), xtol=1e-12))
    r = run_launch(s)
    angle, t = r["ramp_angle_deg"], r.time
    first = np.ptp(angle[t < 10.0])
    last = np.ptp(angle[t > 50.0])
    assert last < 0.15 * first
    # The mean over the last 10 s (several pitch periods) sits on the balance angle; the
    # remaining swing is ~0.3 deg peak to peak, so 0.02 deg bounds the averaging error.
    assert np.mean(angle[t > 50.0]) == pytest.approx(theta_ref, abs=0.02)
