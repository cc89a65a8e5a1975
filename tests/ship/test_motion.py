"""The prescribed ship's velocity and acceleration (`ShipMotion.state`, analytic in t)
against central differences of its own pose and velocity: calculus, not our formulas."""

from __future__ import annotations

import numpy as np
import pytest

from drake_launch.model.layout import X_WS_at_rest
from drake_launch.scenario.load import load_scenario
from drake_launch.ship.motion import ShipMotion
from drake_launch.ship.rao import read_rao_table
from drake_launch.waves.sea import wave_field_for
from tests.conftest import REPO


@pytest.mark.parametrize("speed", [0.0, 2.0])
def test_velocity_and_acceleration_are_the_rates_of_the_pose(speed):
    """The rough head seas' RAO ship (200 components, sailing at ``speed``), inside the
    waves' start-up ramp (t < 10 s, where r(t) adds its own rates) and after it.
    ω× = Ṙ Rᵀ, v = ṗ, α = ω̇ and a = v̇ by central differences with h = 1e-4 s: their
    truncation error is h²/6 of the third derivative (ω_e ≤ 3 rad/s, amplitudes ≤ 1 m
    and 0.05 rad: ≲ 5e-8) and their rounding ε |p| / h ≈ 1e-10 (|p| ≈ 100 m); asserted
    within 1e-6 of each quantity's peak. A sign or factor error in any derivative term
    (the ramp's, the Euler-rate map N, the lever arm to the ship origin) is of order 1."""
    s = load_scenario(REPO / "scenarios" / "rough_head_seas_hs3.yaml",
                      [f"ship.forward_speed={speed}"])
    m = ShipMotion(wave_field_for(s), read_rao_table(s.ship.rao_table), s.ship.rao_origin,
                   X_WS_at_rest(s), s.ship.forward_speed)
    h = 1e-4
    ts = np.concatenate([np.linspace(0.5, 9.5, 7), np.linspace(10.5, 60.0, 9)])
    got, fd = [], []
    for t in ts:
        lo, mid, hi = m.state(t - h), m.state(t), m.state(t + h)
        R = mid.X_WS.rotation().matrix()
        Rd = (hi.X_WS.rotation().matrix() - lo.X_WS.rotation().matrix()) / (2 * h)
        W = Rd @ R.T
        w_fd = np.array([W[2, 1], W[0, 2], W[1, 0]])
        v_fd = (hi.X_WS.translation() - lo.X_WS.translation()) / (2 * h)
        A_fd = (hi.V_WS - lo.V_WS) / (2 * h)
        got.append(np.concatenate([mid.V_WS, mid.A_WS]))
        fd.append(np.concatenate([w_fd, v_fd, A_fd]))
    got, fd = np.array(got), np.array(fd)
    for k, name in enumerate(["w", "v", "alpha", "a"]):
        g, f = got[:, 3 * k:3 * k + 3], fd[:, 3 * k:3 * k + 3]
        peak = np.max(np.abs(g))
        assert peak > 0.0
        assert np.max(np.abs(g - f)) <= 1e-6 * peak, name
