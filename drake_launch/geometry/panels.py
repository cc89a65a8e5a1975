"""Exact clipping of hull panels at the water surface and integration of linear pressure.

All hulls form one `PanelSet`, treated together in compiled (numba) loops; no per-panel
Python loop. Every vector is in the world frame W (CONVENTIONS.md) unless its name says
otherwise. A triangle with corner depths d_i is cut where the linear interpolant of d
vanishes (at most two wetted sub-triangles, the panel's winding). For a linear pressure p
over a sub-triangle with corners r_i and area vector S = ½ (r_1 − r_0) × (r_2 − r_0) = A n
(paper eq. 3, made exact):

    F = −S (p_0 + p_1 + p_2) / 3,
    M_O = −(1/12) [Σ p_i r_i + (Σ p_i)(Σ r_i)] × S,

so in still water a closed hull's sum is the exact buoyancy of the clipped volume and moment.
Theory: docs/panels.md.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import NamedTuple

import numpy as np
from numba import njit

from drake_launch.forces.kernels import cross, point_velocity, sub, vec
from drake_launch.geometry.hull import HullMesh


@dataclasses.dataclass(frozen=True)
class PanelSet:
    """The panels of several rigid hulls, concatenated (each hull in its own body frame).

    Attributes:
        p_BV_B: (nv, 3) vertices p_BoV_B, each in the frame B of its hull's body [m].
        vertex_body: (nv,) hull (0 .. nb-1) of each vertex.
        faces: (nf, 3) global vertex indices, outward winding.
        face_body: (nf,) hull of each face.
        S_B: (nf, 3) outward area vectors in the body frame [m²].
        n_B: (nf, 3) outward unit normals in the body frame.
        area: (nf,) panel areas [m²].
    """

    p_BV_B: np.ndarray
    vertex_body: np.ndarray
    faces: np.ndarray
    face_body: np.ndarray
    S_B: np.ndarray
    n_B: np.ndarray
    area: np.ndarray

    @property
    def num_hulls(self) -> int:
        return int(self.vertex_body.max()) + 1 if self.vertex_body.size else 0

    @functools.cached_property
    def grid(self) -> VertexGrid:
        """The distinct body-frame coordinates of the vertices (`VertexGrid`), built once."""
        return vertex_grid(self)

    @staticmethod
    def from_hulls(hulls: list[HullMesh]) -> PanelSet:
        V, vb, F, fb = [], [], [], []
        off = 0
        for k, h in enumerate(hulls):
            V.append(h.vertices_B)
            vb.append(np.full(len(h.vertices_B), k, np.int64))
            F.append(h.faces + off)
            fb.append(np.full(len(h.faces), k, np.int64))
            off += len(h.vertices_B)
        V = np.ascontiguousarray(np.concatenate(V), dtype=float)
        F = np.ascontiguousarray(np.concatenate(F), dtype=np.int64)
        T = V[F]
        S = 0.5 * np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
        A = np.sqrt((S * S).sum(axis=1))
        return PanelSet(V, np.concatenate(vb), F, np.concatenate(fb), S,
                        np.ascontiguousarray(S / A[:, None]), A)


class VertexGrid(NamedTuple):
    """The distinct body-frame coordinates of each hull's vertices, axis by axis: a box or
    a lofted hull has a few stations, waterlines and buttocks, so its few hundred vertices
    take a few dozen values per axis. A quantity that factorises over the axes (the wave
    phase factor e^{ik·p}, `waves.kernels.phase_tables`) is then computed once per value
    and combined per vertex.

    Attributes:
        values: (n_rows,) the distinct coordinates [m], hull by hull, axis by axis.
        row_body: (n_rows,) hull of each value; row_axis: (n_rows,) its axis (0, 1, 2 of B).
        rows: (nv, 3) each vertex's rows (its x, y, z value); −1 for the vertices of a hull
            with no fewer distinct values than vertices (no saving: computed directly).
    """

    values: np.ndarray
    row_body: np.ndarray
    row_axis: np.ndarray
    rows: np.ndarray


def vertex_grid(panel_set: PanelSet) -> VertexGrid:
    """The `VertexGrid` of ``panel_set``'s vertices (exact equality of coordinates)."""
    values, row_body, row_axis = [], [], []
    rows = np.full((len(panel_set.p_BV_B), 3), -1, np.int64)
    n_rows = 0
    for b in range(panel_set.num_hulls):
        idx = np.flatnonzero(panel_set.vertex_body == b)
        V = panel_set.p_BV_B[idx]
        axes = [np.unique(V[:, d], return_inverse=True) for d in range(3)]
        if sum(len(u) for u, _ in axes) >= len(idx):
            continue
        for d, (u, inv) in enumerate(axes):
            rows[idx, d] = n_rows + inv.ravel()
            values.append(u)
            row_body.append(np.full(len(u), b, np.int64))
            row_axis.append(np.full(len(u), d, np.int64))
            n_rows += len(u)
    def cat(x, dt):
        return np.ascontiguousarray(np.concatenate(x), dt) if x else np.zeros(0, dt)

    return VertexGrid(cat(values, float), cat(row_body, np.int64), cat(row_axis, np.int64),
                      rows)


