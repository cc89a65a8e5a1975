"""Compiled Airy kinematics over points × components (the formulas of `field.py`).

Written with numba: the sum over components is evaluated at every hull vertex at every
derivative evaluation. Depth profiles, stable for any kh (E = e^{k z'}, F = e^{−k(z' + 2h)},
D = e^{−2kh}; h = inf gives the deep-water limits), e.g. for the pressure

    cosh k(z'+h) / cosh kh = (E + F)/(1 + D),

at the Wheeler-stretched z' = h (z − ζ)/(h + ζ), clipped to z' ≤ 0 (points in W).
Deep water is passed as h ≤ 0.
Theory: docs/waves.md.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Fast-math without the no-inf/no-NaN assumptions (a NaN must surface, not be optimised
# away); deep water is passed as h <= 0, not as inf.
FAST = {"afn", "arcp", "contract", "nsz", "reassoc"}


# Cody–Waite reduction by π/2 (two-part constant) for `_sincos`.
_PIO2_HI = 1.57079632673412561417e00
_PIO2_LO = 6.07710050650619224932e-11
_TWO_OVER_PI = 0.63661977236758134308
# Taylor coefficients: sin r = r Σ S_k r^(k-1), cos r = Σ C_k r^k.
_S3, _S5, _S7, _S9 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0
_S11, _S13, _S15 = -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0
_C2, _C4, _C6, _C8 = -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0
_C10, _C12, _C14, _C16 = (-1.0 / 3628800.0, 1.0 / 479001600.0, -1.0 / 87178291200.0,
                          1.0 / 20922789888000.0)


@njit(cache=True, fastmath=FAST, inline="always")
def _sincos(x):
    """(sin x, cos x) without branches, so that LLVM vectorises the loop over components.

    Written by hand because numba calls the scalar libm sin/cos (no vector math library
    in PyPI's llvmlite), which made the wave sum 16 times slower. x = n π/2 + r with
    |r| ≤ π/4 (Cody–Waite), Taylor series of sin r and cos r to r¹⁵ and r¹⁶ (truncation
    error < 3e-17), the quadrant n mod 4 chosen by arithmetic. Accuracy: 1e-16 absolute
    for |x| < 10³, growing as |x| · 2⁻⁷⁸ (the reduction constant) beyond; checked against
    libm in the tests.
    """
    n = math.floor(x * _TWO_OVER_PI + 0.5)
    r = (x - n * _PIO2_HI) - n * _PIO2_LO
    r2 = r * r
    s = r * (1.0 + r2 * (_S3 + r2 * (_S5 + r2 * (_S7 + r2 * (_S9 + r2 * (
        _S11 + r2 * (_S13 + r2 * _S15)))))))
    c = 1.0 + r2 * (_C2 + r2 * (_C4 + r2 * (_C6 + r2 * (_C8 + r2 * (
        _C10 + r2 * (_C12 + r2 * (_C14 + r2 * _C16)))))))
    q = n - 4.0 * math.floor(n * 0.25)  # quadrant 0 … 3
    odd = q - 2.0 * math.floor(q * 0.5)
    sgn_s = 1.0 - 2.0 * math.floor(q * 0.5)
    q1 = q + 1.0
    sgn_c = 1.0 - 2.0 * math.floor((q1 - 4.0 * math.floor(q1 * 0.25)) * 0.5)
    return sgn_s * (odd * c + (1.0 - odd) * s), sgn_c * (odd * s + (1.0 - odd) * c)


@njit(cache=True, fastmath=FAST, inline="always")
def _exp_neg(x):
    """e^x for x ≤ 0 without branches (vectorisable; see `_sincos` for why by hand):
    x is clamped to [−50, 0] (e^−50 ≈ 2e−22 stands for 0), e^(x/4096) by its Taylor
    series to the 6th power (error < 1e−18 on [−0.0123, 0]) and 12 squarings (relative
    error ≲ 4096 · 2⁻⁵³ ≈ 5e−13)."""
    y = max(x, -50.0) * (1.0 / 4096.0)
    e = 1.0 + y * (1.0 + y * (0.5 + y * (1.0 / 6.0 + y * (1.0 / 24.0 + y * (
        1.0 / 120.0 + y * (1.0 / 720.0))))))
    for _ in range(12):
        e = e * e
    return e


@njit(cache=True, fastmath=FAST)
def _stretch(z, zeta, h):
    if h > 0.0:
        zs = h * (z - zeta) / (h + zeta)
    else:
        zs = z - zeta
    return min(zs, 0.0)


@njit(cache=True, fastmath=FAST, inline="always")
def _profiles(k, zs, h):
    """(pressure, horizontal, vertical) depth profiles at stretched depth zs."""
    E = _exp_neg(k * zs)
    if h > 0.0 and k * h < 20.0:
        F = _exp_neg(-k * (zs + 2.0 * h))
        D = _exp_neg(-2.0 * k * h)
        return (E + F) / (1.0 + D), (E + F) / (1.0 - D), (E - F) / (1.0 - D)
    return E, E, E


@njit(cache=True, fastmath=FAST)
def surface_kinematics(P, a, w, k, kx, ky, phase, t, h, rho_g):
    """At points P (n, 3), in one pass over the components: ζ, ∂ζ/∂t, ∂ζ/∂x, ∂ζ/∂y, the
    pressure correction c = p_dyn − ρ g ζ (the total pressure below the surface is
    ρ g (ζ − z) + c; c = 0 on and above it) and the water velocity u (n, 3) (points above
    the surface get the surface velocity).

    a, w, k, kx, ky, phase: (m,) amplitude [m] (start-up ramp applied), ω, k, k cos β,
    k sin β, φ; t [s]; h water depth [m] (h <= 0: deep); rho_g = ρ g [N/m³].
    """
    no_rows = np.full((P.shape[0], 3), -1, np.int64)
    no_table = np.zeros((0, a.shape[0]))
    return _surface_kinematics(P, no_rows, no_table, no_table, a, w, k, kx, ky, phase, t,
                               h, rho_g)


@njit(cache=True, fastmath=FAST)
def phase_tables(values, row_body, row_axis, R_WB, p_WBo, kx, ky, phase, w, t):
    """(cos, sin) tables (n_rows, m) of the phase factors of points on rigid bodies whose
    body-frame coordinates take few distinct values (`VertexGrid`).

    A point p_WV = R_WB p_BV + p_WBo of body B has the phase θ_j = k_j · p_WV + φ_j − ω_j t
    (k_j = (k_x, k_y, 0)_j in W) = φ_Bj + Σ_d κ_Bj,d p_BV,d with κ_Bj = R_WBᵀ k_j and
    φ_Bj = k_j · p_WBo + φ_j − ω_j t, so e^{iθ_j} is the product of one factor per axis d
    of B. Row r holds e^{i κ_Bj,d u} for the value u = values[r] on axis d = row_axis[r]
    of body B = row_body[r] (with e^{iφ_Bj} folded into the axis-0 rows): a point's
    e^{iθ_j} is then two complex products of its three rows, in place of a sine and a
    cosine of its own."""
    n_rows = values.shape[0]
    m = kx.shape[0]
    Tc = np.empty((n_rows, m))
    Ts = np.empty((n_rows, m))
    c0 = phase - w * t
    for r in range(n_rows):
        b = row_body[r]
        d = row_axis[r]
        u = values[r]
        for j in range(m):
            kap = R_WB[b, 0, d] * kx[j] + R_WB[b, 1, d] * ky[j]
            th = kap * u
            if d == 0:
                th += kx[j] * p_WBo[b, 0] + ky[j] * p_WBo[b, 1] + c0[j]
            s, c = _sincos(th)
            Tc[r, j] = c
            Ts[r, j] = s
    return Tc, Ts


@njit(cache=True, fastmath=FAST, inline="always")
def _add_phase(j, c, s, C, S, a, aw, akx, aky, s0, s_t, s_x, s_y):
    """Keep component j's phase factor (C[j], S[j]) = (cos θ_j, sin θ_j) and add its terms
    to the sums of ζ, ∂ζ/∂t, ∂ζ/∂x, ∂ζ/∂y (`surface_kinematics`)."""
    C[j] = c
    S[j] = s
    return s0 + a[j] * c, s_t + aw[j] * s, s_x - akx[j] * s, s_y - aky[j] * s


@njit(cache=True, fastmath=FAST)
def _surface_kinematics(P, rows, Tc, Ts, a, w, k, kx, ky, phase, t, h, rho_g):
    """`surface_kinematics`, the phase factors of point i taken from the rows rows[i] of
    the tables Tc, Ts (`phase_tables`) where rows[i, 0] >= 0, else computed directly."""
    n = P.shape[0]
    m = a.shape[0]
    zeta = np.zeros(n)
    zt = np.zeros(n)
    zx = np.zeros(n)
    zy = np.zeros(n)
    corr = np.zeros(n)
    u = np.zeros((n, 3))
    C = np.empty(m)  # cos θ_j, sin θ_j of the point in hand (scratch, reused per point)
    S = np.empty(m)
    c0 = phase - w * t
    aw = a * w
    kk = np.where(k > 0, k, 1.0)
    ekx = kx / kk  # cos β
    eky = ky / kk  # sin β
    akx = a * kx
    aky = a * ky
    for i in range(n):
        x, y, z = P[i, 0], P[i, 1], P[i, 2]
        s0 = 0.0
        s_t = 0.0
        s_x = 0.0
        s_y = 0.0
        rx = rows[i, 0]
        if rx < 0:
            for j in range(m):
                s, c = _sincos(kx[j] * x + ky[j] * y + c0[j])
                s0, s_t, s_x, s_y = _add_phase(j, c, s, C, S, a, aw, akx, aky,
                                               s0, s_t, s_x, s_y)
        else:
            ry = rows[i, 1]
            rz = rows[i, 2]
            for j in range(m):
                # e^{iθ} = e^{i(φ + κ_x u_x)} e^{iκ_y u_y} e^{iκ_z u_z}
                cxy = Tc[rx, j] * Tc[ry, j] - Ts[rx, j] * Ts[ry, j]
                sxy = Ts[rx, j] * Tc[ry, j] + Tc[rx, j] * Ts[ry, j]
                c = cxy * Tc[rz, j] - sxy * Ts[rz, j]
                s = sxy * Tc[rz, j] + cxy * Ts[rz, j]
                s0, s_t, s_x, s_y = _add_phase(j, c, s, C, S, a, aw, akx, aky,
                                               s0, s_t, s_x, s_y)
        zeta[i] = s0
        zt[i] = s_t
        zx[i] = s_x
        zy[i] = s_y
        zs = _stretch(z, s0, h)
        pd = 0.0
        ux = 0.0
        uy = 0.0
        uz = 0.0
        if zs == 0.0 and h <= 0.0:  # on or above the surface, deep water: profiles are 1
            for j in range(m):
                pd += a[j] * C[j]
                ux += aw[j] * C[j] * ekx[j]
                uy += aw[j] * C[j] * eky[j]
                uz += aw[j] * S[j]
        elif h <= 0.0:  # deep water: all three profiles are e^{k z'}
            for j in range(m):
                E = _exp_neg(k[j] * zs)
                pd += a[j] * E * C[j]
                ux += aw[j] * E * C[j] * ekx[j]
                uy += aw[j] * E * C[j] * eky[j]
                uz += aw[j] * E * S[j]
        else:
            for j in range(m):
                fp, fc, fs = _profiles(k[j], zs, h)
                pd += a[j] * fp * C[j]
                ux += aw[j] * fc * C[j] * ekx[j]
                uy += aw[j] * fc * C[j] * eky[j]
                uz += aw[j] * fs * S[j]
        if z < s0:
            corr[i] = rho_g * (pd - s0)
        u[i, 0] = ux
        u[i, 1] = uy
        u[i, 2] = uz
    return zeta, zt, zx, zy, corr, u


@njit(cache=True, fastmath=FAST)
def _water_motion(P, a, w, k, kx, ky, phase, t, h, rate):
    """Water velocity (rate = 0) or its local time derivative ∂u/∂t (rate = 1) at points
    P (n, 3), Wheeler-stretched (points above the surface get the surface values). With
    θ = k·x − ωt + φ: u_h = Σ a ω F_c cos θ e_β, w = Σ a ω F_s sin θ, and ∂/∂t brings
    ω sin θ for cos θ and −ω cos θ for sin θ."""
    n = P.shape[0]
    m = a.shape[0]
    out = np.zeros((n, 3))
    c0 = phase - w * t
    amp = a * w if rate == 0 else a * w * w
    kk = np.where(k > 0, k, 1.0)
    ekx = kx / kk
    eky = ky / kk
    C = np.empty(m)
    S = np.empty(m)
    for i in range(n):
        x, y, z = P[i, 0], P[i, 1], P[i, 2]
        s0 = 0.0
        for j in range(m):
            s, c = _sincos(kx[j] * x + ky[j] * y + c0[j])
            C[j] = c
            S[j] = s
            s0 += a[j] * c
        zs = _stretch(z, s0, h)
        H = C if rate == 0 else S  # the horizontal components' phase factor
        V = S if rate == 0 else C  # the vertical one's (with the sign below)
        sign_v = 1.0 if rate == 0 else -1.0
        ux = 0.0
        uy = 0.0
        uz = 0.0
        for j in range(m):
            _, fc, fs = _profiles(k[j], zs, h)
            ux += amp[j] * fc * H[j] * ekx[j]
            uy += amp[j] * fc * H[j] * eky[j]
            uz += sign_v * amp[j] * fs * V[j]
        out[i, 0] = ux
        out[i, 1] = uy
        out[i, 2] = uz
    return out


def water_velocity(P, a, w, k, kx, ky, phase, t, h):
    """Water velocity (n, 3) [m/s] at points P (n, 3) (the velocity of
    `surface_kinematics`, alone)."""
    return _water_motion(P, a, w, k, kx, ky, phase, t, h, 0)


def water_acceleration(P, a, w, k, kx, ky, phase, t, h):
    """Local water acceleration ∂u/∂t (n, 3) [m/s²] at points P (n, 3)."""
    return _water_motion(P, a, w, k, kx, ky, phase, t, h, 1)
