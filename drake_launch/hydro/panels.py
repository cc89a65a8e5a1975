"""Exact clipping of hull panels at the water surface and integration of linear pressure.

Pure numpy functions, vectorised over all panels (no per-panel Python loop). Every vector
is in the world frame W (CONVENTIONS.md) unless its name says otherwise.

Clipping (paper, "Hydrostatic and hydrodynamic forces": "the submerged part and the centre
of the panel were to be calculated"): a triangle whose corners have depths d_i below the
water surface is cut where the linear interpolant of d vanishes. The wetted part is a
triangle (one corner wet) or a quadrilateral (two corners wet), returned as at most two
sub-triangles per panel with the panel's outward winding.

Integration (paper eq. 3, made exact): for a linear pressure p over a sub-triangle with
corners r_i, area vector S = ½ (r_1 − r_0) × (r_2 − r_0) = A n,

    F = −∫ p n dA = −S (p_0 + p_1 + p_2) / 3,
    ∫ p r dA     = (A / 12) [Σ p_i r_i + (Σ p_i)(Σ r_i)],
    M_O = ∫ r × (−p n) dA = −(1/12) [Σ p_i r_i + (Σ p_i)(Σ r_i)] × S.

The second line is the exact second-order (linear × linear) triangle rule. In still water
p = ρ g d is linear in position, so the sum over a closed hull equals the buoyancy of the
exactly clipped volume and its moment (divergence theorem), at any heel and trim and for a
mesh of any fineness. The centroid rule of eq. (3) alone gets the force right but not the
moment on a partly wetted or coarse panel.
"""

from __future__ import annotations

import dataclasses

import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b over the last axis (3); about twice as fast as np.cross on small arrays."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


@dataclasses.dataclass
class WettedPanels:
    """Wetted parts of the panels of one hull, in W.

    The wetted surface is a flat list of sub-triangles (whole panels where all three
    corners are wet, one or two pieces of a panel cut by the surface), plus one row per
    wetted panel for the quantities that drag needs.

    Attributes:
        sub_vertices: (s, 3, 3) sub-triangle corners [m].
        sub_depths: (s, 3) depth below the surface at those corners [m] (≥ 0; 0 on a cut).
        sub_area_vectors: (s, 3) outward area vectors S = A n [m²].
        panel_index: (m,) original index of each wetted panel.
        wetted_area: (m,) wetted area of each wetted panel [m²].
        wetted_centroid: (m, 3) centroid of each panel's wetted part [m].
        unit_normal: (m, 3) outward unit normal of each wetted panel.
    """

    sub_vertices: np.ndarray
    sub_depths: np.ndarray
    sub_area_vectors: np.ndarray
    panel_index: np.ndarray
    wetted_area: np.ndarray
    wetted_centroid: np.ndarray
    unit_normal: np.ndarray

    @property
    def total_wetted_area(self) -> float:
        return float(self.wetted_area.sum())

    @property
    def is_dry(self) -> bool:
        return self.panel_index.size == 0

    @staticmethod
    def empty() -> "WettedPanels":
        z = np.zeros
        return WettedPanels(z((0, 3, 3)), z((0, 3)), z((0, 3)), z(0, dtype=np.int64), z(0),
                            z((0, 3)), z((0, 3)))


def cut_partial(P: np.ndarray, d: np.ndarray):
    """Clip triangles that have one or two wet corners.

    Args:
        P: (n, 3, 3) corners [m] (outward winding); d: (n, 3) corner depths, positive wet,
            with 1 or 2 positive entries per row.

    Returns:
        (sub (n, 2, 3, 3), sub_depths (n, 2, 3)): a tip triangle and a degenerate one
        (one wet corner) or the two halves of the wetted quadrilateral (two wet corners),
        each with the panel's winding.
    """
    w = d > 0.0
    k = w.sum(axis=1)
    # Roll so that corner 0 is the odd one out: the wet corner (k = 1), the dry one (k = 2).
    # Cyclic rolling keeps the outward winding.
    r = np.where(k == 1, np.argmax(w, axis=1), np.argmax(~w, axis=1))
    idx = (r[:, None] + np.arange(3)) % 3
    Q = np.take_along_axis(P, idx[:, :, None], axis=1)
    e = np.take_along_axis(d, idx, axis=1)
    q0, q1, q2 = Q[:, 0], Q[:, 1], Q[:, 2]
    e0, e1, e2 = e[:, 0], e[:, 1], e[:, 2]
    # Where the depth interpolant vanishes on edges 0-1 and 0-2 (corners differ in sign).
    I01 = q0 + (e0 / (e0 - e1))[:, None] * (q1 - q0)
    I02 = q0 + (e0 / (e0 - e2))[:, None] * (q2 - q0)
    one = (k == 1)[:, None]
    zero = np.zeros_like(e0)
    # k = 1: (q0, I01, I02) and a degenerate triangle; k = 2: (I01, q1, q2), (I01, q2, I02).
    a = np.where(one, q0, I01)
    b = np.where(one, I01, q1)
    c = np.where(one, I02, q2)
    sub1 = np.stack([a, b, c], axis=1)
    sub2 = np.stack([I01, np.where(one, I01, q2), np.where(one, I01, I02)], axis=1)
    d1 = np.stack([np.where(one[:, 0], e0, 0.0), np.where(one[:, 0], 0.0, e1),
                   np.where(one[:, 0], 0.0, e2)], axis=1)
    d2 = np.stack([zero, np.where(one[:, 0], 0.0, e2), zero], axis=1)
    return np.stack([sub1, sub2], axis=1), np.stack([d1, d2], axis=1)