@njit(cache=True)
def _place_kernel(p_BV_B, vertex_body, S_B, n_B, face_body, R_WB, p_WBo):
    """Vertices p_WV, area vectors and normals of every hull in W for body poses
    R_WB (nb, 3, 3), p_WBo (nb, 3)."""
    R, p = R_WB, p_WBo
    nv = p_BV_B.shape[0]
    nf = S_B.shape[0]
    p_WV = np.empty((nv, 3))
    S_W = np.empty((nf, 3))
    n_W = np.empty((nf, 3))
    for i in range(nv):
        b = vertex_body[i]
        for j in range(3):
            p_WV[i, j] = (R[b, j, 0] * p_BV_B[i, 0] + R[b, j, 1] * p_BV_B[i, 1]
                          + R[b, j, 2] * p_BV_B[i, 2] + p[b, j])
    for f in range(nf):
        b = face_body[f]
        for j in range(3):
            S_W[f, j] = R[b, j, 0] * S_B[f, 0] + R[b, j, 1] * S_B[f, 1] + R[b, j, 2] * S_B[f, 2]
            n_W[f, j] = R[b, j, 0] * n_B[f, 0] + R[b, j, 1] * n_B[f, 1] + R[b, j, 2] * n_B[f, 2]
    return p_WV, S_W, n_W


def place(panels: PanelSet, R_WB: np.ndarray, p_WBo: np.ndarray):
    """(p_WV, S_W, n_W): vertices, area vectors and unit normals of all hulls in W for the
    poses R_WB (nb, 3, 3), p_WBo (nb, 3) of their bodies."""
    return _place_kernel(panels.p_BV_B, panels.vertex_body, panels.S_B, panels.n_B,
                         panels.face_body, R_WB, p_WBo)


@dataclasses.dataclass
class WettedPanels:
    """Wetted parts of a set of panels, in W.

    The wetted surface is a flat list of sub-triangles (whole panels where all three
    corners are wet, one or two pieces of a panel cut by the surface), plus one row per
    wetted panel for the quantities that drag needs.

    Attributes:
        sub_vertices: (s, 3, 3) sub-triangle corners [m].
        sub_depths: (s, 3) depth below the surface at those corners [m] (≥ 0; 0 on a cut).
        sub_area_vectors: (s, 3) outward area vectors S = A n [m²].
        sub_panel: (s,) row in the per-panel arrays below of each sub-triangle's panel.
        panel_index: (m,) original (PanelSet) index of each wetted panel.
        wetted_area: (m,) wetted area of each wetted panel [m²].
        wetted_centroid: (m, 3) centroid of each panel's wetted part [m].
        unit_normal: (m, 3) outward unit normal of each wetted panel.
        sub_extra: (s, 3) a vertex field carried to the sub-triangle corners (0 on a cut):
            in waves the pressure correction p_dyn − ρ g ζ, which vanishes on the surface.
    """

    sub_vertices: np.ndarray
    sub_depths: np.ndarray
    sub_area_vectors: np.ndarray
    sub_panel: np.ndarray
    panel_index: np.ndarray
    wetted_area: np.ndarray
    wetted_centroid: np.ndarray
    unit_normal: np.ndarray
    sub_extra: np.ndarray = None

    @property
    def total_wetted_area(self) -> float:
        return float(self.wetted_area.sum())

    @property
    def is_dry(self) -> bool:
        return self.panel_index.size == 0


@njit(cache=True)
def _cut_edge(pa, pb, da, db, out):
    """Point on segment a-b where the linear depth interpolant vanishes (da, db differ in sign)."""
    t = da / (da - db)
    for j in range(3):
        out[j] = pa[j] + t * (pb[j] - pa[j])


