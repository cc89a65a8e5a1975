"""Airy (linear) wave kinematics for a sum of regular components, vectorised.

Component i (amplitude a_i, frequency ω_i, phase φ_i, direction β_i: travelling along
e_i = (cos β_i, sin β_i, 0) in W, CONVENTIONS.md), k_i from ω² = g k tanh(k h) (eq. 24),
θ_i = k_i (e_i · x) − ω_i t + φ_i:

    ζ = Σ a_i cos θ_i (eqs. 22, 30),   u_h = Σ a_i ω_i F_c cos θ_i e_i (eq. 26),
    w = Σ a_i ω_i F_s sin θ_i (eq. 27),   p_dyn = Σ ρ g a_i F_p cos θ_i (eq. 29),

with the depth profiles F evaluated at the Wheeler-stretched z' = h (z − ζ)/(h + ζ), so the
total pressure is zero on the surface. The paper's sign slip in eq. (28) is corrected
(docs/paper_data.md): p_dyn > 0 under a crest.
Theory: docs/waves.md.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from drake_launch.waves.kernels import (
    _surface_kinematics,
    phase_tables,
    surface_kinematics,
    water_acceleration,
    water_velocity,
)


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


class SurfaceKinematics(NamedTuple):
    """The sea at a set of points p_W (N, 3), from one pass over the components.

    Attributes:
        zeta: (N,) surface elevation ζ above the points [m].
        zeta_t: (N,) ∂ζ/∂t [m/s].
        zeta_x, zeta_y: (N,) surface slopes ∂ζ/∂x_W, ∂ζ/∂y_W [-].
        pressure_correction: (N,) c = p_dyn − ρ g ζ [Pa]: the total pressure below the
            surface is ρ g (ζ − z) + c; c = 0 on and above it.
        velocity: (N, 3) water velocity in W [m/s] (surface values above the surface).
    """

    zeta: np.ndarray
    zeta_t: np.ndarray
    zeta_x: np.ndarray
    zeta_y: np.ndarray
    pressure_correction: np.ndarray
    velocity: np.ndarray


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
        self._still = n == 0 or not np.any(self.amplitude)

    @staticmethod
    def still(rho: float = 1025.0, g: float = 9.81, depth: float = math.inf) -> WaveField:
        e = np.zeros(0)
        return WaveField(e, e, e, e, depth=depth, rho=rho, g=g)

    @property
    def is_still(self) -> bool:
        return self._still

    def ramp_factor(self, t: float) -> float:
        """Start-up factor on all amplitudes: ½(1 − cos(π t/T)) for t < T, else 1."""
        return self.ramp_derivatives(t)[0]

    def ramp_derivatives(self, t: float) -> tuple[float, float, float]:
        """(r, ṙ, r̈) of the start-up factor r(t) = ½(1 − cos(π t/T)) for t < T, else 1."""
        T = self.ramp_time
        if T <= 0.0 or t >= T:
            return 1.0, 0.0, 0.0
        if t <= 0.0:
            return 0.0, 0.0, 0.0
        w = math.pi / T
        c = math.cos(math.pi * t / T)
        return 0.5 * (1.0 - c), 0.5 * w * math.sin(math.pi * t / T), 0.5 * w * w * c

    # -- kinematics (compiled: waves/kernels.py) --------------------------------------
    def _args(self, t: float):
        """The kernels' arguments at time t, kept for a repeated time (the hull surface,
        the slamming water velocity and the added mass's water acceleration of one
        evaluation ask at one time)."""
        last = getattr(self, "_last_args", None)
        if last is not None and last[0] == t:
            return last[1]
        a = self.amplitude * self.ramp_factor(t)
        h = self.depth if math.isfinite(self.depth) else -1.0  # kernels: h <= 0 is deep
        args = (a, self.omega, self.k, self.kx, self.ky, self.phase, float(t), h)
        self._last_args = (t, args)
        return args

    def surface(self, p_W: np.ndarray, t: float) -> SurfaceKinematics:
        """Elevation, its rates, the pressure correction and the water velocity at points
        p_W (N, 3) (`SurfaceKinematics`)."""
        P = np.ascontiguousarray(np.atleast_2d(p_W), dtype=float)
        N = P.shape[0]
        if self.is_still:
            z = np.zeros(N)
            return SurfaceKinematics(z, z.copy(), z.copy(), z.copy(), z.copy(),
                                     np.zeros((N, 3)))
        return SurfaceKinematics(*surface_kinematics(P, *self._args(t), self.rho * self.g))

    def hull_surface(self, p_WV: np.ndarray, grid, R_WB: np.ndarray, p_WBo: np.ndarray,
                     t: float) -> SurfaceKinematics:
        """`surface` at the vertices p_WV (N, 3) of rigid hulls at poses R_WB (nb, 3, 3),
        p_WBo (nb, 3), whose body-frame coordinates are ``grid``
        (`geometry.panels.VertexGrid`): the phase factors of a hull with few distinct
        coordinates come from one table per axis (`waves.kernels.phase_tables`), the
        same values to rounding: the phase is summed in another order, ~|θ| 2⁻⁵² per
        component, which the depth profiles' `_exp_neg` amplifies in the pressure and
        velocity (tests/waves/test_hull_surface.py: ≲ 2e-12 and 1e-11 of their scale)."""
        P = np.ascontiguousarray(p_WV, dtype=float)
        if grid.rows.shape != (P.shape[0], 3):
            raise ValueError(f"hull_surface: {P.shape[0]} points but a grid of "
                             f"{grid.rows.shape[0]} vertices")
        if self.is_still:
            return self.surface(P, t)
        a, w, k, kx, ky, phase, t, h = self._args(t)
        Tc, Ts = phase_tables(grid.values, grid.row_body, grid.row_axis,
                              np.ascontiguousarray(R_WB, dtype=float),
                              np.ascontiguousarray(p_WBo, dtype=float), kx, ky, phase, w, t)
        return SurfaceKinematics(*_surface_kinematics(P, grid.rows, Tc, Ts, a, w, k, kx, ky,
                                                      phase, t, h, self.rho * self.g))

    def elevation(self, p_W: np.ndarray, t: float) -> np.ndarray:
        """ζ at the horizontal positions of points p_W (N, ≥2) [m]."""
        P = np.atleast_2d(p_W)
        if P.shape[1] == 2:
            P = np.column_stack([P, np.zeros(len(P))])
        return self.surface(P, t).zeta

    def velocity(self, p_W: np.ndarray, t: float) -> np.ndarray:
        """Water velocity (N, 3) [m/s] at points p_W (N, 3), Wheeler-stretched."""
        P = np.ascontiguousarray(np.atleast_2d(p_W), dtype=float)
        if self.is_still:
            return np.zeros((P.shape[0], 3))
        return water_velocity(P, *self._args(t))

    def acceleration(self, p_W: np.ndarray, t: float) -> np.ndarray:
        """Local water acceleration ∂u/∂t (N, 3) [m/s²] at points p_W (N, 3)."""
        P = np.ascontiguousarray(np.atleast_2d(p_W), dtype=float)
        if self.is_still:
            return np.zeros((P.shape[0], 3))
        return water_acceleration(P, *self._args(t))

    def kinematics(self, p_W: np.ndarray, t: float, want_velocity: bool = True):
        """(ζ (N,), p_dyn (N,) [Pa], u (N, 3) [m/s] or None) at points p_W (N, 3).

        p_dyn is the Froude–Krylov pressure (eq. 29) at the stretched depth; points above
        the local surface get the surface values.
        """
        P = np.ascontiguousarray(np.atleast_2d(p_W), dtype=float)
        sk = self.surface(P, t)
        zeta = sk.zeta
        above = P[:, 2] >= zeta
        rho_g_zeta = self.rho * self.g * zeta
        p_dyn = np.where(above, rho_g_zeta, sk.pressure_correction + rho_g_zeta)
        return zeta, p_dyn, (sk.velocity if want_velocity else None)


@dataclasses.dataclass(frozen=True)
class WaveSnapshot:
    """The wave field bound to one instant: what the `wave_field` port carries."""

    field: WaveField
    t: float

    def elevation(self, p_W: np.ndarray) -> np.ndarray:
        return self.field.elevation(p_W, self.t)

    def kinematics(self, p_W: np.ndarray, want_velocity: bool = True):
        return self.field.kinematics(p_W, self.t, want_velocity)

    def surface(self, p_W: np.ndarray) -> SurfaceKinematics:
        return self.field.surface(p_W, self.t)

    def hull_surface(self, p_WV, grid, R_WB, p_WBo) -> SurfaceKinematics:
        return self.field.hull_surface(p_WV, grid, R_WB, p_WBo, self.t)

    def velocity(self, p_W: np.ndarray):
        return self.field.velocity(p_W, self.t)

    def acceleration(self, p_W: np.ndarray):
        return self.field.acceleration(p_W, self.t)

    @property
    def is_still(self) -> bool:
        return self.field.is_still

    @staticmethod
    def model() -> WaveSnapshot:
        """A still-water snapshot, the model value of `wave_field` input ports."""
        return WaveSnapshot(WaveField.still(), 0.0)
