"""Compiled geometry queries of hull meshes that numpy cannot do without (points x faces)
temporaries: the generalised winding number of points with respect to a closed mesh.

Written with numba because the inside test of a few thousand points against a hull of
thousands of faces is 10⁷ triangle terms: trimesh's ray-based `contains` took 30 s for
20,000 points against a 5,120-face sphere here, this kernel about 0.1 s for 4,000.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def winding_numbers(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """w(p) = (1/4π) Σ_t Ω_t(p) for points (n, 3) and triangles (m, 3, 3) of a closed mesh
    wound counter-clockwise seen from outside (one frame for both): 1 inside, 0 outside
    (on the surface either, by rounding). Ω_t is the solid angle of triangle t seen from
    p (Van Oosterom and Strackee 1983),
    tan(Ω/2) = a·(b × c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|),
    with a, b, c the triangle's vertices relative to p."""
    n = points.shape[0]
    out = np.zeros(n)
    for i in range(n):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        total = 0.0
        for t in range(triangles.shape[0]):
            ax = triangles[t, 0, 0] - px
            ay = triangles[t, 0, 1] - py
            az = triangles[t, 0, 2] - pz
            bx = triangles[t, 1, 0] - px
            by = triangles[t, 1, 1] - py
            bz = triangles[t, 1, 2] - pz
            cx = triangles[t, 2, 0] - px
            cy = triangles[t, 2, 1] - py
            cz = triangles[t, 2, 2] - pz
            la = math.sqrt(ax * ax + ay * ay + az * az)
            lb = math.sqrt(bx * bx + by * by + bz * bz)
            lc = math.sqrt(cx * cx + cy * cy + cz * cz)
            det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
            den = (la * lb * lc + (ax * bx + ay * by + az * bz) * lc
                   + (bx * cx + by * cy + bz * cz) * la + (cx * ax + cy * ay + cz * az) * lb)
            total += 2.0 * math.atan2(det, den)
        out[i] = total / (4.0 * math.pi)
    return out
