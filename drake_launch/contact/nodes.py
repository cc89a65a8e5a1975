"""Node-on-patch contact: the data and the vectorised force law (paper eqs. 6–9).

A *node set* is a set of points fixed to one body (the module's bearing nodes, or the
ramp's end edge). A *patch* is a rectangle fixed to another body: the plane z_P = 0 of its
frame P, with z_P its outward normal, limited to x_lo ≤ x_P ≤ x_hi, y_lo ≤ y_P ≤ y_hi. A
node is in contact when it lies inside the rectangle's extent and below its plane by
0 < Δs < depth_limit (deeper nodes are past the patch, not in it).

Force on the node's body, at the node, for a node in contact (all vectors in W):

    R_N  = min(E_spr Δs, R_MAX)                                  (eq. 6, capped spring)
    N    = max(0, R_N − c_DAMP v_n)                              (eq. 9, never pulling)
    F_T  = −μ R_N V_T / sqrt(|V_T|² + v_reg²)                    (eqs. 7–8, sign of NOTES)
    f    = N n + F_T

with n the patch normal, v_rel the node's velocity relative to the patch body's material
point at the node, v_n = v_rel · n (positive when separating) and V_T = v_rel − v_n n.
The regularisation speed v_reg turns e_T = V_T/|V_T| (undefined at rest) into a smooth
function; below v_reg friction falls linearly to zero. The patch body receives −f at the
same point, so the reactions are equal and opposite, and with c = μ = 0 the contact force
derives from the potential ∫ R_N dΔs (energy is conserved).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_launch.hydro.panels import cross


@dataclasses.dataclass(frozen=True)
class ContactLaw:
    """Parameters of eqs. (6)–(9) per node.

    Attributes:
        stiffness: E_spr [N/m].
        max_force: R_MAX [N] (s_spr = R_MAX / E_spr).
        damping: c_DAMP [N s/m].
        friction: rolling friction coefficient μ [-].
        regularisation_speed: v_reg [m/s].
    """

    stiffness: float
    max_force: float
    damping: float
    friction: float
    regularisation_speed: float


@dataclasses.dataclass(frozen=True)
class NodeSet:
    """Points p_BN_B fixed to body B."""

    name: str
    body_index: int
    p_BN: np.ndarray  # (n, 3)


@dataclasses.dataclass(frozen=True)
class Patch:
    """A rectangle on the plane z_P = 0 of frame P fixed to body B (z_P outward)."""

    name: str
    body_index: int
    R_BP: np.ndarray  # (3, 3)
    p_BP: np.ndarray  # (3,)
    x_range: tuple[float, float]
    y_range: tuple[float, float]
    depth_limit: float


@dataclasses.dataclass(frozen=True)
class ContactPair:
    nodes: NodeSet
    patch: Patch


@dataclasses.dataclass
class PairForces:
    """Result of one pair at one instant (W)."""

    p_WN: np.ndarray  # (n, 3) node positions
    active: np.ndarray  # (n,) bool
    penetration: np.ndarray  # (n,) Δs, 0 where inactive
    normal: np.ndarray  # (n,) N ≥ 0
    f_W: np.ndarray  # (n, 3) force on the node body at each node


def pair_forces(
    pair: ContactPair,
    law: ContactLaw,
    R_WA: np.ndarray, p_WA: np.ndarray, w_WA: np.ndarray, v_WA: np.ndarray,
    R_WB: np.ndarray, p_WB: np.ndarray, w_WB: np.ndarray, v_WB: np.ndarray,
) -> PairForces:
    """Contact forces of one node set (body A) against one patch (body B).

    Poses (R, p) and spatial velocities (w, v at the body origin) are in W.
    """
    p_WN = pair.nodes.p_BN @ R_WA.T + p_WA
    R_WP = R_WB @ pair.patch.R_BP
    p_WP = R_WB @ pair.patch.p_BP + p_WB
    q = (p_WN - p_WP) @ R_WP  # node positions in P
    depth = -q[:, 2]
    (x0, x1), (y0, y1) = pair.patch.x_range, pair.patch.y_range
    active = (
        (depth > 0.0)
        & (depth < pair.patch.depth_limit)
        & (q[:, 0] >= x0) & (q[:, 0] <= x1)
        & (q[:, 1] >= y0) & (q[:, 1] <= y1)
    )
    n = R_WP[:, 2]
    n_nodes = p_WN.shape[0]
    f = np.zeros((n_nodes, 3))
    N = np.zeros(n_nodes)
    pen = np.where(active, depth, 0.0)
    if active.any():
        pa = p_WN[active]
        v_node = v_WA + cross(w_WA, pa - p_WA)
        v_patch = v_WB + cross(w_WB, pa - p_WB)
        v_rel = v_node - v_patch
        vn = v_rel @ n
        RN = np.minimum(law.stiffness * depth[active], law.max_force)
        Na = np.maximum(0.0, RN - law.damping * vn)
        VT = v_rel - vn[:, None] * n
        speed = np.sqrt((VT * VT).sum(axis=1) + law.regularisation_speed**2)
        FT = -(law.friction * RN / speed)[:, None] * VT
        f[active] = Na[:, None] * n + FT
        N[active] = Na
    return PairForces(p_WN=p_WN, active=active, penetration=pen, normal=N, f_W=f)
