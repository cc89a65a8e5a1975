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
from tests.conftest import make_scenario
from tests.helpers import hinge_moment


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
