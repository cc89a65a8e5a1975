"""The sea at hull vertices from per-axis phase tables (`WaveField.hull_surface`,
`geometry.panels.VertexGrid`) against the direct evaluation at the same points
(`WaveField.surface`, itself checked against the closed-form Airy formulas in
test_field.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from drake_launch.geometry.hull import HullMesh, make_box_hull
from drake_launch.geometry.panels import PanelSet, place
from drake_launch.waves.field import WaveField

RHO, G = 1025.0, 9.81


def hulls():
    """Two boxes (a grid of stations, waterlines and buttocks) and an icosphere with its
    vertices jittered by up to 1 mm (no two share a coordinate: computed directly)."""
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=1.5)
    jitter = np.random.default_rng(7).uniform(-1e-3, 1e-3, sphere.vertices.shape)
    return [make_box_hull("module", [0.0, -2.8, 0.0], [12.3, 2.8, 2.2], 0.9),
            HullMesh("ball", np.asarray(sphere.vertices) + jitter, np.asarray(sphere.faces),
                     "icosphere"),
            make_box_hull("pontoon", [-3.0, -2.0, -1.0], [3.0, 2.0, 0.0], 0.5)]


def test_vertex_grid_holds_every_coordinate_exactly():
    ps = PanelSet.from_hulls(hulls())
    g = ps.grid
    on_grid = g.rows[:, 0] >= 0
    assert np.array_equal(on_grid, ps.vertex_body != 1)  # the boxes, not the sphere
    assert np.all(g.rows[~on_grid] == -1)
    for d in range(3):
        r = g.rows[on_grid, d]
        assert np.array_equal(g.values[r], ps.p_BV_B[on_grid, d])  # exact, not approximate
        assert np.all(g.row_axis[r] == d)
        assert np.array_equal(g.row_body[r], ps.vertex_body[on_grid])
    # a few dozen values stand for the hundreds of vertices of each box
    for b in (0, 2):
        assert np.sum(g.row_body == b) < 0.25 * np.sum(ps.vertex_body == b)


@pytest.mark.parametrize("depth", [math.inf, 8.0])
def test_hull_surface_equals_the_direct_evaluation(depth, rng):
    """A directional sea (40 components, 5 directions within ±60°) at random poses and
    times: ζ and its rates within 2e-12 of their own scale, the pressure correction and the
    velocity within 1e-11. The two evaluations form the phase θ_j = k_j·p + φ_j − ω_j t in
    different orders (one sine and cosine of θ against products of per-axis factors), so
    each factor differs by the rounding of θ, ~|θ| 2⁻⁵² (1.3e-13 at the |θ| ≈ 600 rad of
    t = 480 s), summed over the components: ≲ √m of that relative to ζ's scale, 8e-13. The
    depth profiles e^{k z'} then amplify that difference in ζ (through z') as
    `_exp_neg`'s 12 squarings do, by up to 4096× relative (its docstring): hence the
    looser bound on the two quantities they enter. Observed over 60 seeds: 3.7e-13 and
    2.2e-12. A wrong row, axis or hull order gives differences of order 1 (0.13–1.5 of the
    scale, measured). The jittered sphere's vertices, computed directly by both, agree
    exactly."""
    m = 40
    omega = rng.uniform(0.4, 1.6, m)
    field = WaveField(rng.uniform(0.01, 0.2, m), omega, rng.uniform(0, 2 * math.pi, m),
                      np.radians(np.repeat([-60.0, -30.0, 0.0, 30.0, 60.0], m // 5)),
                      depth=depth, rho=RHO, g=G)
    ps = PanelSet.from_hulls(hulls())
    sphere = ps.vertex_body == 1
    for t in (0.0, 7.3, 480.0):
        R = Rotation.from_euler("xyz", rng.uniform(-35, 35, (3, 3)), degrees=True).as_matrix()
        p = np.column_stack([rng.uniform(-40, 60, 3), rng.uniform(-5, 5, 3),
                             rng.uniform(-1.5, 0.5, 3)])
        p_WV = place(ps, R, p)[0]
        direct = field.surface(p_WV, t)
        tabled = field.hull_surface(p_WV, ps.grid, R, p, t)
        assert np.any(p_WV[:, 2] < direct.zeta) and np.any(p_WV[:, 2] > direct.zeta)
        for name, x, y in zip(direct._fields, direct, tabled, strict=True):
            scale = max(float(np.max(np.abs(x))), 1e-3)
            tol = 1e-11 if name in ("pressure_correction", "velocity") else 2e-12
            assert np.max(np.abs(y - x)) <= tol * scale, (name, t)
            assert np.array_equal(x[sphere], y[sphere]), name