@njit(cache=True)
def place_vertices(p_BV_B, vertex_body, R_WB, p_WBo, p_WV):
    """p_WV[i] = R_WB[b] p_BV_B[i] + p_WBo[b] for every vertex (b its hull), in place:
    the vertex part of `place`, the same operations."""
    R, p = R_WB, p_WBo
    for i in range(p_BV_B.shape[0]):
        b = vertex_body[i]
        for j in range(3):
            p_WV[i, j] = (R[b, j, 0] * p_BV_B[i, 0] + R[b, j, 1] * p_BV_B[i, 1]
                          + R[b, j, 2] * p_BV_B[i, 2] + p[b, j])


class WetBuffers:
    """Preallocated outputs of `wet_hulls_into` for a panel set of nf faces (the wetted
    surface has at most 2 nf sub-triangles); the arrays a `WettedPanels` views."""

    def __init__(self, nf: int, nv: int, nb: int):
        self.sub = np.empty((2 * nf, 3, 3))
        self.subd = np.empty((2 * nf, 3))
        self.subS = np.empty((2 * nf, 3))
        self.subp = np.empty(2 * nf, np.int64)
        self.subx = np.empty((2 * nf, 3))
        self.subb = np.empty(2 * nf, np.int64)
        self.index = np.empty(nf, np.int64)
        self.wa = np.empty(nf)
        self.wc = np.empty((nf, 3))
        self.wn = np.empty((nf, 3))
        self.pb = np.empty(nf, np.int64)
        self.zeros_v = np.zeros(nv)


