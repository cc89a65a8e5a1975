"""The ramp stops at its 36 deg limit: a continuous plant ignores joint limits, the
one-sided spring-damper of `RampStop` holds the ramp there."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.contact.ramp_stop import RampStop, stop_torque
from drake_launch.diagram.hull_forces import Evaluation
from drake_launch.sim.run import run_launch
from tests.conftest import Rx, Ry, make_scenario


def test_ramp_held_at_36_deg_when_the_water_cannot_hold_it():
    # Hinge 25 m up: the pontoon never reaches the water, so the ramp falls to its stop.
    s = make_scenario("module.present=false", "ship.hinge_height=25.0",
                      "initial.ramp_angle_deg=20", "simulation.duration=6",
                      "simulation.sample_rate=200")
    r = run_launch(s)
    angle = r["ramp_angle_deg"]
    # Static deflection of the stop under the weight moment: M g x_cm cos(36°)/k.
    ramp, pontoon = s.ramp, s.pontoon
    g = s.environment.gravity
    c, sn = math.cos(math.radians(36)), math.sin(math.radians(36))
    x_r, z_r = ramp.length / 2, -ramp.structure_depth / 2
    x_p = ramp.length - pontoon.length / 2
    z_p = -ramp.structure_depth - pontoon.height / 2
    moment = g * (ramp.mass * (x_r * c + z_r * sn) + pontoon.mass * (x_p * c + z_p * sn))
    sag = math.degrees(moment / ramp.stop_stiffness)
    tail = r.time > 4.0
    assert np.mean(angle[tail]) == pytest.approx(36.0 + sag, abs=1e-3)
    assert np.ptp(angle[tail]) < 1e-3
    # It arrived at about 4.3 rad/s... and did not go through: overshoot under a degree.
    assert angle.max() < 37.0
    assert angle.max() > 36.0


def test_stop_law_pushes_and_never_pulls():
    lo, hi, k, c = 0.0, math.radians(36), 2e9, 1e8
    assert stop_torque(math.radians(20), 5.0, lo, hi, k, c) == 0.0
    assert stop_torque(hi + 0.01, 0.0, lo, hi, k, c) == pytest.approx(-k * 0.01)
    assert stop_torque(hi + 0.01, 1.0, lo, hi, k, c) == pytest.approx(-k * 0.01 - c)
    # Coming off the stop fast: the damper would pull; the stop gives nothing.
    assert stop_torque(hi + 0.001, -1.0, lo, hi, k, c) == 0.0
    assert stop_torque(lo - 0.01, 0.0, lo, hi, k, c) == pytest.approx(k * 0.01)


@pytest.mark.parametrize("theta_deg, rate, expected", [
    (36.5, 0.2, lambda k, c, d: -(k * d + c * 0.2)),  # past the upper stop, going on
    (36.5, -1.0, lambda k, c, d: 0.0),  # leaving it faster than the spring pushes: free
    (-0.4, -0.1, lambda k, c, d: k * d + c * 0.1),  # past the lower stop
    (20.0, 3.0, lambda k, c, d: 0.0),  # between the stops
])
def test_stop_effect_on_hand_built_arrays(theta_deg, rate, expected):
    """The `RampStop` effect on an `Evaluation` built by hand (state [θ, 0, θ̇], ship
    heeled and trimmed): by the one-sided law, τ = −(k δ + c θ̇) past the upper stop and
    k δ − c θ̇ past the lower one (δ ≥ 0 how far past), each only while it pushes back,
    as a moment ±τ y_S on the ramp and the ship (the hinge axis y_S in W)."""
    lo, hi, k, c = 0.0, math.radians(36.0), 2e9, 1e8
    stop = RampStop(0, 2, 2, 1, lo, hi, k, c)  # θ = x[0], θ̇ = x[2]; ramp 2, ship 1
    assert stop.body_indices == (2, 1)
    theta = math.radians(theta_deg)
    d = max(theta - hi, lo - theta, 0.0)
    R_WS = Rx(math.radians(4.0)) @ Ry(math.radians(-2.0))
    I, z = np.eye(3), np.zeros(3)
    ev = Evaluation.of_arrays([I, R_WS, I], [z, [0.0, 0.0, 8.0], [1.0, 0.0, 8.0]],
                              x=[theta, 0.0, rate])
    result = stop.calc(ev)
    tau = expected(k, c, d)
    assert stop.output("stop_torque", result)[0] == pytest.approx(tau, rel=1e-12, abs=0.0)
    W = stop.wrenches(result)
    y_S = R_WS[:, 1]
    np.testing.assert_allclose(W, [[*(tau * y_S), 0, 0, 0], [*(-tau * y_S), 0, 0, 0]],
                               rtol=1e-12, atol=0.0)
