"""The ship's prescribed motion: forward speed plus the RAO response to the wave
components (the same `WaveField` the other bodies feel).

Frames (CONVENTIONS.md): W world, S ship (x aft, y starboard, z up, origin on the hinge
axis). The RAO table is in vessel axes O (x forward, y port, z up) at the RAO origin R
(`ship.rao_origin`, given in S); O is S turned by 180° about z, so
(surge, sway, heave, roll, pitch, yaw)_S = (−surge, −sway, heave, −roll, −pitch, yaw)_O.
The ship heads along −x_W at `forward_speed` U; a wave travelling in direction β (from
+x_W towards +y_W) meets it at the relative propagation direction β − 180° (OrcaFlex
convention: 180 = head seas, i.e. waves running aft along +x_W).

Component i at the moving RAO origin p_R(t) = p_R0 + U t: ζ = a_i r(t) cos(ω_e t − ψ_i)
with the encounter frequency ω_e = ω_i − k_i · U and ψ_i = k_i · p_R0 + φ_i; r(t) is the
waves' start-up ramp. The motion of each degree of freedom is
x(t) = r(t) Re Σ_i a_i H_i e^{i(ω_e t − ψ_i)}, with the zero-speed table read at the
encounter period 2π/|ω_e| (the ship responds at the frequency it meets the waves; H_i
conjugated where ω_e < 0, so that the lag is behind the wave as the ship meets it), and
its first and second time derivatives follow analytically (ramp included). The ship
frame: R_WS = RollPitchYaw(roll, pitch, yaw) (Drake's extrinsic X-Y-Z), p_WSo = p_WR −
R_WS p_SR.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_launch.forces.kernels import cross3
from drake_launch.ship.rao import RaoTable
from drake_launch.waves.field import WaveField

O_TO_S = np.array([-1.0, -1.0, 1.0, -1.0, -1.0, 1.0])


def _N(rpy, rpy_dt):
    """ω_W = N(rpy) ṙpy for R = Rz(yaw) Ry(pitch) Rx(roll), and Ṅ ṙpy."""
    _, p, y = rpy
    cp, sp, cy, sy = math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    N = np.array([[cy * cp, -sy, 0.0], [sy * cp, cy, 0.0], [-sp, 0.0, 1.0]])
    pd, yd = rpy_dt[1], rpy_dt[2]
    Nd = np.array([[-sy * yd * cp - cy * sp * pd, -cy * yd, 0.0],
                   [cy * yd * cp - sy * sp * pd, -sy * yd, 0.0],
                   [-cp * pd, 0.0, 0.0]])
    return N, Nd @ rpy_dt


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
        self.p_R0 = X_WS0.multiply(self.p_SR)
        self.R_WS0 = X_WS0.rotation().matrix()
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
        Te = 2 * math.pi / np.maximum(np.abs(self.we), 1e-9)
        H = rao(Te, rel) * O_TO_S  # (n, 6) in S axes
        # A ship overtaking a component (ω_e < 0) meets ζ = a cos(|ω_e| t + ψ): the table's
        # lag is behind that, i.e. H conjugated in the e^{i(ω_e t − ψ)} form used here.
        self.H = np.where(self.we[:, None] < 0.0, H.conj(), H)
        self.a = field.amplitude
        self.aH = self.a[:, None] * self.H
        self.we_powers = np.stack([np.ones_like(self.we), 1j * self.we, -(self.we**2)])

    def dof(self, t: float):
        """(x, ẋ, ẍ) (6,) each: surge, sway, heave [m], roll, pitch, yaw [rad] in S axes
        at the RAO origin."""
        if self.a.size == 0:
            z = np.zeros(6)
            return z, z.copy(), z.copy()
        r, rd, rdd = self.field.ramp_derivatives(t)
        e = np.exp(1j * (self.we * t - self.psi))  # (n,)
        f, fd, fdd = (self.we_powers * e) @ self.aH  # Σ (1, iω, −ω²) e a H
        x = r * f.real
        xd = rd * f.real + r * fd.real
        xdd = rdd * f.real + 2 * rd * fd.real + r * fdd.real
        return x, xd, xdd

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
        rpy = x[3:]
        R_SS = RollPitchYaw(rpy).ToRotationMatrix().matrix()  # small rotation about R
        R = self.R_WS0 @ R_SS
        N, Nd_rpyd = _N(rpy, xd[3:])
        w = self.R_WS0 @ (N @ xd[3:])
        alpha = self.R_WS0 @ (N @ xdd[3:] + Nd_rpyd)
        p_R = self.p_R0 + self.U * t + self.R_WS0 @ x[:3]
        v_R = self.U + self.R_WS0 @ xd[:3]
        a_R = self.R_WS0 @ xdd[:3]
        r = R @ self.p_SR
        p_So = p_R - r
        v_So = v_R - cross3(w, r)
        a_So = a_R - cross3(alpha, r) - cross3(w, cross3(w, r))
        X = RigidTransform(RotationMatrix(R), p_So)
        return ShipState(X, np.concatenate([w, v_So]), np.concatenate([alpha, a_So]))