def wet_panels(
    V_W: np.ndarray,
    faces: np.ndarray,
    vertex_depth: np.ndarray,
    S_W: np.ndarray,
    n_W: np.ndarray,
    area: np.ndarray,
) -> WettedPanels:
    """The wetted surface of a hull whose vertices are at V_W with depths vertex_depth.

    Args:
        V_W: (nv, 3) vertex positions in W [m].
        faces: (nf, 3) vertex indices (outward winding).
        vertex_depth: (nv,) depth of each vertex below the local water surface [m]
            (positive wet); the surface is where its linear interpolant vanishes.
        S_W: (nf, 3) outward area vectors of the whole panels in W [m²].
        n_W: (nf, 3) outward unit normals in W.
        area: (nf,) panel areas [m²].
    """
    d = vertex_depth[faces]
    wet = d > 0.0
    k = wet.sum(axis=1)
    full = np.flatnonzero(k == 3)
    part = np.flatnonzero((k > 0) & (k < 3))
    if full.size == 0 and part.size == 0:
        return WettedPanels.empty()
    P_full = V_W[faces[full]]
    if part.size:
        sub, sub_d = cut_partial(V_W[faces[part]], d[part])
        S_sub = 0.5 * cross(sub[:, :, 1] - sub[:, :, 0], sub[:, :, 2] - sub[:, :, 0])
        A_sub = np.sqrt((S_sub * S_sub).sum(axis=2))
        A_part = A_sub.sum(axis=1)
        c_part = (A_sub[:, :, None] * sub.mean(axis=2)).sum(axis=1) / np.where(
            A_part > 0, A_part, 1.0)[:, None]
        sub_vertices = np.concatenate([P_full, sub.reshape(-1, 3, 3)])
        sub_depths = np.concatenate([d[full], sub_d.reshape(-1, 3)])
        sub_S = np.concatenate([S_W[full], S_sub.reshape(-1, 3)])
        index = np.concatenate([full, part])
        wa = np.concatenate([area[full], A_part])
        wc = np.concatenate([P_full.mean(axis=1), c_part])
    else:
        sub_vertices, sub_depths, sub_S = P_full, d[full], S_W[full]
        index, wa, wc = full, area[full], P_full.mean(axis=1)
    return WettedPanels(sub_vertices, sub_depths, sub_S, index, wa, wc, n_W[index])


def clip_triangles(triangles_W: np.ndarray, depths: np.ndarray) -> WettedPanels:
    """Clip free triangles (no shared vertices) at the water surface; see `wet_panels`.

    Args:
        triangles_W: (n, 3, 3) panel corners in W [m], outward (counter-clockwise) winding.
        depths: (n, 3) depth of each corner below the local water surface [m].
    """
    n = triangles_W.shape[0]
    S = 0.5 * cross(triangles_W[:, 1] - triangles_W[:, 0], triangles_W[:, 2] - triangles_W[:, 0])
    A = np.sqrt((S * S).sum(axis=1))
    faces = np.arange(3 * n).reshape(n, 3)
    return wet_panels(triangles_W.reshape(-1, 3), faces, depths.reshape(-1), S,
                      S / A[:, None], A)


def integrate_linear_pressure(
    sub_vertices: np.ndarray,
    sub_area_vectors: np.ndarray,
    sub_pressures: np.ndarray,
    p_WO: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment of a pressure field linear over each sub-triangle.

    Args:
        sub_vertices: (s, 3, 3) corners r_i in W [m].
        sub_area_vectors: (s, 3) outward area vectors S = A n [m²].
        sub_pressures: (s, 3) gauge pressure at the corners [Pa].
        p_WO: (3,) point O about which the moment is taken [m].

    Returns:
        (f_W, m_O_W): total force [N] and moment about O [N m], both in W (module
        docstring for the formulas).
    """
    r = sub_vertices - p_WO
    psum = sub_pressures.sum(axis=1)
    f = -(sub_pressures.sum(axis=1) @ sub_area_vectors) / 3.0
    first = np.einsum("sk,skj->sj", sub_pressures, r) + psum[:, None] * r.sum(axis=1)
    m = -cross(first, sub_area_vectors).sum(axis=0) / 12.0
    return f, m


def transform_points(R_WB: np.ndarray, p_WBo: np.ndarray, p_B: np.ndarray) -> np.ndarray:
    """p_W = R_WB p_B + p_WBo for points of any leading shape (..., 3)."""
    return p_B @ R_WB.T + p_WBo
