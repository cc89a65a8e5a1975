"""Strip theory with Lewis sections against closed-form 2-D and 3-D added masses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.geometry.hull import make_box_hull
from drake_launch.hydro.strip_theory import (
    immersed_sections,
    lewis_coefficients,
    section_coefficients,
    strip_added_mass,
)

RHO = 1025.0


def test_semicircle_is_the_trivial_lewis_form():
    a1, a3 = lewis_coefficients(1.0, math.pi / 4)
    assert abs(a1) < 1e-12 and abs(a3) < 1e-12
    R = 1.7
    a22, a33, a44 = section_coefficients([2 * R], [R], [math.pi * R**2 / 2], RHO)
    # Half of a circle's ρπR² (heave and sway), no roll added inertia for a circle.
    assert a33[0] == pytest.approx(RHO * math.pi * R**2 / 2, rel=1e-12)
    assert a22[0] == pytest.approx(RHO * math.pi * R**2 / 2, rel=1e-12)
    assert a44[0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("b,T", [(3.0, 1.0), (1.0, 2.5)])
def test_half_ellipse_heave_and_sway(b, T):
    """A half-ellipse (σ = π/4) is a Lewis form with a3 = 0; the doubled ellipse moving
    across a semi-axis c has ρπc² (Lamb), half of it at the free surface."""
    a22, a33, _ = section_coefficients([2 * b], [T], [math.pi * b * T / 2], RHO)
    assert a33[0] == pytest.approx(RHO * math.pi * b**2 / 2, rel=1e-9)
    assert a22[0] == pytest.approx(RHO * math.pi * T**2 / 2, rel=1e-9)


def test_flat_plate_limit_is_von_karman():
    b = 2.0
    a22, a33, a44 = section_coefficients([2 * b], [1e-7], [2 * b * 1e-7], RHO)
    assert a33[0] == pytest.approx(RHO * math.pi * b**2 / 2, rel=1e-5)
    # Plate rotation: πρb⁴/8 for the doubled plate, half at the surface.
    assert a44[0] == pytest.approx(RHO * math.pi * b**4 / 16, rel=1e-4)


def test_box_sections_and_strip_sums():
    L, B, H, T = 12.0, 5.0, 2.0, 0.6
    hull = make_box_hull("box", [0, -B / 2, 0], [L, B / 2, H], 1.0)
    X = np.eye(4)
    X[2, 3] = -T
    mesh = hull.to_trimesh()
    mesh.apply_transform(X)
    sec = immersed_sections(mesh, np.array([1.0, 0, 0]), 8)
    np.testing.assert_allclose(sec.beam, B, rtol=1e-12)
    np.testing.assert_allclose(sec.draught, T, rtol=1e-12)
    np.testing.assert_allclose(sec.area, B * T, rtol=1e-12)
    a22, a33, a44 = section_coefficients([B], [T], [B * T], RHO)
    P = np.array([L / 2, 0.0, 1.0])  # reference point at mid-length, 1 m above the keel
    A = strip_added_mass(hull, X, P, RHO, n_strips=40)
    # [rot x, y, z; trans x, y, z]
    assert A[5, 5] == pytest.approx(a33[0] * L, rel=1e-12)
    assert A[4, 4] == pytest.approx(a22[0] * L, rel=1e-12)
    # Pitch about mid-length: ∫ a33 x² dx over 40 strips = a33 (L³/12)(1 − 1/40²).
    assert A[1, 1] == pytest.approx(a33[0] * L**3 / 12 * (1 - 1 / 40**2), rel=1e-12)
    assert A[2, 2] == pytest.approx(a22[0] * L**3 / 12 * (1 - 1 / 40**2), rel=1e-12)
    # Sway acts at mid-draught, 1 + T/2 below P: roll-sway coupling and roll inertia.
    zs = -(1.0 - T) - T / 2
    assert A[0, 4] == pytest.approx(-a22[0] * zs * L, rel=1e-12)
    assert A[0, 0] == pytest.approx((a44[0] + a22[0] * zs**2) * L, rel=1e-12)
    # Symmetric about P: no heave-pitch or sway-yaw coupling.
    assert abs(A[1, 5]) < 1e-6 * A[5, 5] and abs(A[2, 4]) < 1e-6 * A[4, 4]
    np.testing.assert_allclose(A, A.T, atol=1e-9)
    assert np.all(np.linalg.eigvalsh(A) > 0)


def test_added_mass_rotates_with_the_body():
    """The same hull at the same immersion, yawed by 90°: body-frame A is unchanged."""
    hull = make_box_hull("box", [-3, -1, -0.5], [3, 1, 0.5], 0.5)
    X = np.eye(4)
    X[2, 3] = -0.2
    A = strip_added_mass(hull, X, [0, 0, 0], RHO)
    Y = X.copy()
    Y[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    np.testing.assert_allclose(strip_added_mass(hull, Y, [0, 0, 0], RHO), A, rtol=1e-9,
                               atol=1e-6)


def test_a_repeated_call_gives_the_computed_result_and_no_other():
    """`strip_added_mass` keeps its results by input (a sweep rebuilds the same hulls): the
    kept result is the computed one to the bit, a change of any input (the mesh, the
    pose, the reference point, the density, the strips) is computed afresh, and a caller
    changing the matrix it got does not change the next answer."""
    from drake_launch.hydro import strip_theory

    hull = make_box_hull("box", [-3, -1, -0.5], [3, 1, 0.5], 0.5)
    X = np.eye(4)
    X[2, 3] = -0.2
    strip_theory._strip_added_mass_kept.cache_clear()
    A = strip_added_mass(hull, X, [0, 0, 0], RHO)
    fresh = strip_theory._strip_added_mass(hull.vertices_B, hull.faces, X, np.zeros(3),
                                           RHO, 40)
    assert np.array_equal(A, fresh)
    A[:] = 0.0  # the caller's copy
    assert np.array_equal(strip_added_mass(hull, X, [0, 0, 0], RHO), fresh)
    deeper = X.copy()
    deeper[2, 3] = -0.3
    longer = make_box_hull("box", [-3, -1, -0.5], [3.5, 1, 0.5], 0.5)
    for other in (strip_added_mass(longer, X, [0, 0, 0], RHO),
                  strip_added_mass(hull, deeper, [0, 0, 0], RHO),
                  strip_added_mass(hull, X, [1.0, 0, 0], RHO),
                  strip_added_mass(hull, X, [0, 0, 0], 1000.0),
                  strip_added_mass(hull, X, [0, 0, 0], RHO, n_strips=20)):
        assert not np.allclose(other, fresh, rtol=1e-6, atol=0.0)
