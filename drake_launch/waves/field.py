"""Airy (linear) wave kinematics for a sum of regular components, vectorised.

Component i has amplitude a_i [m], angular frequency ω_i [rad/s], phase φ_i [rad] and
direction β_i [rad] (travelling along e_i = (cos β_i, sin β_i, 0) in W, CONVENTIONS.md).
With k_i from the dispersion relation ω² = g k tanh(k h) (deep water: ω² = g k, eq. 24)
and the phase θ_i = k_i (e_i · x) − ω_i t + φ_i:

    ζ       = Σ a_i cos θ_i                                     (eqs. 22, 30)
    u_h     = Σ a_i ω_i F_c(k_i, z') cos θ_i e_i                (eq. 26)
    w       = Σ a_i ω_i F_s(k_i, z') sin θ_i                    (eq. 27)
    p_dyn   = Σ ρ g a_i F_p(k_i, z') cos θ_i                    (eq. 29)

with F_c = cosh k(z'+h)/sinh kh, F_s = sinh k(z'+h)/sinh kh, F_p = cosh k(z'+h)/cosh kh
(all → e^{kz'} in deep water; a k g/ω = a ω there, so eq. 26 is the same expression).

Stretching: the profiles are evaluated at the Wheeler-stretched coordinate
z' = h (z − ζ)/(h + ζ) (deep water: z' = z − ζ), which maps the instantaneous surface to
z' = 0 and the sea bed to itself. The total pressure ρ g (−z) + p_dyn is then exactly zero
on the surface of every component sum, and nothing grows above the crest as e^{kz} would.

The paper's sign slip in eq. (28) is corrected as in NOTES.md: p_dyn > 0 under a crest.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np


def wave_number(omega: np.ndarray, depth: float, g: float) -> np.ndarray:
    """Wave numbers k [rad/m] solving ω² = g k tanh(k h) (h = inf: k = ω²/g, eq. 24).

    Newton iteration from the deep-water value; converges to machine precision in a few
    steps for every kh (the function is monotone and convex in k).
    """
    omega = np.asarray(omega, dtype=float)
    k = omega**2 / g
    if not math.isfinite(depth):
        return k
    # Start from the shallow/deep blend of Guo (2002) and polish with Newton.
    x = omega * np.sqrt(depth / g)
    k = np.where(x > 0, x**2 * (1 - np.exp(-(x ** 2.5))) ** (-0.4) / depth, 0.0)
    for _ in range(50):
        th = np.tanh(k * depth)
        f = g * k * th - omega**2
        df = g * th + g * k * depth * (1 - th**2)
        step = np.divide(f, df, out=np.zeros_like(f), where=df > 0)
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * np.maximum(k, 1e-12)):
            break
    return k


@dataclasses.dataclass
class WaveField:
    """A linear sea: regular components, water density, gravity and depth.

    Attributes:
        amplitude: (n,) a_i [m].
        omega: (n,) ω_i [rad/s].
        phase: (n,) φ_i [rad].
        direction: (n,) β_i [rad], from +x_W towards +y_W.
        depth: water depth h [m] (inf for deep water).
        rho: water density [kg/m³].
        g: gravity [m/s²].
        ramp_time: the amplitudes rise smoothly over this time [s] from t = 0 (0: none).
    """

    amplitude: np.ndarray
    omega: np.ndarray
    phase: np.ndarray
    direction: np.ndarray
    depth: float = math.inf
    rho: float = 1025.0
    g: float = 9.81
    ramp_time: float = 0.0

    def __post_init__(self):
        self.amplitude = np.atleast_1d(np.asarray(self.amplitude, float))
        self.omega = np.atleast_1d(np.asarray(self.omega, float))
        self.phase = np.atleast_1d(np.asarray(self.phase, float))
        self.direction = np.atleast_1d(np.asarray(self.direction, float))
        n = self.amplitude.size
        for name in ("omega", "phase", "direction"):
            if getattr(self, name).size != n:
                raise ValueError(f"WaveField: '{name}' has {getattr(self, name).size} "
                                 f"entries, amplitude has {n}")
        self.k = wave_number(self.omega, self.depth, self.g)
        self.kx = self.k * np.cos(self.direction)
        self.ky = self.k * np.sin(self.direction)
        self.deep = (not math.isfinite(self.depth)) | np.zeros(n, bool)
        if math.isfinite(self.depth):
            self.deep = self.k * self.depth > 20.0  # tanh(20) = 1 - 8e-18

    @staticmethod
    def still(rho: float = 1025.0, g: float = 9.81, depth: float = math.inf) -> WaveField:
        e = np.zeros(0)
        return WaveField(e, e, e, e, depth=depth, rho=rho, g=g)

    @property
    def is_still(self) -> bool:
        return self.amplitude.size == 0 or not np.any(self.amplitude)

    def ramp_factor(self, t: float) -> float:
        """Start-up factor on all amplitudes: ½(1 − cos(π t/T)) for t < T, else 1."""
        if self.ramp_time <= 0.0 or t >= self.ramp_time:
            return 1.0
        if t <= 0.0:
            return 0.0
        return 0.5 * (1.0 - math.cos(math.pi * t / self.ramp_time))

    # -- kinematics ---------------------------------------------------------------------
    def _phase(self, p: np.ndarray, t: float) -> np.ndarray:
        """(N, n) phases θ_i at points p (N, ≥2)."""
        return np.outer(p[:, 0], self.kx) + np.outer(p[:, 1], self.ky) + (
            self.phase - self.omega * t
        )

    def elevation(self, p_W: np.ndarray, t: float) -> np.ndarray:
        """ζ at the horizontal positions of points p_W (N, ≥2) [m]."""
        p_W = np.atleast_2d(p_W)
        if self.is_still:
            return np.zeros(p_W.shape[0])
        a = self.amplitude * self.ramp_factor(t)
        return np.cos(self._phase(p_W, t)) @ a

    def _stretched(self, z: np.ndarray, zeta: np.ndarray) -> np.ndarray:
        if math.isfinite(self.depth):
            return self.depth * (z - zeta) / (self.depth + zeta)
        return z - zeta

    def _profiles(self, zs: np.ndarray):
        """(N, n) vertical profiles F_c, F_s, F_p at stretched depth zs (N,)."""
        k = self.k
        if not math.isfinite(self.depth):
            e = np.exp(np.minimum(np.outer(zs, k), 0.0))
            return e, e, e
        h = self.depth
        kz = np.outer(zs, k)
        # Deep components use the exponential form to avoid overflow of cosh/sinh.
        e = np.exp(np.minimum(kz, 0.0))
        kh = np.minimum(k * h, 20.0)
        arg = np.clip(np.outer(zs + h, k), 0.0, 40.0)
        fc = np.where(self.deep, e, np.cosh(arg) / np.sinh(np.maximum(kh, 1e-12)))
        fs = np.where(self.deep, e, np.sinh(arg) / np.sinh(np.maximum(kh, 1e-12)))
        fp = np.where(self.deep, e, np.cosh(arg) / np.cosh(kh))
        return fc, fs, fp

    def kinematics(self, p_W: np.ndarray, t: float, want_velocity: bool = True):
        """Elevation above, dynamic pressure at, and velocity of the water at points.

        Args:
            p_W: (N, 3) points in W [m].
            t: time [s].
            want_velocity: skip the velocity when False.

        Returns:
            (zeta (N,), p_dyn (N,) [Pa], u_W (N, 3) [m/s] or None). Points above the local
            surface get the surface values (they are dry; callers mask them).
        """
        p_W = np.atleast_2d(p_W)
        N = p_W.shape[0]
        if self.is_still:
            return np.zeros(N), np.zeros(N), (np.zeros((N, 3)) if want_velocity else None)
        a = self.amplitude * self.ramp_factor(t)
        th = self._phase(p_W, t)
        c, s = np.cos(th), np.sin(th)
        zeta = c @ a
        zs = np.minimum(self._stretched(p_W[:, 2], zeta), 0.0)
        fc, fs, fp = self._profiles(zs)
        p_dyn = self.rho * self.g * ((fp * c) @ a)
        u = None
        if want_velocity:
            aw = a * self.omega
            uh = (fc * c) * aw
            u = np.stack(
                [uh @ np.cos(self.direction), uh @ np.sin(self.direction), (fs * s) @ aw], axis=1
            )
        return zeta, p_dyn, u


@dataclasses.dataclass(frozen=True)
class WaveSnapshot:
    """The wave field bound to one instant: what the `wave_field` port carries."""

    field: WaveField
    t: float

    def elevation(self, p_W: np.ndarray) -> np.ndarray:
        return self.field.elevation(p_W, self.t)

    def kinematics(self, p_W: np.ndarray, want_velocity: bool = True):
        return self.field.kinematics(p_W, self.t, want_velocity)

    @property
    def is_still(self) -> bool:
        return self.field.is_still

    @staticmethod
    def model() -> WaveSnapshot:
        """A still-water snapshot, the model value of `wave_field` input ports."""
        return WaveSnapshot(WaveField.still(), 0.0)
