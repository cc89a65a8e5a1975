"""Added mass from strip theory with Lewis-form sections (paper: "The added masses of water
are calculated using the strip theory"; eqs. 11–13 use A11 … A66).

At a reference pose the immersed hull is cut by vertical planes normal to the horizontal
projection of the body's x axis; each section (beam B, draught T, area S) is replaced by
the Lewis form z = M (ζ + a1/ζ + a3/ζ³) with the same B, T and σ = S / (B T), whose 2-D
coefficients per unit length are, e.g. in heave,

    a33 = (ρπ/2) M² [(1 + a1)² + 3 a3²],

and the strips sum to the 6×6 matrix about the reference point P (x along the strips from
P: A33 = Σ a33 Δx, A35 = −Σ a33 x Δx, A55 = Σ a33 x² Δx, …). Surge (A11) applies the same
rule to strips along the other horizontal axis.
Theory: docs/strip_theory.md.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import trimesh

from drake_launch.geometry.hull import HullMesh


def lewis_coefficients(H0, sigma):
    """(a1, a3) of the Lewis form with half-beam/draught H0 and area coefficient σ.

    σ is clipped to [0.45, 1.0]: outside it the Lewis map folds over itself (no univalent
    form has that area for such H0); real sections rarely leave it.
    """
    H0 = np.asarray(H0, float)
    sigma = np.clip(np.asarray(sigma, float), 0.45, 1.0)
    r = (H0 - 1.0) / (H0 + 1.0)
    k = 4.0 * sigma / math.pi
    c1 = 3.0 + k + (1.0 - k) * r**2
    a3 = (-c1 + 3.0 + np.sqrt(np.maximum(9.0 - 2.0 * c1, 0.0))) / c1
    a1 = (1.0 + a3) * r
    return a1, a3


def section_coefficients(B, T, S, rho):
    """(a22, a33, a44) per unit length [kg/m, kg/m, kg m] of Lewis sections with waterline
    beam B, draught T and immersed area S (all (n,) arrays) [module docstring]."""
    B = np.asarray(B, float)
    T = np.asarray(T, float)
    ok = (B > 0) & (T > 0)
    Bs = np.where(ok, B, 1.0)
    Ts = np.where(ok, T, 1.0)
    a1, a3 = lewis_coefficients(Bs / (2 * Ts), np.where(ok, S / (Bs * Ts), 1.0))
    M = Bs / (2 * (1 + a1 + a3))
    a33 = 0.5 * rho * math.pi * M**2 * ((1 + a1) ** 2 + 3 * a3**2)
    a22 = 0.5 * rho * math.pi * M**2 * ((1 - a1) ** 2 + 3 * a3**2)
    a44 = rho * math.pi * M**4 * (a1**2 * (1 + a3) ** 2 + 2 * a3**2)
    z = np.zeros_like(a33)
    return np.where(ok, a22, z), np.where(ok, a33, z), np.where(ok, a44, z)


@dataclasses.dataclass(frozen=True)
class Sections:
    """Immersed sections of a hull along one horizontal axis (in W, water surface z = 0).

    x: (n,) station positions along the axis [m]; dx: strip width [m];
    beam, draught, area: (n,) waterline beam, draught, immersed area [m, m, m²];
    y_mid: (n,) lateral centre of the section's waterline [m].
    """

    x: np.ndarray
    dx: float
    beam: np.ndarray
    draught: np.ndarray
    area: np.ndarray
    y_mid: np.ndarray


def immersed_sections(mesh_W: trimesh.Trimesh, axis: np.ndarray, n: int) -> Sections:
    """Cut the part of ``mesh_W`` below z = 0 by n vertical planes normal to the
    horizontal unit vector ``axis`` (in W), at the centres of n equal strips.

    Each plane cuts the closed hull in segments (trimesh's mesh–plane intersection); each
    segment is oriented counter-clockwise about the section (its face's outward normal on
    its right), clipped to z ≤ 0, and the immersed area is Green's ∮ u dv over the pieces
    (the waterline closing the section adds nothing to ∮ u dv). No polygon is assembled,
    so a segment soup with round-off gaps is as good as a clean loop.
    """
    axis = np.array([axis[0], axis[1], 0.0], float)
    axis /= np.linalg.norm(axis)
    side = np.array([-axis[1], axis[0], 0.0])  # (side, z, axis) is right-handed
    proj = mesh_W.vertices @ axis
    lo, hi = proj.min(), proj.max()
    dx = (hi - lo) / n
    xs = lo + dx * (np.arange(n) + 0.5)
    B, T, S, Y = (np.zeros(n) for _ in range(4))
    normals = mesh_W.face_normals
    for i, x in enumerate(xs):
        segs, faces = trimesh.intersections.mesh_plane(
            mesh_W, axis, axis * x, return_faces=True)
        if len(segs) == 0:
            continue
        u = segs @ side  # (m, 2)
        v = segs[..., 2]
        # Orient: outward in-plane normal (dv, -du) along the face normal's projection.
        du, dv = u[:, 1] - u[:, 0], v[:, 1] - v[:, 0]
        nu, nv = normals[faces] @ side, normals[faces][:, 2]
        flip = (dv * nu - du * nv) < 0
        u[flip] = u[flip][:, ::-1]
        v[flip] = v[flip][:, ::-1]
        # Clip every segment to v <= 0.
        below = v <= 0.0
        both = below.all(axis=1)
        one = below.any(axis=1) & ~both
        t = np.divide(-v[:, 0], v[:, 1] - v[:, 0], out=np.zeros(len(v)),
                      where=v[:, 1] != v[:, 0])
        uc = u[:, 0] + t * (u[:, 1] - u[:, 0])
        u0 = np.where(one & ~below[:, 0], uc, u[:, 0])
        v0 = np.where(one & ~below[:, 0], 0.0, v[:, 0])
        u1 = np.where(one & ~below[:, 1], uc, u[:, 1])
        v1 = np.where(one & ~below[:, 1], 0.0, v[:, 1])
        keep = both | one
        if not keep.any():
            continue
        area = float(np.sum((0.5 * (u0 + u1) * (v1 - v0))[keep]))
        if area <= 0.0:
            continue
        uu = np.concatenate([u0[keep], u1[keep]])
        vv = np.concatenate([v0[keep], v1[keep]])
        S[i] = area
        T[i] = -vv.min()
        B[i] = uu.max() - uu.min()
        Y[i] = 0.5 * (uu.max() + uu.min())
    return Sections(xs, dx, B, T, S, Y)


def strip_added_mass(hull: HullMesh, X_WB: np.ndarray, p_BP: np.ndarray, rho: float,
                     n_strips: int = 40) -> np.ndarray:
    """6×6 added mass of ``hull`` at pose X_WB (4×4) about the point P of its body (p_BP in
    B), in body-frame components, ordered [rotation x, y, z; translation x, y, z] as Drake
    orders spatial vectors (ω before v).

    The water surface is z_W = 0. Strips run along the horizontal projection of the body's
    x axis (transverse sections), and along the other horizontal axis for surge. The
    result for the same inputs is computed once per process (a copy is returned).
    """
    V = np.ascontiguousarray(hull.vertices_B, float)
    F = np.ascontiguousarray(hull.faces, np.int64)
    X = np.ascontiguousarray(X_WB, float).reshape(4, 4)
    p = np.ascontiguousarray(p_BP, float).reshape(3)
    return _strip_added_mass_kept(V.tobytes(), V.shape, F.tobytes(), F.shape, X.tobytes(),
                                  p.tobytes(), float(rho), int(n_strips)).copy()


@functools.lru_cache(maxsize=64)
def _strip_added_mass_kept(V: bytes, V_shape: tuple, F: bytes, F_shape: tuple, X: bytes,
                           p: bytes, rho: float, n_strips: int) -> np.ndarray:
    """`_strip_added_mass` of inputs given as bytes, kept per process: a sweep's worker
    builds the same hulls at the same reference poses for launch after launch, and the
    2 × 40 mesh–plane cuts cost about 0.27 s per build."""
    return _strip_added_mass(np.frombuffer(V).reshape(V_shape),
                             np.frombuffer(F, np.int64).reshape(F_shape),
                             np.frombuffer(X).reshape(4, 4), np.frombuffer(p), rho, n_strips)


def _strip_added_mass(vertices_B: np.ndarray, faces: np.ndarray, X_WB: np.ndarray,
                      p_BP: np.ndarray, rho: float, n_strips: int) -> np.ndarray:
    """`strip_added_mass` of the hull with these vertices and faces, computed."""
    R = X_WB[:3, :3]
    mesh = trimesh.Trimesh(np.array(vertices_B, float), faces, process=False)
    mesh.apply_transform(X_WB)
    p_WP = R @ np.asarray(p_BP, float) + X_WB[:3, 3]
    ex = R[:, 0].copy()
    ex[2] = 0.0
    if np.linalg.norm(ex) < 1e-6:  # body x vertical: use its y axis for the strips
        ex = R[:, 1].copy()
        ex[2] = 0.0
    ex /= np.linalg.norm(ex)
    ey = np.array([-ex[1], ex[0], 0.0])
    A = np.zeros((6, 6))  # in the frame H = (ex, ey, z_W) at P, order [rx ry rz tx ty tz]
    sec = immersed_sections(mesh, ex, n_strips)
    if np.any(sec.area > 0):
        a22, a33, a44 = section_coefficients(sec.beam, sec.draught, sec.area, rho)
        x = sec.x - p_WP @ ex  # along the strips from P
        y = sec.y_mid - p_WP @ ey
        zs = -0.5 * sec.draught - p_WP[2]  # sway centre of pressure below P
        w = sec.dx
        # Velocity of strip k: heave w_P + ω_x y − ω_y x; sway v_P − ω_x z_s + ω_z x;
        # its kinetic energy ½ a (velocity)² summed gives the upper triangle below.
        A[5, 5] += np.sum(a33) * w
        A[0, 5] += np.sum(a33 * y) * w
        A[1, 5] += -np.sum(a33 * x) * w
        A[0, 0] += np.sum(a33 * y * y) * w
        A[0, 1] += -np.sum(a33 * x * y) * w
        A[1, 1] += np.sum(a33 * x * x) * w
        A[4, 4] += np.sum(a22) * w
        A[0, 4] += -np.sum(a22 * zs) * w
        A[2, 4] += np.sum(a22 * x) * w
        A[0, 0] += np.sum(a22 * zs * zs) * w
        A[0, 2] += -np.sum(a22 * zs * x) * w
        A[2, 2] += np.sum(a22 * x * x) * w
        # Roll of each section about its own waterline centre (a rotation about a parallel
        # axis through P adds the sway and heave terms above).
        A[0, 0] += np.sum(a44) * w
    # Surge: the same sections taken along ey, motion along ex.
    sur = immersed_sections(mesh, ey, n_strips)
    if np.any(sur.area > 0):
        a22s, _, _ = section_coefficients(sur.beam, sur.draught, sur.area, rho)
        A[3, 3] += np.sum(a22s) * sur.dx
    A = np.triu(A) + np.triu(A, 1).T
    # From H (ex, ey, z) axes to the body axes B.
    R_WH = np.column_stack([ex, ey, [0.0, 0.0, 1.0]])
    R_BH = R.T @ R_WH
    T6 = np.zeros((6, 6))
    T6[:3, :3] = R_BH
    T6[3:, 3:] = R_BH
    return T6 @ A @ T6.T