@njit(cache=True)
def wet_hulls_into(p_WV, depth_v, faces, face_body, S_B, n_B, R_WB, area, extra_v, p_WBo,
                   sub, subd, subS, subp, subx, subb, index, wa, wc, wn, pb, hull_area,
                   hull_centroid):
    """The wetted panels of all hulls (`wet_panels`, which calls it with one hull) and
    the hulls' wetted areas and centroids, in one pass, into preallocated arrays; returns (number of
    sub-triangles, number of wetted panels).

    A panel with three wet corners is kept whole; one with one wet corner gives its tip
    triangle; one with two gives the wetted quadrilateral as two triangles (corner 0 rolled
    to the odd one out, which keeps the outward winding), cut where the linear depth
    interpolant vanishes. A face's area vector and normal in W are R_WB of its hull times
    S_B, n_B, as `place` writes them, computed only for wetted faces. Also fills subb (the
    hull of each sub-triangle) and pb (of each wetted panel)."""
    nf = faces.shape[0]
    R = R_WB
    ns = 0
    nw = 0
    d = np.empty(3)
    q = np.empty((3, 3))
    e = np.empty(3)
    xv = np.empty(3)
    i01 = np.empty(3)
    i02 = np.empty(3)
    for f in range(nf):
        nwet = 0
        for c in range(3):
            d[c] = depth_v[faces[f, c]]
            if d[c] > 0.0:
                nwet += 1
        if nwet == 0:
            continue
        b = face_body[f]
        if nwet == 3:
            for c in range(3):
                for j in range(3):
                    sub[ns, c, j] = p_WV[faces[f, c], j]
                subd[ns, c] = d[c]
                subx[ns, c] = extra_v[faces[f, c]]
            for j in range(3):
                subS[ns, j] = (R[b, j, 0] * S_B[f, 0] + R[b, j, 1] * S_B[f, 1]
                               + R[b, j, 2] * S_B[f, 2])
                wc[nw, j] = (sub[ns, 0, j] + sub[ns, 1, j] + sub[ns, 2, j]) / 3.0
                wn[nw, j] = (R[b, j, 0] * n_B[f, 0] + R[b, j, 1] * n_B[f, 1]
                             + R[b, j, 2] * n_B[f, 2])
            subp[ns] = nw
            subb[ns] = b
            wa[nw] = area[f]
            index[nw] = f
            pb[nw] = b
            ns += 1
            nw += 1
            continue
        r = 0
        for c in range(3):
            if (d[c] > 0.0) == (nwet == 1):
                r = c
                break
        for c in range(3):
            cc = (r + c) % 3
            e[c] = d[cc]
            xv[c] = extra_v[faces[f, cc]]
            for j in range(3):
                q[c, j] = p_WV[faces[f, cc], j]
        _cut_edge(q[0], q[1], e[0], e[1], i01)
        _cut_edge(q[0], q[2], e[0], e[2], i02)
        s0 = ns
        if nwet == 1:
            for j in range(3):
                sub[ns, 0, j] = q[0, j]
                sub[ns, 1, j] = i01[j]
                sub[ns, 2, j] = i02[j]
            subd[ns, 0] = e[0]
            subd[ns, 1] = 0.0
            subd[ns, 2] = 0.0
            subx[ns, 0] = xv[0]
            subx[ns, 1] = 0.0
            subx[ns, 2] = 0.0
            ns += 1
        else:
            for j in range(3):
                sub[ns, 0, j] = i01[j]
                sub[ns, 1, j] = q[1, j]
                sub[ns, 2, j] = q[2, j]
                sub[ns + 1, 0, j] = i01[j]
                sub[ns + 1, 1, j] = q[2, j]
                sub[ns + 1, 2, j] = i02[j]
            subd[ns, 0] = 0.0
            subd[ns, 1] = e[1]
            subd[ns, 2] = e[2]
            subd[ns + 1, 0] = 0.0
            subd[ns + 1, 1] = e[2]
            subd[ns + 1, 2] = 0.0
            subx[ns, 0] = 0.0
            subx[ns, 1] = xv[1]
            subx[ns, 2] = xv[2]
            subx[ns + 1, 0] = 0.0
            subx[ns + 1, 1] = xv[2]
            subx[ns + 1, 2] = 0.0
            ns += 2
        atot = 0.0
        for j in range(3):
            wc[nw, j] = 0.0
        for k in range(s0, ns):
            ax = sub[k, 1, 0] - sub[k, 0, 0]
            ay = sub[k, 1, 1] - sub[k, 0, 1]
            az = sub[k, 1, 2] - sub[k, 0, 2]
            bx = sub[k, 2, 0] - sub[k, 0, 0]
            by = sub[k, 2, 1] - sub[k, 0, 1]
            bz = sub[k, 2, 2] - sub[k, 0, 2]
            sx = 0.5 * (ay * bz - az * by)
            sy = 0.5 * (az * bx - ax * bz)
            sz = 0.5 * (ax * by - ay * bx)
            subS[k, 0] = sx
            subS[k, 1] = sy
            subS[k, 2] = sz
            subp[k] = nw
            subb[k] = b
            a = np.sqrt(sx * sx + sy * sy + sz * sz)
            atot += a
            for j in range(3):
                wc[nw, j] += a * (sub[k, 0, j] + sub[k, 1, j] + sub[k, 2, j]) / 3.0
        if atot > 0.0:
            for j in range(3):
                wc[nw, j] /= atot
        else:
            for j in range(3):
                wc[nw, j] = q[0, j]
        for j in range(3):
            wn[nw, j] = (R[b, j, 0] * n_B[f, 0] + R[b, j, 1] * n_B[f, 1]
                         + R[b, j, 2] * n_B[f, 2])
        wa[nw] = atot
        index[nw] = f
        pb[nw] = b
        nw += 1
    # Each hull's wetted area and the centroid of it (its body origin while dry).
    nb = p_WBo.shape[0]
    for h in range(nb):
        hull_area[h] = 0.0
        for j in range(3):
            hull_centroid[h, j] = 0.0
    for k in range(nw):
        h = pb[k]
        hull_area[h] += wa[k]
        for j in range(3):
            hull_centroid[h, j] += wa[k] * wc[k, j]
    for h in range(nb):
        if hull_area[h] > 0.0:
            for j in range(3):
                hull_centroid[h, j] /= hull_area[h]
        else:
            for j in range(3):
                hull_centroid[h, j] = p_WBo[h, j]
    return ns, nw


