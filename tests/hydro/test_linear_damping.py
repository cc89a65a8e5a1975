"""The linear damper (`LinearDamping`, the free ship's `ShipDamping`) on hand-built arrays
(`Evaluation.of_arrays`, no Diagram): f = −c v at the centre of mass, per world axis, and
m = −c_r ω plus that force's moment about the body origin."""

from __future__ import annotations

import math

import numpy as np

from drake_launch.diagram.hull_forces import Evaluation
from drake_launch.hydro.linear_damping import LinearDamping, ShipDamping
from tests.conftest import Ry, Rz

C_T, C_R = np.array([1e4, 2e4, 3e4]), np.array([1e5, 2e5, 3e5])
P_COM = np.array([1.0, 0.5, -0.2])
R = Rz(math.radians(30.0)) @ Ry(math.radians(10.0))


def evaluation(w, v):
    z = np.zeros(3)
    return Evaluation.of_arrays([np.eye(3), R], [z, [4.0, 5.0, -1.0]], [z, w], [z, v])


def test_a_translating_body_feels_minus_c_v():
    damper = LinearDamping(1, P_COM, C_T, C_R)
    assert damper.body_indices == (1,)
    v = np.array([1.0, -2.0, 0.5])
    (W,) = damper.calc(evaluation(np.zeros(3), v))
    f = -C_T * v
    # Products of a few numbers: round-off only.
    np.testing.assert_allclose(W[3:], f, rtol=1e-14)
    np.testing.assert_allclose(W[:3], np.cross(R @ P_COM, f), rtol=1e-13, atol=1e-9)


def test_a_rotating_body_is_damped_at_its_centre_of_mass():
    # ω moves the centre of mass at v + ω × r (r = R p_BoBcm): that velocity is damped, and
    # the rotation by −c_r ω.
    w, v = np.array([0.1, -0.2, 0.3]), np.array([1.0, 2.0, 3.0])
    r = R @ P_COM
    f = -C_T * (v + np.cross(w, r))
    m = -C_R * w + np.cross(r, f)
    for damper in (LinearDamping(1, P_COM, C_T, C_R), ShipDamping(1, P_COM, C_T, C_R)):
        (W,) = damper.calc(evaluation(w, v))
        np.testing.assert_allclose(W, [*m, *f], rtol=1e-13, atol=1e-9)
        np.testing.assert_allclose(damper.wrench(R, w, v), W, rtol=1e-14, atol=1e-12)
