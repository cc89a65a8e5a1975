"""The release hook on hand-built arrays (`Evaluation.of_arrays`, no Diagram): a wire that
pulls the module up its carrier's x axis with T = max(0, k Δ + c Δ̇) until the release
time, Δ how far the hook point is past its anchor along x_C."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.contact.release_hook import ReleaseHook
from drake_launch.diagram.hull_forces import Evaluation
from tests.conftest import Ry, Rz

K, C, RELEASE = 1.0e6, 2.0e4, 2.0
P_MH = np.array([0.2, 0.0, -0.1])  # the hook on the module
P_CA = np.array([5.0, 0.0, 0.3])  # the anchor on the carrier
R_WC, P_WC = Rz(math.radians(10.0)) @ Ry(math.radians(-25.0)), np.array([3.0, -1.0, 7.0])
R_WM = R_WC @ Rz(0.05)


def hooked(delta, t=0.5, v_M=(0.0, 0.0, 0.0), w_C=(0.0, 0.0, 0.0), v_C=(0.0, 0.0, 0.0)):
    """(hook, evaluation, p_h, p_WM): module 1 with its hook Δ down-slope of the anchor on
    carrier 2 (x_C down the slope), the module translating at v_M, the carrier at ω_C,
    v_C."""
    x_C = R_WC[:, 0]
    p_h = P_WC + R_WC @ P_CA + delta * x_C
    p_WM = p_h - R_WM @ P_MH
    z = np.zeros(3)
    ev = Evaluation.of_arrays([np.eye(3), R_WM, R_WC], [z, p_WM, P_WC], [z, z, w_C],
                              [z, v_M, v_C], t=t)
    return ReleaseHook(1, 2, P_MH, P_CA, RELEASE, K, C), ev, p_h, p_WM


def test_held_module_feels_k_delta_up_the_slope_and_the_carrier_its_reaction():
    delta = 0.02
    hook, ev, p_h, p_WM = hooked(delta)
    assert hook.body_indices == (1, 2)
    T = K * delta
    f = -T * R_WC[:, 0]  # on the module, up the carrier's x axis
    W = hook.calc(ev)
    # Δ is a difference of positions of metres: round-off 1e-10 of T.
    assert hook.tension(ev).tension == pytest.approx(T, rel=1e-10)
    np.testing.assert_allclose(W[0], [*np.cross(p_h - p_WM, f), *f], rtol=0, atol=1e-9 * T)
    np.testing.assert_allclose(W[1], [*np.cross(p_h - P_WC, -f), *-f], rtol=0,
                               atol=1e-9 * T)


def test_the_wire_damps_the_relative_speed_along_it():
    # The module slides down the slope at 0.3 m/s while the carrier pitches at 0.1 rad/s
    # and surges: Δ̇ = (v_h − v_a) · x_C, v_a the carrier's own point at the hook.
    delta, w_C, v_C = 0.02, np.array([0.0, 0.1, 0.0]), np.array([0.4, 0.0, 0.1])
    v_M = 0.3 * R_WC[:, 0]
    hook, ev, p_h, _ = hooked(delta, v_M=v_M, w_C=w_C, v_C=v_C)
    rate = (v_M - (v_C + np.cross(w_C, p_h - P_WC))) @ R_WC[:, 0]
    T = K * delta + C * rate
    assert T > 0.0 and abs(T - K * delta) > 0.1 * K * delta  # the damper matters here
    assert hook.tension(ev).tension == pytest.approx(T, rel=1e-10)
    np.testing.assert_allclose(hook.calc(ev)[0, 3:], -T * R_WC[:, 0], rtol=0, atol=1e-9 * T)


@pytest.mark.parametrize("delta, t", [(-0.01, 0.5), (0.02, RELEASE)])
def test_a_slack_wire_or_a_released_hook_pulls_nothing(delta, t):
    hook, ev, _, _ = hooked(delta, t=t)
    np.testing.assert_array_equal(hook.calc(ev), np.zeros((2, 6)))