def wet_panels(
    p_WV: np.ndarray,
    faces: np.ndarray,
    vertex_depth: np.ndarray,
    S_W: np.ndarray,
    n_W: np.ndarray,
    area: np.ndarray,
    vertex_extra: np.ndarray | None = None,
) -> WettedPanels:
    """The wetted surface of panels whose vertices are at p_WV with depths vertex_depth.

    A panel with three wet corners is kept whole; one with one wet corner gives its tip
    triangle; one with two gives the wetted quadrilateral as two triangles; the cut points
    are where the linear interpolant of the depth vanishes on the panel's edges.

    Args:
        p_WV: (nv, 3) vertex positions in W [m].
        faces: (nf, 3) vertex indices (outward winding).
        vertex_depth: (nv,) depth of each vertex below the local water surface [m]
            (positive wet).
        S_W: (nf, 3) outward area vectors of the whole panels in W [m²].
        n_W: (nf, 3) outward unit normals in W.
        area: (nf,) panel areas [m²].
        vertex_extra: (nv,) a field carried to the corners (`WettedPanels.sub_extra`).
    """
    c = np.ascontiguousarray
    if vertex_extra is None:
        vertex_extra = np.zeros(len(vertex_depth))
    nf = len(faces)
    B = WetBuffers(nf, len(vertex_depth), 1)
    # One hull in W: its rotation the identity, so S_W and n_W pass through unchanged.
    ns, nw = wet_hulls_into(
        c(p_WV, dtype=float), c(vertex_depth, dtype=float), c(faces, dtype=np.int64),
        np.zeros(nf, np.int64), c(S_W, dtype=float), c(n_W, dtype=float), _IDENTITY,
        c(area, dtype=float), c(vertex_extra, dtype=float), np.zeros((1, 3)), B.sub, B.subd,
        B.subS, B.subp, B.subx, B.subb, B.index, B.wa, B.wc, B.wn, B.pb, np.empty(1),
        np.empty((1, 3)))
    return WettedPanels(sub_vertices=B.sub[:ns], sub_depths=B.subd[:ns],
                        sub_area_vectors=B.subS[:ns], sub_panel=B.subp[:ns],
                        panel_index=B.index[:nw], wetted_area=B.wa[:nw],
                        wetted_centroid=B.wc[:nw], unit_normal=B.wn[:nw],
                        sub_extra=B.subx[:ns])


_IDENTITY = np.eye(3)[None]


def clip_triangles(triangles_W: np.ndarray, depths: np.ndarray) -> WettedPanels:
    """Clip free triangles (no shared vertices) at the water surface; see `wet_panels`.

    Args:
        triangles_W: (n, 3, 3) panel corners in W [m], outward (counter-clockwise) winding.
        depths: (n, 3) depth of each corner below the local water surface [m].
    """
    n = triangles_W.shape[0]
    S = 0.5 * np.cross(triangles_W[:, 1] - triangles_W[:, 0],
                       triangles_W[:, 2] - triangles_W[:, 0])
    A = np.sqrt((S * S).sum(axis=1))
    faces = np.arange(3 * n).reshape(n, 3)
    return wet_panels(triangles_W.reshape(-1, 3), faces, depths.reshape(-1), S,
                      S / A[:, None], A)


@njit(cache=True)
def _pressure_kernel(sub, S, p, sub_body, origins):
    """Per-body wrench [moment about the body origin; force] of linear panel pressure."""
    wrench = np.zeros((origins.shape[0], 6))
    for k in range(sub.shape[0]):
        b = sub_body[k]
        ps = p[k, 0] + p[k, 1] + p[k, 2]
        # first = sum_i p_i r_i + (sum_i p_i)(sum_i r_i), r relative to the body origin
        fx = 0.0
        fy = 0.0
        fz = 0.0
        for c in range(3):
            fx += (p[k, c] + ps) * (sub[k, c, 0] - origins[b, 0])
            fy += (p[k, c] + ps) * (sub[k, c, 1] - origins[b, 1])
            fz += (p[k, c] + ps) * (sub[k, c, 2] - origins[b, 2])
        Sk = vec(S, k)
        m = cross((fx, fy, fz), Sk)  # M_Bo = −(1/12) [Σ p_i r_i + (Σ p_i)(Σ r_i)] × S
        wrench[b, 0] -= m[0] / 12.0
        wrench[b, 1] -= m[1] / 12.0
        wrench[b, 2] -= m[2] / 12.0
        wrench[b, 3] -= Sk[0] * ps / 3.0  # F = −S (p_0 + p_1 + p_2)/3
        wrench[b, 4] -= Sk[1] * ps / 3.0
        wrench[b, 5] -= Sk[2] * ps / 3.0
    return wrench


