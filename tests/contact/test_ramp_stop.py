"""The ramp stops at its 36 deg limit: a continuous plant ignores joint limits, the
one-sided spring-damper of `RampStop` holds the ramp there."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.contact.ramp_stop import stop_torque
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario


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
