"""Node-on-patch contact: the data and the vectorised force law (paper eqs. 6–9).

A node set is points fixed to one body; a patch is a rectangle z_P = 0 of a frame P fixed
to another body (z_P its outward normal). A node inside the rectangle, below the plane by
0 < Δs < depth_limit, is in contact, and gets (all vectors in W)

    R_N = min(E_spr Δs, R_MAX)                       (eq. 6)
    N   = max(0, R_N − c_DAMP v_n)                   (eq. 9)
    F_T = −μ N V_T / sqrt(|V_T|² + v_reg²)           (eqs. 7–8, sign: docs/paper_data.md)
    f   = N n + F_T

with n the patch normal, v_rel the node's velocity relative to the patch body at the node,
v_n = v_rel · n and V_T = v_rel − v_n n. The patch body receives −f at the same point.
Theory: docs/contact.md.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np
from numba import njit

from drake_launch.forces.kernels import add_wrench, dot, point_velocity, sub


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
    """Points N fixed to body B: p_BN_B (n, 3), positions from B's origin in B."""

    name: str
    body_index: int
    p_BN_B: np.ndarray  # (n, 3)


@dataclasses.dataclass(frozen=True)
class Patch:
    """A rectangle on the plane z_P = 0 of frame P fixed to body B (z_P outward), with P's
    pose in B given by R_BP (3, 3) and p_BP_B (3,) (P's origin from B's origin, in B), and
    its extent x_range, y_range in P."""

    name: str
    body_index: int
    R_BP: np.ndarray  # (3, 3)
    p_BP_B: np.ndarray  # (3,)
    x_range: tuple[float, float]
    y_range: tuple[float, float]
    depth_limit: float


@dataclasses.dataclass(frozen=True)
class ContactPair:
    nodes: NodeSet
    patch: Patch


@njit(cache=True)
def _contact_kernel(nodes, node_pair, pair_a, pair_b, pair_R_BP, pair_p_BP, pair_box,
                    R, p, w, v, E, Rmax, c, mu, vreg):
    """All pairs in one compiled loop over the nodes (law in the module docstring).

    Written with numba because there are only a few tens of nodes: as numpy expressions
    the cost would be the ~40 array calls per pair, not the arithmetic.

    Args:
        nodes: (n, 3) node positions in their own body's frame.
        node_pair: (n,) pair index of each node.
        pair_a, pair_b: (P,) body slots (rows of R, p, w, v) of node body and patch body.
        pair_R_BP, pair_p_BP: (P, 3, 3), (P, 3) patch frame in its body.
        pair_box: (P, 5) x0, x1, y0, y1, depth_limit of each patch.
        R, p, w, v: (nb, 3, 3), (nb, 3) x 3: pose and spatial velocity of each body slot.

    Returns:
        p_WN (n, 3), active (n,), penetration (n,), normal N (n,), force on the node body
        f (n, 3), and wrench (nb, 6) = [moment about the body origin; force] on each slot
        (the fields of `ContactResult`, in that order).
    """
    n = nodes.shape[0]
    p_WN = np.empty((n, 3))
    f = np.zeros((n, 3))
    N = np.zeros(n)
    pen = np.zeros(n)
    active = np.zeros(n, np.bool_)
    wrench = np.zeros((R.shape[0], 6))
    R_WP = np.empty((3, 3))
    p_WP = np.empty(3)
    last = -1
    for i in range(n):
        k = node_pair[i]
        a = pair_a[k]
        b = pair_b[k]
        if k != last:
            for r in range(3):
                p_WP[r] = p[b, r]
                for col in range(3):
                    acc = 0.0
                    for m in range(3):
                        acc += R[b, r, m] * pair_R_BP[k, m, col]
                    R_WP[r, col] = acc
                    p_WP[r] += R[b, r, col] * pair_p_BP[k, col]
            last = k
        for j in range(3):
            p_WN[i, j] = (R[a, j, 0] * nodes[i, 0] + R[a, j, 1] * nodes[i, 1]
                          + R[a, j, 2] * nodes[i, 2] + p[a, j])
        nx, ny, nz = R_WP[0, 2], R_WP[1, 2], R_WP[2, 2]
        dx = p_WN[i, 0] - p_WP[0]
        dy = p_WN[i, 1] - p_WP[1]
        dz = p_WN[i, 2] - p_WP[2]
        qx = R_WP[0, 0] * dx + R_WP[1, 0] * dy + R_WP[2, 0] * dz
        qy = R_WP[0, 1] * dx + R_WP[1, 1] * dy + R_WP[2, 1] * dz
        depth = -(nx * dx + ny * dy + nz * dz)
        if not (depth > 0.0 and depth < pair_box[k, 4] and qx >= pair_box[k, 0]
                and qx <= pair_box[k, 1] and qy >= pair_box[k, 2] and qy <= pair_box[k, 3]):
            continue
        active[i] = True
        pen[i] = depth
        r_a = sub(p_WN[i], p[a])  # the node from each body's origin
        r_b = sub(p_WN[i], p[b])
        vrx, vry, vrz = sub(point_velocity(v[a], w[a], r_a), point_velocity(v[b], w[b], r_b))
        vn = dot((vrx, vry, vrz), (nx, ny, nz))
        RN = min(E * depth, Rmax)  # eq. (6)
        Ni = max(0.0, RN - c * vn)  # eq. (9), never pulling
        tx, ty, tz = vrx - vn * nx, vry - vn * ny, vrz - vn * nz
        speed = np.sqrt(tx * tx + ty * ty + tz * tz + vreg * vreg)
        kf = mu * Ni / speed  # eqs. (7)-(8) on the actual normal force, regularised
        fx = Ni * nx - kf * tx
        fy = Ni * ny - kf * ty
        fz = Ni * nz - kf * tz
        f[i, 0], f[i, 1], f[i, 2] = fx, fy, fz
        N[i] = Ni
        add_wrench(wrench, a, r_a, (fx, fy, fz))
        add_wrench(wrench, b, r_b, (-fx, -fy, -fz))  # equal and opposite on the patch body
    return p_WN, active, pen, N, f, wrench