def pressure_wrenches(sub_vertices, sub_area_vectors, sub_pressures, sub_body, origins):
    """(nb, 6) [m_Bo; f] of a pressure linear over each sub-triangle, per body.

    Args:
        sub_vertices: (s, 3, 3) corners r_i in W [m].
        sub_area_vectors: (s, 3) outward area vectors S = A n [m²].
        sub_pressures: (s, 3) gauge pressure at the corners [Pa].
        sub_body: (s,) body (row of origins) of each sub-triangle.
        origins: (nb, 3) points about which the moments are taken [m].
    """
    c = np.ascontiguousarray
    return _pressure_kernel(c(sub_vertices, dtype=float), c(sub_area_vectors, dtype=float),
                            c(sub_pressures, dtype=float), c(sub_body, dtype=np.int64),
                            c(origins, dtype=float).reshape(-1, 3))


def integrate_linear_pressure(
    sub_vertices: np.ndarray,
    sub_area_vectors: np.ndarray,
    sub_pressures: np.ndarray,
    p_WO: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment about p_WO of a pressure linear over each sub-triangle (one body).

    Returns:
        (f_W, m_O_W): total force [N] and moment about O [N m], both in W (module
        docstring for the formulas).
    """
    w = pressure_wrenches(sub_vertices, sub_area_vectors, sub_pressures,
                          np.zeros(len(sub_vertices), np.int64), p_WO)
    return w[0, 3:], w[0, :3]


@njit(cache=True)
def per_body_sum(values, body, nb):
    """(nb,) sums of values (n,) grouped by body (n,)."""
    out = np.zeros(nb)
    for i in range(values.shape[0]):
        out[body[i]] += values[i]
    return out


@njit(cache=True, inline="always")
def _triangle_wetted_area(a, b, c, d0, d1, d2):
    """Wetted area of the triangle (a, b, c) with depths (d0, d1, d2) at its corners, the
    depth affine across it (the area of its `wet_panels` sub-triangles)."""
    nwet = (d0 > 0.0) + (d1 > 0.0) + (d2 > 0.0)
    if nwet == 0:
        return 0.0
    s = cross(sub(b, a), sub(c, a))
    full = 0.5 * np.sqrt(s[0] ** 2 + s[1] ** 2 + s[2] ** 2)
    if nwet == 3:
        return full
    # The cut is affine along each edge: the tip triangle at the odd corner has the area
    # full · t1 · t2, t the edge fractions from that corner to the cut points.
    if nwet == 1:
        if d0 > 0.0:
            e, ea, eb = d0, d1, d2
        elif d1 > 0.0:
            e, ea, eb = d1, d2, d0
        else:
            e, ea, eb = d2, d0, d1
        return full * (e / (e - ea)) * (e / (e - eb))
    if d0 <= 0.0:
        e, ea, eb = d0, d1, d2
    elif d1 <= 0.0:
        e, ea, eb = d1, d2, d0
    else:
        e, ea, eb = d2, d0, d1
    return full * (1.0 - (e / (e - ea)) * (e / (e - eb)))


@njit(cache=True)
def face_wetted_areas(p_WV, depth_v, faces):
    """(nf,) wetted area of each face: the area of `wet_panels`, without building the
    sub-triangles."""
    out = np.zeros(faces.shape[0])
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        out[f] = _triangle_wetted_area(vec(p_WV, i0), vec(p_WV, i1), vec(p_WV, i2),
                                       depth_v[i0], depth_v[i1], depth_v[i2])
    return out


@njit(cache=True, inline="always")
def _face_cut_point(p_WV, depth_v, faces, f, out, row):
    """`face_cut_points` of face f into out[row]: the midpoint of its cut by the surface,
    or its centroid where the surface does not cross it."""
    i = (faces[f, 0], faces[f, 1], faces[f, 2])
    d = (depth_v[i[0]], depth_v[i[1]], depth_v[i[2]])
    nwet = (d[0] > 0.0) + (d[1] > 0.0) + (d[2] > 0.0)
    if nwet == 0 or nwet == 3:
        for j in range(3):
            out[row, j] = (p_WV[i[0], j] + p_WV[i[1], j] + p_WV[i[2], j]) / 3.0
        return
    # Corner c is the odd one out (the only wet corner, or the only dry one); the cut runs
    # between its two edges.
    c = 0
    for k in range(3):
        if (d[k] > 0.0) == (nwet == 1):
            c = k
    a, b = (c + 1) % 3, (c + 2) % 3
    ta = d[c] / (d[c] - d[a])
    tb = d[c] / (d[c] - d[b])
    for j in range(3):
        pc = p_WV[i[c], j]
        out[row, j] = pc + 0.5 * (ta * (p_WV[i[a], j] - pc) + tb * (p_WV[i[b], j] - pc))


@njit(cache=True)
def face_cut_points(p_WV, depth_v, faces):
    """(nf, 3) where each face's wetted part grows or shrinks: the midpoint of its cut by
    the surface (the segment between the two edge points where the depth interpolant
    vanishes) when the surface crosses it, else its centroid [m]."""
    out = np.empty((faces.shape[0], 3))
    for f in range(faces.shape[0]):
        _face_cut_point(p_WV, depth_v, faces, f, out, f)
    return out


class AreaRates(NamedTuple):
    """How the wetted area of each hull changes along the current motion.

    Attributes:
        net: (nb,) dS_wet/dt [m²/s].
        growth: (nb,) Σ max(dS_f/dt, 0) over the hull's faces: the area being newly
            wetted, not cancelled by faces drying elsewhere [m²/s].
        growth_point: (nb, 3) the growth-weighted mean of the faces' cut points
            (`face_cut_points`) in W [m]: where the wetted area grows (the hull's wetted
            centroid where nothing grows).
    """

    net: np.ndarray
    growth: np.ndarray
    growth_point: np.ndarray


@njit(cache=True, inline="always")
def _moved(p, v_WV, i, sh):
    """p_i + sh v_i as a 3-tuple."""
    return (p[i, 0] + sh * v_WV[i, 0], p[i, 1] + sh * v_WV[i, 1], p[i, 2] + sh * v_WV[i, 2])


@njit(cache=True)
def face_area_rates(p_WV, vertex_body, faces, p_WBo, w_WB, v_WBo, depth, zt, zx, zy, h):
    """(nf,) dS_f/dt of each face: the central difference of its wetted area with every
    vertex moved by ±h along its rigid-body velocity v_i = v_Bo + ω_B × (p_WV_i − p_WBo) and
    its depth changed by ±h ḋ_i, ḋ_i = ∂ζ/∂t + (∂ζ/∂x) v_ix + (∂ζ/∂y) v_iy − v_iz (zeros for
    ζ's rates in still water).

    A face dry at both ends of the difference has none; one wholly wet at both has the
    rate of a rigidly moved triangle's area, exactly zero (the area of (I ± h[ω]×) e1 ×
    (I ± h[ω]×) e2 is even in h), and is not evaluated either: only faces the surface
    crosses cost two areas."""
    nv = p_WV.shape[0]
    out = np.zeros(faces.shape[0])
    v_WV = np.empty((nv, 3))
    ddot = np.empty(nv)
    for i in range(nv):
        b = vertex_body[i]
        vx, vy, vz = point_velocity(v_WBo[b], w_WB[b], sub(p_WV[i], p_WBo[b]))
        v_WV[i, 0], v_WV[i, 1], v_WV[i, 2] = vx, vy, vz
        ddot[i] = zt[i] + zx[i] * vx + zy[i] * vy - vz
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        # The corners' depths at +h and at −h.
        dp0, dp1, dp2 = (depth[i0] + h * ddot[i0], depth[i1] + h * ddot[i1],
                         depth[i2] + h * ddot[i2])
        dm0, dm1, dm2 = (depth[i0] - h * ddot[i0], depth[i1] - h * ddot[i1],
                         depth[i2] - h * ddot[i2])
        wet_p = (dp0 > 0.0) + (dp1 > 0.0) + (dp2 > 0.0)
        wet_m = (dm0 > 0.0) + (dm1 > 0.0) + (dm2 > 0.0)
        if wet_p == wet_m and (wet_p == 0 or wet_p == 3):
            continue
        a_p = _triangle_wetted_area(_moved(p_WV, v_WV, i0, h), _moved(p_WV, v_WV, i1, h),
                                    _moved(p_WV, v_WV, i2, h), dp0, dp1, dp2)
        a_m = _triangle_wetted_area(_moved(p_WV, v_WV, i0, -h), _moved(p_WV, v_WV, i1, -h),
                                    _moved(p_WV, v_WV, i2, -h), dm0, dm1, dm2)
        out[f] = (a_p - a_m) / (2.0 * h)
    return out


@njit(cache=True)
def _hull_rates(rates, points, face_body, wet_centroid, nb):
    net = np.zeros(nb)
    growth = np.zeros(nb)
    moment = np.zeros((nb, 3))
    for f in range(rates.shape[0]):
        b = face_body[f]
        net[b] += rates[f]
        if rates[f] > 0.0:
            growth[b] += rates[f]
            for j in range(3):
                moment[b, j] += rates[f] * points[f, j]
    for b in range(nb):
        for j in range(3):
            moment[b, j] = moment[b, j] / growth[b] if growth[b] > 0.0 else wet_centroid[b, j]
    return net, growth, moment



@njit(cache=True)
def wetted_area_rates_sparse(p_WV, vertex_body, faces, face_body, p_WBo, w_WB, v_WBo, depth,
                             zt, zx, zy, h, wet_centroid):
    """`wetted_area_rates` with the cut point computed only for the faces whose area grows
    (the only ones `_hull_rates` reads): the same numbers, a fraction of the work."""
    rates = face_area_rates(p_WV, vertex_body, faces, p_WBo, w_WB, v_WBo, depth, zt, zx, zy,
                            h)
    points = np.empty((faces.shape[0], 3))
    for f in range(faces.shape[0]):
        if rates[f] > 0.0:
            _face_cut_point(p_WV, depth, faces, f, points, f)
    return _hull_rates(rates, points, face_body, wet_centroid, p_WBo.shape[0])


def wetted_area_rates(p_WV, vertex_body, faces, face_body, p_WBo, w_WB, v_WBo, depth, zt, zx,
                      zy, h, wet_centroid) -> AreaRates:
    """`AreaRates` of every hull (see there and `face_area_rates`); ``wet_centroid`` (nb, 3)
    stands for the growth point of a hull where nothing grows. One compiled call."""
    return AreaRates(*wetted_area_rates_sparse(p_WV, vertex_body, faces, face_body, p_WBo,
                                                w_WB, v_WBo, depth, zt, zx, zy, h,
                                                wet_centroid))


def hull_wetted_areas(p_WV, depth_v, faces, face_body, nb) -> np.ndarray:
    """(nb,) wetted area of each hull (`face_wetted_areas` summed per hull)."""
    return per_body_sum(face_wetted_areas(p_WV, depth_v, faces), face_body, nb)


@njit(cache=True)
def interpolate_on_panels(p_WV, faces, values, panel_index, points):
    """(m, d) linear (barycentric) interpolation of a vertex field values (nv, d) at points
    (m, 3) lying on the panels panel_index (m,)."""
    m = panel_index.shape[0]
    d = values.shape[1]
    out = np.zeros((m, d))
    for r in range(m):
        f = panel_index[r]
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        e1x, e1y, e1z = sub(p_WV[i1], p_WV[i0])
        e2x, e2y, e2z = sub(p_WV[i2], p_WV[i0])
        qx = points[r, 0] - p_WV[i0, 0]
        qy = points[r, 1] - p_WV[i0, 1]
        qz = points[r, 2] - p_WV[i0, 2]
        d11 = e1x * e1x + e1y * e1y + e1z * e1z
        d12 = e1x * e2x + e1y * e2y + e1z * e2z
        d22 = e2x * e2x + e2y * e2y + e2z * e2z
        q1 = qx * e1x + qy * e1y + qz * e1z
        q2 = qx * e2x + qy * e2y + qz * e2z
        den = d11 * d22 - d12 * d12
        if den <= 0.0:
            l1 = l2 = 1.0 / 3.0
        else:
            l1 = (d22 * q1 - d12 * q2) / den
            l2 = (d11 * q2 - d12 * q1) / den
        l0 = 1.0 - l1 - l2
        for c in range(d):
            out[r, c] = l0 * values[i0, c] + l1 * values[i1, c] + l2 * values[i2, c]
    return out


def immersed_volume(hull: HullMesh, X_WB: np.ndarray) -> float:
    """Volume [m³] of ``hull`` at pose X_WB (4×4) below the plane z_W = 0.

    The divergence theorem over the clipped panels: V = −∫ z n_z dA over the wetted part
    (the cut at z = 0 adds nothing), i.e. the vertical force of a unit pressure gradient,
    p = d, integrated exactly by `integrate_linear_pressure`.
    """
    p_WV = hull.vertices_B @ X_WB[:3, :3].T + X_WB[:3, 3]
    tri = p_WV[hull.faces]
    wp = clip_triangles(tri, -tri[..., 2])
    if wp.is_dry:
        return 0.0
    f, _ = integrate_linear_pressure(wp.sub_vertices, wp.sub_area_vectors, wp.sub_depths,
                                     np.zeros(3))
    return float(f[2])
