"""The ship's prescribed motion: forward speed plus the RAO response to the wave
components (the same `WaveField` the other bodies feel).

Frames (CONVENTIONS.md): W world, S ship (x aft, y starboard, z up, origin on the hinge
axis), O the RAO's vessel axes (S turned 180° about z) at the RAO origin R. The ship
heads along −x_W at speed U; each degree of freedom follows

    x(t) = r(t) Re Σ_i a_i H_i e^{i(ω_e t − ψ_i)},   ω_e = ω_i − k_i · U,

with the table read at the encounter period 2π/|ω_e| and its derivatives analytic; then
R_WS = RollPitchYaw(roll, pitch, yaw), p_WSo = p_WR − R_WS p_SR.
Theory: docs/ship_motion.md.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from pydrake.math import RigidTransform, RotationMatrix

from drake_launch.forces.kernels import cross
from drake_launch.ship.rao import RaoTable
from drake_launch.waves.field import WaveField

O_TO_S = np.array([-1.0, -1.0, 1.0, -1.0, -1.0, 1.0])


@njit(cache=True)
def _N(rpy, rpy_dt):
    """ω_W = N(rpy) ṙpy for R = Rz(yaw) Ry(pitch) Rx(roll), and Ṅ ṙpy."""
    p, y = rpy[1], rpy[2]
    cp, sp, cy, sy = math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    N = np.zeros((3, 3))
    N[0, 0], N[0, 1] = cy * cp, -sy
    N[1, 0], N[1, 1] = sy * cp, cy
    N[2, 0], N[2, 2] = -sp, 1.0
    pd, yd = rpy_dt[1], rpy_dt[2]
    Nd = np.zeros((3, 3))
    Nd[0, 0], Nd[0, 1] = -sy * yd * cp - cy * sp * pd, -cy * yd
    Nd[1, 0], Nd[1, 1] = cy * yd * cp - sy * sp * pd, -sy * yd
    Nd[2, 0] = -cp * pd
    return N, Nd @ rpy_dt


@njit(cache=True)
def _rotation_rpy(rpy):
    """R = Rz(yaw) Ry(pitch) Rx(roll) (Drake's `RollPitchYaw`, extrinsic X-Y-Z)."""
    c1, s1 = math.cos(rpy[0]), math.sin(rpy[0])
    c2, s2 = math.cos(rpy[1]), math.sin(rpy[1])
    c3, s3 = math.cos(rpy[2]), math.sin(rpy[2])
    R = np.empty((3, 3))
    R[0, 0], R[0, 1], R[0, 2] = c2 * c3, s1 * s2 * c3 - c1 * s3, c1 * s2 * c3 + s1 * s3
    R[1, 0], R[1, 1], R[1, 2] = c2 * s3, s1 * s2 * s3 + c1 * c3, c1 * s2 * s3 - s1 * c3
    R[2, 0], R[2, 1], R[2, 2] = -s2, s1 * c2, c1 * c2
    return R


@njit(cache=True)
def _dof_kernel(t, r, rd, rdd, we, psi, aH):
    """(x, ẋ, ẍ) (6,) each of `ShipMotion.dof`: x = r Re Σ a H e^{i(ω_e t − ψ)} and its
    derivatives with the ramp r(t) (module docstring)."""
    f = np.zeros(6)
    fd = np.zeros(6)
    fdd = np.zeros(6)
    for i in range(we.shape[0]):
        c = math.cos(we[i] * t - psi[i])
        s = math.sin(we[i] * t - psi[i])
        for d in range(6):
            h = aH[i, d]
            re = c * h.real - s * h.imag  # Re(e a H)
            im = c * h.imag + s * h.real  # Im(e a H)
            f[d] += re
            fd[d] -= we[i] * im  # Re(iω e a H)
            fdd[d] -= we[i] * we[i] * re  # Re(−ω² e a H)
    return r * f, rd * f + r * fd, rdd * f + 2.0 * rd * fd + r * fdd


@njit(cache=True)
def _state_kernel(t, x, xd, xdd, R_WS0, p_R0, U, p_SR):
    """(R_WS, p_WSo, V_WS = [ω; v_So], A_WS = [α; a_So]) of the ship frame from the RAO
    origin's motion (x, ẋ, ẍ) in S axes (`ShipMotion.state`)."""
    rpy = x[3:].copy()
    R = R_WS0 @ _rotation_rpy(rpy)  # small rotation about R
    N, Nd_rpyd = _N(rpy, xd[3:].copy())
    w = R_WS0 @ (N @ xd[3:].copy())
    alpha = R_WS0 @ (N @ xdd[3:].copy() + Nd_rpyd)
    p_R = p_R0 + U * t + R_WS0 @ x[:3].copy()
    v_R = U + R_WS0 @ xd[:3].copy()
    a_R = R_WS0 @ xdd[:3].copy()
    r = R @ p_SR
    V = np.empty(6)
    A = np.empty(6)
    wr = np.array(cross(w, r))
    V[:3] = w
    V[3:] = v_R - wr
    A[:3] = alpha
    A[3:] = a_R - np.array(cross(alpha, r)) - np.array(cross(w, wr))
    return R, p_R - r, V, A


def _warn_direction_gap(rao: RaoTable, rel_deg: np.ndarray, amplitude: np.ndarray) -> None:
    """Warn (RaoRangeWarning) when more than 1 % of the sea's variance (Σ a²/2) comes at
    relative directions ``rel_deg`` that fall in a gap of the RAO table wider than
    `RAO_MAX_DIRECTION_GAP_DEG` (e.g. a table of one direction, used for every wave)."""
    import warnings

    from drake_launch.ship.rao import RAO_MAX_DIRECTION_GAP_DEG, RaoRangeWarning

    gap = rao.direction_gap(rel_deg)
    wide = gap > RAO_MAX_DIRECTION_GAP_DEG + 1e-9
    var = amplitude * amplitude
    if var.sum() > 0.0 and var[wide].sum() > 0.01 * var.sum():
        i = int(np.flatnonzero(wide)[np.argmax(var[wide])])
        dirs = ", ".join(f"{d:g}" for d in rao.directions)
        warnings.warn(RaoRangeWarning(
            f"ship.rao_table {rao.source}: {100 * var[wide].sum() / var.sum():.0f} % of the "
            f"sea's variance meets the ship at directions the table does not resolve (e.g. "
            f"{np.mod(rel_deg[i], 360.0):g} deg from the bow, in a gap of {gap[i]:g} deg "
            f"between its directions {dirs} deg; more than {RAO_MAX_DIRECTION_GAP_DEG:g} deg "
            "apart): the RAOs there are interpolated across it"), stacklevel=3)


class ShipState(NamedTuple):
    """The ship frame S at one instant, all in W."""

    X_WS: RigidTransform  # pose
    V_WS: np.ndarray  # [ω_WS; v_WSo]
    A_WS: np.ndarray  # [α_WS; a_WSo]


class ShipMotion:
    """Prescribed pose, spatial velocity and spatial acceleration of the ship frame S."""

    def __init__(self, field: WaveField, rao: RaoTable | None, p_SR_S, X_WS0: RigidTransform,
                 forward_speed: float):
        self.field = field
        self._last = None  # (t, ShipState) of the last call to `state`
        self.p_SR = np.asarray(p_SR_S, float)
        self.U = np.array([-forward_speed, 0.0, 0.0])
        self.p_R0 = np.ascontiguousarray(X_WS0.multiply(self.p_SR), dtype=float)
        self.R_WS0 = np.ascontiguousarray(X_WS0.rotation().matrix(), dtype=float)
        n = field.amplitude.size
        if rao is None or n == 0:
            self.H = np.zeros((0, 6), complex)
            self.we = np.zeros(0)
            self.psi = np.zeros(0)
            self.a = np.zeros(0)
            return
        self.we = field.omega - (field.kx * self.U[0] + field.ky * self.U[1])
        self.psi = field.kx * self.p_R0[0] + field.ky * self.p_R0[1] + field.phase
        rel = np.degrees(field.direction) - 180.0
        _warn_direction_gap(rao, rel, field.amplitude)
        Te = 2 * math.pi / np.maximum(np.abs(self.we), 1e-9)
        H = rao(Te, rel) * O_TO_S  # (n, 6) in S axes
        # A ship overtaking a component (ω_e < 0) meets ζ = a cos(|ω_e| t + ψ): the table's
        # lag is behind that, i.e. H conjugated in the e^{i(ω_e t − ψ)} form used here.
        self.H = np.where(self.we[:, None] < 0.0, H.conj(), H)
        self.a = field.amplitude
        self.aH = np.ascontiguousarray(self.a[:, None] * self.H, dtype=complex)

    def dof(self, t: float):
        """(x, ẋ, ẍ) (6,) each: surge, sway, heave [m], roll, pitch, yaw [rad] in S axes
        at the RAO origin."""
        if self.a.size == 0:
            z = np.zeros(6)
            return z, z.copy(), z.copy()
        r, rd, rdd = self.field.ramp_derivatives(t)
        return _dof_kernel(float(t), r, rd, rdd, self.we, self.psi, self.aH)

    def state(self, t: float) -> ShipState:
        """Pose, spatial velocity and spatial acceleration of the ship frame (W). The last
        time's state is kept: a Runge–Kutta step starts at the time its predecessor's last
        stage ended (about 3 in 10 calls in a rough-sea launch)."""
        last = self._last
        if last is not None and last[0] == t:
            return last[1]
        state = self._state(t)
        self._last = (t, state)
        return state

    def _state(self, t: float) -> ShipState:
        x, xd, xdd = self.dof(t)
        R, p_So, V, A = _state_kernel(float(t), x, xd, xdd, self.R_WS0, self.p_R0, self.U,
                                      self.p_SR)
        return ShipState(RigidTransform(RotationMatrix(R), p_So), V, A)