class ContactResult(NamedTuple):
    """Node contact at one instant (all vectors in W).

    Attributes:
        p_WN: (n, 3) node positions.
        active: (n,) node in contact.
        penetration: (n,) Δs [m] (0 when not in contact).
        normal_force: (n,) N [N] (eqs. 6, 9).
        force: (n, 3) contact force on the node's body [N].
        wrench: (nb, 6) [m_Bo; f] on each body slot.
    """

    p_WN: np.ndarray
    active: np.ndarray
    penetration: np.ndarray
    normal_force: np.ndarray
    force: np.ndarray
    wrench: np.ndarray


class ContactModel:
    """The pairs and the law packed into arrays for `_contact_kernel`."""

    def __init__(self, pairs: list[ContactPair], law: ContactLaw):
        self.pairs = list(pairs)
        self.law = law
        self.body_indices = sorted(
            {p.nodes.body_index for p in pairs} | {p.patch.body_index for p in pairs})
        slot = {b: i for i, b in enumerate(self.body_indices)}
        self.nodes = np.ascontiguousarray(np.concatenate([p.nodes.p_BN_B for p in pairs]))
        self.node_pair = np.concatenate(
            [np.full(p.nodes.p_BN_B.shape[0], k, np.int64) for k, p in enumerate(pairs)])
        self.pair_a = np.array([slot[p.nodes.body_index] for p in pairs], np.int64)
        self.pair_b = np.array([slot[p.patch.body_index] for p in pairs], np.int64)
        self.pair_R_BP = np.ascontiguousarray([p.patch.R_BP for p in pairs], dtype=float)
        self.pair_p_BP = np.ascontiguousarray([p.patch.p_BP_B for p in pairs], dtype=float)
        self.pair_box = np.array([[*p.patch.x_range, *p.patch.y_range, p.patch.depth_limit]
                                  for p in pairs], float)

    def evaluate(self, R, p, w, v) -> ContactResult:
        """Kernel results for body-slot kinematics R (nb,3,3), p, w, v (nb,3), in W."""
        law = self.law
        return ContactResult(*_contact_kernel(
            self.nodes, self.node_pair, self.pair_a, self.pair_b, self.pair_R_BP,
            self.pair_p_BP, self.pair_box, R, p, w, v, law.stiffness, law.max_force,
            law.damping, law.friction, law.regularisation_speed))
