"""The node force law (paper eqs. 6–9, friction sign of docs/paper_data.md) on single nodes, and the
`NodeContact` effect on hand-built arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.contact.node_contact import SUMMARY_FIELDS, NodeContact
from drake_launch.contact.nodes import ContactLaw, ContactModel, ContactPair, NodeSet, Patch
from drake_launch.diagram.hull_forces import Evaluation
from tests.conftest import Ry, Rz

LAW = ContactLaw(stiffness=5e6, max_force=3e5, damping=4e4, friction=0.1,
                 regularisation_speed=0.01)


def one_node(depth, v_node, law=LAW, x=0.0):
    """A node at (x, 0, -depth) on body 0 against a patch z = 0, |x|, |y| <= 1, body 1."""
    pair = ContactPair(NodeSet("n", 0, np.array([[x, 0.0, -depth]])),
                       Patch("p", 1, np.eye(3), np.zeros(3), (-1, 1), (-1, 1), 0.5))
    model = ContactModel([pair], law)
    R = np.stack([np.eye(3)] * 2)
    p = np.zeros((2, 3))
    w = np.zeros((2, 3))
    v = np.array([v_node, [0.0, 0.0, 0.0]], float)
    return model.evaluate(R, p, w, v)


def test_spring_is_linear_then_capped():
    for d in (0.001, 0.01, 0.05):
        f = one_node(d, [0, 0, 0])[4][0]
        assert f[2] == pytest.approx(5e6 * d)
    assert one_node(0.08, [0, 0, 0])[4][0][2] == pytest.approx(3e5)  # R_MAX


def test_damping_opposes_normal_velocity_and_never_pulls():
    closing = one_node(0.01, [0, 0, -1.0])[4][0][2]
    opening = one_node(0.01, [0, 0, 0.5])[4][0][2]
    assert closing == pytest.approx(5e4 + 4e4 * 1.0)
    assert opening == pytest.approx(5e4 - 4e4 * 0.5)
    # Separating fast: spring 5e4 minus damping 4e5 would pull; the law gives zero.
    assert one_node(0.01, [0, 0, 10.0])[4][0][2] == 0.0


def test_friction_opposes_sliding_and_is_mu_times_the_normal_force():
    f = one_node(0.01, [2.0, -1.0, 0.0])[4][0]
    t = f[:2]
    assert np.dot(t, [2.0, -1.0]) < 0  # opposes the sliding direction
    assert np.linalg.norm(t) == pytest.approx(0.1 * 5e4, rel=1e-4)  # |V_T| >> v_reg
    # Regularised at rest: no friction at zero sliding speed.
    assert np.allclose(one_node(0.01, [0, 0, 0])[4][0][:2], 0.0)


def test_no_force_outside_the_patch_or_too_deep():
    assert not one_node(0.01, [0, 0, 0], x=1.5)[1][0]
    assert not one_node(0.6, [0, 0, 0])[1][0]
    assert not one_node(-0.01, [0, 0, 0])[1][0]


def test_reaction_on_the_patch_body_is_equal_and_opposite():
    wrench = one_node(0.02, [1.0, 0.5, -0.3], x=0.7)[5]
    assert np.allclose(wrench[0] + wrench[1], 0.0)


def test_friction_follows_the_actual_normal_force_with_its_damping():
    """|F_T| = μ N with N = max(0, R_N − c v_n) (spring and damper): more while the node
    closes, less while it opens, none while it separates so fast that N = 0."""
    for vn, N in ((-1.0, 5e4 + 4e4), (0.5, 5e4 - 2e4), (10.0, 0.0)):
        f = one_node(0.01, [3.0, 0.0, vn])[4][0]
        assert f[2] == pytest.approx(N)
        # |V_T| = 3 m/s >> v_reg: the regularisation factor is 3/sqrt(9 + 1e-4).
        assert -f[0] == pytest.approx(0.1 * N * 3.0 / np.sqrt(9.0 + 1e-4), rel=1e-12, abs=1e-9)


def test_node_contact_effect_on_hand_built_arrays():
    """The `NodeContact` effect on an `Evaluation` built by hand: a module node pressed
    Δs = 10 mm into a ramp deck sloping 20°, closing at 0.5 m/s and sliding up the slope at
    1 m/s. By the law: N = E Δs + c 0.5 along the deck's normal n, friction μ N against the
    sliding (regularised: × 1/√(1 + v_reg²)); the module gets f at the node, the ramp −f
    there (moments about each body's origin), and `contact_summary` reports them."""
    ds, vn, vt = 0.01, 0.5, 1.0
    R_WR, p_WR = Ry(math.radians(-20.0)), np.array([1.0, 2.0, 3.0])
    deck = Patch("deck", 2, np.eye(3), np.array([0.0, 0.0, 0.5]), (0.0, 10.0), (-1.0, 1.0),
                 0.5)
    p_MN = np.array([0.3, 0.2, 0.0])
    pair = ContactPair(NodeSet("nodes", 1, p_MN[None, :]), deck)
    contact = NodeContact([pair], LAW, module_index=1, ramp_index=2, ship_index=3)
    assert contact.body_indices == (1, 2)
    n, t = R_WR[:, 2], R_WR[:, 0]  # the deck's normal, and x_R along the deck
    q = p_WR + R_WR @ np.array([2.0, 0.3, 0.5]) - ds * n  # the node, Δs under the deck
    R_WM = Rz(0.4) @ R_WR
    p_WM = q - R_WM @ p_MN
    I, z = np.eye(3), np.zeros(3)
    ev = Evaluation.of_arrays([I, R_WM, R_WR, I], [z, p_WM, p_WR, [0.0, 0.0, 9.0]],
                              v_WBo=[z, -vn * n + vt * t, z, z])
    result = contact.calc(ev)
    W = contact.wrenches(result)
    N = LAW.stiffness * ds + LAW.damping * vn
    f = N * n - LAW.friction * N * vt / math.sqrt(vt**2 + LAW.regularisation_speed**2) * t
    # Δs is a difference of positions of metres: 1e-10 relative covers its round-off.
    tol = 1e-10 * N
    np.testing.assert_allclose(W[0, 3:], f, rtol=0, atol=tol)
    np.testing.assert_allclose(W[0, :3], np.cross(q - p_WM, f), rtol=0, atol=10 * tol)
    np.testing.assert_allclose(W[1, 3:], -f, rtol=0, atol=tol)
    np.testing.assert_allclose(W[1, :3], np.cross(q - p_WR, -f), rtol=0, atol=10 * tol)
    # Equal and opposite: no net force, no net moment about the world origin.
    np.testing.assert_allclose(W[0, 3:] + W[1, 3:], 0.0, atol=1e-12 * N)
    m_O = sum(W[k, :3] + np.cross(pk, W[k, 3:]) for k, pk in enumerate((p_WM, p_WR)))
    np.testing.assert_allclose(m_O, 0.0, atol=1e-12 * N * 10.0)
    s = dict(zip(SUMMARY_FIELDS, contact.output("contact_summary", result), strict=True))
    np.testing.assert_allclose([s["module_fx"], s["module_fy"], s["module_fz"]], f, atol=tol)
    assert s["ramp_normal_force"] == pytest.approx(N, rel=1e-10)
    assert s["max_node_force"] == pytest.approx(N, rel=1e-10)
    assert s["max_penetration"] == pytest.approx(ds, rel=1e-10)
    assert (s["ramp_active_nodes"], s["ship_active_nodes"], s["ship_normal_force"]) == (1, 0, 0)
