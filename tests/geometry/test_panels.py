"""Panel clipping and pressure integration against trimesh's exact sliced volume.

Reference: trimesh slices the same hull at z = 0 with a capped section and integrates its
volume and centroid by the divergence theorem; nothing of our clipping is used there.
Tolerances: buoyancy within 1e-6 relative, centre of buoyancy within 1 mm, at
any heel and trim, at the default mesh. Our integration is exact, so the observed error
is round-off (~1e-14); the bounds are the specification's.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_launch.geometry.hull import make_box_hull
from drake_launch.geometry.panels import PanelSet, clip_triangles, integrate_linear_pressure, place
from drake_launch.model.layout import make_layout
from tests.conftest import make_scenario, sliced_volume

RHO, G = 1025.0, 9.81


def buoyancy(hull, R, p):
    """Force and moment about the world origin from our panels, in still water."""
    V = hull.vertices_B @ R.T + p
    tri = V[hull.faces]
    wp = clip_triangles(tri, -tri[..., 2])
    f, m = integrate_linear_pressure(wp.sub_vertices, wp.sub_area_vectors,
                                     RHO * G * wp.sub_depths, np.zeros(3))
    return f, m, wp


@pytest.mark.parametrize("name", ["module", "pontoon", "ramp_structure"])
def test_buoyancy_equals_sliced_volume_at_any_attitude(name, rng):
    layout = make_layout(make_scenario())
    hull = getattr(layout, {"module": "module_hull", "pontoon": "pontoon_hull",
                            "ramp_structure": "ramp_structure"}[name])
    ext = hull.bounds_B[1] - hull.bounds_B[0]
    centre = hull.bounds_B.mean(axis=0)
    checked = 0
    for _ in range(40):
        R = Rotation.from_euler("xyz", rng.uniform(-60, 60, 3), degrees=True).as_matrix()
        # Put the hull centre within ±40 % of its size of the water plane: partly wet.
        p = -R @ centre + np.array([*rng.uniform(-5, 5, 2),
                                    rng.uniform(-0.4, 0.4) * ext.max()])
        f, m, _ = buoyancy(hull, R, p)
        vol, cb = sliced_volume(hull.to_trimesh().apply_transform(_T(R, p)))
        if vol < 1e-3 * hull.volume:
            continue
        fb = RHO * G * vol
        assert abs(f[2] - fb) <= 1e-6 * fb
        assert np.hypot(f[0], f[1]) <= 1e-6 * fb
        # Centre of buoyancy from the moment: m = cb × f with f = (0, 0, fb).
        cb_xy = np.array([-m[1], m[0]]) / f[2]
        assert np.all(np.abs(cb_xy - cb[:2]) <= 1e-3)
        checked += 1
    assert checked >= 20


def _T(R, p):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def test_coarsest_box_is_exact_too():
    """Twelve triangles, cut through: the linear-pressure rule is exact at any fineness
    (the centroid rule of eq. 3 alone would get the moment wrong here)."""
    hull = make_box_hull("box", [0, -1, 0], [4, 1, 1], max_panel_size=10.0)
    assert len(hull.faces) == 12
    R = Rotation.from_euler("xyz", [17, -11, 5], degrees=True).as_matrix()
    p = np.array([0.3, 0.1, -0.4])
    f, m, _ = buoyancy(hull, R, p)
    vol, cb = sliced_volume(hull.to_trimesh().apply_transform(_T(R, p)))
    assert f[2] == pytest.approx(RHO * G * vol, rel=1e-9)
    assert np.array([-m[1], m[0]]) / f[2] == pytest.approx(cb[:2], abs=1e-9)


def test_wetted_area_of_a_heeled_box():
    """Wetted area of a box floating level at draught T: bottom + sides below T."""
    L, B, H, T = 12.0, 5.0, 2.0, 0.7
    hull = make_box_hull("box", [0, -B / 2, 0], [L, B / 2, H], 1.0)
    _, _, wp = buoyancy(hull, np.eye(3), np.array([0, 0, -T]))
    assert wp.total_wetted_area == pytest.approx(L * B + 2 * (L + B) * T, rel=1e-12)


def test_place_moves_every_hull_with_its_body(rng):
    a = make_box_hull("a", [0, 0, 0], [1, 2, 3], 1.0)
    b = make_box_hull("b", [-1, -1, -1], [1, 1, 1], 0.5)
    ps = PanelSet.from_hulls([a, b])
    R = np.stack([Rotation.random(random_state=1).as_matrix(),
                  Rotation.random(random_state=2).as_matrix()])
    p = rng.normal(size=(2, 3))
    p_WV, S_W, n_W = place(ps, R, p)
    na = len(a.vertices_B)
    np.testing.assert_allclose(p_WV[:na], a.vertices_B @ R[0].T + p[0], atol=1e-12)
    np.testing.assert_allclose(p_WV[na:], b.vertices_B @ R[1].T + p[1], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(n_W, axis=1), 1.0, atol=1e-12)
