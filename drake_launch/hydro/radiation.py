"""Radiation memory (Cummins 1962) as a stable, passive state-space model, and the Drake
system `Radiation` that applies it to each hull.

The force
---------
A hull moving with spatial velocity V(t) = [ω_B; v_Bcm_B] (its body's angular velocity and
the velocity of its centre of mass Bcm, both in body axes B) in otherwise calm water feels,
in linear theory, the radiation force (Cummins 1962)

    F_r(t) = −A∞ V̇(t) − ∫₀ᵗ K(t − τ) V(τ) dτ,      K(t) = (2/π) ∫₀^∞ B(ω) cos(ωt) dω,

with A(ω), B(ω) the 6 × 6 added mass and radiation damping of the BEM solution (body axes
about Bcm, Drake order [roll, pitch, yaw, surge, sway, heave]) and A∞ = A(ω → ∞). The
inertia part −A∞ V̇ is `AddedMass`'s job (an exact acceleration solve); this module is the
memory integral. Its transform (Ogilvie 1964) is

    K(iω) = ∫₀^∞ K(t) e^{−iωt} dt = B(ω) + iω [A(ω) − A∞],

so B = ∫ K cos ωt dt and A(ω) − A∞ = −(1/ω) ∫ K sin ωt dt. Its value at ω = 0 is zero
(B(0) = 0): a body in steady translation radiates no waves.

`retardation_kernel` evaluates K(t) from B(ω) alone: B piecewise linear between the samples
(and from B(0) = 0 to the first one), each segment's product with cos ωt integrated exactly
(Filon's idea: exact for the interpolant whatever ω t, so large t costs no extra points),
and beyond the last frequency ω_N the tail B(ω) = B(ω_N) (ω_N/ω)² integrated in closed
form with the sine integral. The ω⁻² decay is that of any kernel with a finite slope at
t = 0⁺ (B = −K'(0⁺)/ω² + O(ω⁻⁴) by parts), and the one of the rational fit below, so the
kernel and the fit assume the same tail. ``tail_exponent=None`` truncates at ω_N instead.

The fit: vector fitting, entry by entry
---------------------------------------
Each kept entry K_ij is fitted as a strictly proper rational function of s = iω in pole–
residue form, K̂_ij(s) = Σ_k r_k/(s − p_k) (real poles and complex-conjugate pairs), by
vector fitting (Gustavsen & Semlyen 1999): the poles are relocated by repeated linear least
squares of σ(s) K(s) ≈ (σ K)(s) with σ(s) = 1 + Σ c̃_k/(s − p_k), the new poles being the
zeros of σ, unstable ones reflected into the left half-plane; then the residues are one
linear least-squares problem with the poles fixed, subject to the linear constraint
K̂(s = 0) = −Σ r_k/p_k = 0 (Perez & Fossen 2008 impose the same zero). Why this
method:

* it fits A(ω) − A∞ and B(ω) directly, the BEM's own output, instead of a K(t) obtained by
  a truncated cosine transform (whose tail error would enter the fit), as Perez & Fossen
  (2008) argue for frequency-domain identification over Hankel/ERA realisation of K(t)
  (used by WEC-Sim and Kristiansen & Egeland 2003; Taghipour et al. 2008 compare both);
* it recovers a rational kernel exactly (to rounding) at its true order, and the order is
  the one free parameter, chosen by a stated error bound;
* stability is built in (reflected poles), and the residues enter linearly, so the zero at
  s = 0 and the passivity correction below are linear constraints on them.

The least-squares rows are weighted so that the residual is exactly the relative L2 error
the order criterion measures: real parts (B) by √q_k/‖B_ij‖, imaginary parts by
√q_k/(ω_k ‖A_ij − A∞_ij‖), q_k the trapezoid weights of the stored frequencies. The order
of an entry is the smallest n (1, 2, …, ``max_order``) for which both

    e_B = ‖B̂ − B‖ / ‖B‖   and   e_A = ‖Â − A‖ / ‖A − A∞‖     (L2 over the stored range)

are below ``tol`` (default 5 %).

Two stages. (1) Each entry is fitted to the stored data alone. If that fit is passive
(below), it is the result: nothing is assumed beyond the data, and a kernel that is
rational recovers exactly. (2) Otherwise the entries are fitted again with a tail prior:
least-squares points from ω_N to 4 ω_N continuing B and A − A∞ as ω⁻² from ω_N (the
decay `retardation_kernel` assumes), weighted like the data per unit frequency and left
out of the reported errors. Nothing else holds an entry-wise fit beyond ω_N, where the
nearly singular damping matrix of the BEM (the low-frequency sway–roll and surge–pitch
blocks are close to rank one) loses its definiteness at once, and the passivity correction
would then bend the fit inside the range. On the module box, stage 1 alone (corrected and
raised in order until within tol) needs 88 states and has lightly damped spurious poles
beyond ω_N (ζ ≈ 0.06 at 5.7 rad/s) and a K(t) up to 12 % (L2) off the kernel of B(ω);
stage 2 needs 72 states, its K(t) within 1–9 % of it. The passivity correction follows,
and an entry it takes beyond tol is refitted one order higher until all are within tol.

No maintained library does this: scipy has no rational
frequency-domain fitting; scikit-rf's `VectorFitting` fits microwave networks (S/Y/Z
parameters of an `skrf.Network`), enforces passivity only for scattering parameters
(singular values ≤ 1, not a positive-real impedance) and cannot impose K̂(0) = 0; python-
control has realisation and reduction tools but no frequency-domain fitting. The vector
fitting here is ~40 lines of numpy least squares.

Which entries
-------------
Radiation is reciprocal, K_ij = K_ji, so the data are symmetrised, (K + Kᵀ)/2, and entry
(i, j), i ≤ j, is fitted once and used for both places. An off-diagonal entry is kept when
max_ω |K_ij| ≥ ``negligible`` · √(max_ω |K_ii| · max_ω |K_jj|) (default 1 %: a coupling
whose largest value is 1 % of the geometric mean of its two diagonals moves neither
force by more than that), a diagonal entry when it is not identically zero. For a hull
symmetric about its centre plane this keeps the diagonal, surge–heave–pitch and sway–roll–
yaw, and drops the couplings between the two groups (zero up to BEM rounding, ~1e-8
relative for the module box); heave–pitch, roll–yaw and sway–yaw are small but kept when
the centre of mass is off mid-length.

Passivity
---------
The water can only absorb energy: for every velocity history the work of the memory force
is ≤ 0, i.e. the Hermitian part of K̂(iω) is positive semidefinite at every ω ≥ 0. With the
symmetric entry-wise fit, K̂(iω)ᴴ = conj K̂(iω)ᵀ = conj K̂(iω), so that part is the real
symmetric 6 × 6 matrix H(ω) = Re K̂(iω) = B̂(ω), whose diagonal Re K̂_ii ≥ 0 it contains.
`check_passivity` evaluates λ_min/λ_max of D H(ω) D (D = diag(1/√max|K_ii|), which leaves
the signs unchanged and puts all dofs on one scale) on a dense grid: 4000 log-spaced
points from ω_min/10³ to 10³ ω_max plus 41 points across each pole's resonance band
|Im p| ± 4 |Re p|, and the two asymptotes exactly: H(ω) → ω² Σ Re(r/p³) as ω → 0 (with
K̂(0) = 0) and H(ω) → −Σ Re(r p)/ω² = −C A B/ω² as ω → ∞; both coefficient matrices must
be PSD too. Passive: every ratio ≥ −1e-9.

`enforce_passivity` (Gustavsen & Semlyen 2001, residue perturbation) keeps the poles (so
stability) and changes the residues as little as the fit's own weighted error norm allows:
minimise Σ_ij ‖W_ij ΔK̂_ij‖² subject to uᵀ H(ω_v) u ≥ δ · tr(D H D)/n at the local minima
ω_v of every violation band (u each negative eigenvector of D H(ω_v) D, δ = 1e-3), the same
for the asymptotic matrices, and K̂(0) = 0. H is linear in the residues, so each such
constraint is a valid linear cut of the LMI H(ω_v) ⪰ 0; the cuts accumulate and the
quadratic programme (scipy SLSQP) is solved again from the unperturbed residues until the
grid check passes.

The Drake system
----------------
`Radiation` holds, for each hull, the realisation ẋ = A_r x + B_r u, y = C_r x of its
fit (one block of states per kept ordered entry (i, j); the pair (i, j), (j, i) shares the
fit but not the states, whose inputs differ), all hulls stacked in block matrices; the
derivative and output loops run over that block form in compiled O(n) kernels
(`compact_realisation`). The input u is the hull's V_B and the output y its memory force
in body axes at Bcm.

Partly wetted hulls: the module enters the water from the ramp, so the model must say what
the memory of a partly wetted or dry hull is. Eq. (18) scales the added mass by s = S/S0
(wetted area over its value at the reference state). Scaling only the output,
F = −s C_r x, leaves the states integrating the velocity while the hull is dry: on entry
the water would "remember" the slide down the ramp: a steady acceleration a in the air
comes in as the force −s (A(0) − A∞) a (as ∫ t K(t) dt = −(A(0) − A∞)), in heave
1.1e5 kg × 3 m/s² ≈ 3e5 N for the module box, which the water never felt; and a
time-varying s in front of a passive convolution can deliver energy. We therefore scale
both sides by √s (``wetting="split"``, the default):

    ẋ = A_r x + B_r √s V_B,   F_B = −√s C_r x,

which (1) equals eq. (18)'s scaling, F = −s ∫K V, while s is steady, (2) records no memory
while the hull is dry and lets it fade out of the force when the hull leaves the water, and
(3) stays passive for any s(t): the work −∫F·V dt = ∫ y · (√s V) dt ≥ 0, the passivity of
the fit from its input √s V to its output y. ``wetting="output"`` gives the plain
F = −s C_r x with unscaled input (for comparison; it has the flaws above).

The wrench F_B = [m_Bcm_B; f_B] is turned to W and its moment shifted to the body origin Bo
(`plant.ports.declare_force_outputs`). The derivatives and the output have no cache of their
own and read the context's state and inputs only, so the central-difference linearisation
of the Diagram (`stability.linearize`) sees the radiation states as any others.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from numba import njit
from scipy.linalg import block_diag, null_space
from scipy.optimize import minimize
from scipy.special import sici

from drake_launch.errors import DrakeLaunchError
from drake_launch.forces.effect import Effect
from drake_launch.forces.records import module_force_record

DOF_NAMES = ("roll", "pitch", "yaw", "surge", "sway", "heave")


# ---------------------------------------------------------------------------------------
# Kernel and frequency response from BEM coefficients
# ---------------------------------------------------------------------------------------


def _check_omega(omega) -> np.ndarray:
    omega = np.asarray(omega, float)
    if omega.ndim != 1 or omega.size < 2 or not np.all(np.isfinite(omega)) \
            or omega[0] <= 0.0 or np.any(np.diff(omega) <= 0.0):
        raise DrakeLaunchError(
            "radiation: the frequencies must be a 1-D array of at least two finite, positive, "
            "strictly increasing values [rad/s]")
    return omega


def _sinc(x):
    """sin(x)/x, 1 at 0."""
    return np.sinc(x / np.pi)


def retardation_kernel(omega, B, t, tail_exponent: float | None = 2.0) -> np.ndarray:
    """K(t) = (2/π) ∫₀^∞ B(ω) cos(ωt) dω (Cummins 1962) from sampled damping.

    Args:
        omega: (n,) frequencies [rad/s], positive, increasing.
        B: (n,) or (n, ...) damping at those frequencies (e.g. (n, 6, 6), body axes).
        t: (m,) times ≥ 0 [s].
        tail_exponent: 2 for B(ω) = B(ω_n) (ω_n/ω)² beyond ω_n, None to truncate there.

    Returns (m,) or (m, ...) K(t), same units as B per second.

    Quadrature (module docstring): B linear between samples and from B(0) = 0 to B(ω_1);
    for a segment [a, b] with slope σ, ∫ B cos ωt dω = [B sin ωt / t + σ cos ωt / t²]_a^b,
    written with sinc functions so that it is exact and continuous down to t = 0
    (where it is the trapezoid rule). The sin terms telescope to B_n sin(ω_n t)/t, and
    (cos bt − cos at)/t² = −((b² − a²)/2) sinc(mt) sinc(ht), m = (a + b)/2, h = (b − a)/2.
    Tail: ∫_{ω_n}^∞ B_n ω_n² cos ωt / ω² dω = B_n ω_n [cos ω_n t − ω_n t (π/2 − Si(ω_n t))].
    """
    omega = _check_omega(omega)
    B = np.asarray(B, float)
    t = np.asarray(t, float)
    if B.shape[0] != omega.size:
        raise DrakeLaunchError(f"radiation: B has {B.shape[0]} frequencies, omega {omega.size}")
    if t.ndim != 1 or np.any(t < 0.0) or not np.all(np.isfinite(t)):
        raise DrakeLaunchError("radiation: the times must be a 1-D array of finite values ≥ 0")
    if tail_exponent not in (None, 2, 2.0):
        raise DrakeLaunchError(
            f"radiation: tail_exponent must be 2 or None, not {tail_exponent!r}")
    w = np.concatenate([[0.0], omega])
    Bw = np.concatenate([np.zeros((1,) + B.shape[1:]), B])
    a, b = w[:-1], w[1:]
    slope = (Bw[1:] - Bw[:-1]) / (b - a).reshape((-1,) + (1,) * (B.ndim - 1))
    tt = t[:, None]
    seg = 0.5 * (b * b - a * a) * _sinc(0.5 * (a + b) * tt) * _sinc(0.5 * (b - a) * tt)
    wn, Bn = omega[-1], B[-1]
    edge = wn * _sinc(wn * t)
    if tail_exponent is None:
        tail = np.zeros_like(t)
    else:
        si, _ = sici(wn * t)
        tail = wn * (np.cos(wn * t) - wn * t * (0.5 * np.pi - si))
    integral = (np.multiply.outer(edge + tail, Bn)
                - np.tensordot(seg, slope, axes=(1, 0)))
    return (2.0 / np.pi) * integral


def frequency_response_from_coefficients(omega, A, B, A_inf) -> np.ndarray:
    """K(iω) = B(ω) + iω [A(ω) − A∞] (Ogilvie 1964) of (n, 6, 6) BEM coefficients."""
    omega = _check_omega(omega)
    A, B, A_inf = np.asarray(A, float), np.asarray(B, float), np.asarray(A_inf, float)
    if A.shape != B.shape or A.shape[0] != omega.size or A.shape[1:] != A_inf.shape:
        raise DrakeLaunchError(
            f"radiation: shapes A {A.shape}, B {B.shape}, A_inf {A_inf.shape} do not agree "
            f"with {omega.size} frequencies")
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B)) and np.all(np.isfinite(A_inf))):
        raise DrakeLaunchError("radiation: A, B and A_inf must be finite (no NaN or inf; "
                               "leave ω = 0 and ω = ∞ out of the frequencies, give A∞ apart)")
    return B + 1j * omega[:, None, None] * (A - A_inf)


# ---------------------------------------------------------------------------------------
# Pole–residue models of one entry
# ---------------------------------------------------------------------------------------


def _terms(poles):
    """Basis of the real coefficients of a pole set: per column, the (pole, weight) pairs of
    φ(s) = Σ w/(s − p). A real pole a gives 1/(s − a); a pair p, p̄ (p stored with Im p > 0)
    gives 1/(s − p) + 1/(s − p̄) and i/(s − p) − i/(s − p̄), whose coefficients are Re r
    and Im r of the residue r at p."""
    cols = []
    for p in poles:
        if p.imag == 0.0:
            cols.append(((p, 1.0),))
        else:
            q = np.conj(p)
            cols.append(((p, 1.0), (q, 1.0)))
            cols.append(((p, 1j), (q, -1j)))
    return cols


def _basis(s, poles) -> np.ndarray:
    """(len(s), order) complex: the basis functions at the points s."""
    s = np.asarray(s, complex)
    return np.stack([sum(w / (s - p) for p, w in col) for col in _terms(poles)], axis=1)


def _basis_limits(poles):
    """(3, order): per basis function, φ(0), the ω² coefficient of Re φ(iω) as ω → 0 and the
    ω⁻² coefficient as ω → ∞ (module docstring)."""
    out = np.zeros((3, sum(1 if p.imag == 0 else 2 for p in poles)))
    for k, col in enumerate(_terms(poles)):
        out[0, k] = np.real(sum(-w / p for p, w in col))
        out[1, k] = np.real(sum(w / p ** 3 for p, w in col))
        out[2, k] = np.real(sum(-w * p for p, w in col))
    return out


def _realisation(poles, coeffs):
    """(A, b, c) real: block-diagonal A (a real pole a → [a]; a pair σ ± iβ →
    [[σ, β], [−β, σ]]), b = 1 or (2, 0), c = r or (Re r, Im r), so that
    c (sI − A)⁻¹ b = Σ r/(s − p) over the poles and their conjugates."""
    blocks, b = [], []
    for p in poles:
        if p.imag == 0.0:
            blocks.append(np.array([[p.real]]))
            b.append(1.0)
        else:
            blocks.append(np.array([[p.real, p.imag], [-p.imag, p.real]]))
            b += [2.0, 0.0]
    return block_diag(*blocks), np.array(b), np.asarray(coeffs, float)


def _canonical_poles(z, floor):
    """Poles of a real system: stable (Re p ≤ −floor, unstable ones reflected), each
    conjugate pair once with Im p > 0, real poles with Im p = 0, sorted by |p|."""
    z = np.asarray(z, complex)
    re = -np.maximum(np.abs(z.real), floor)
    im = z.imag
    real = np.abs(im) <= 1e-9 * np.abs(z)
    poles = np.concatenate([re[real] + 0j, re[~real & (im > 0)] + 1j * im[~real & (im > 0)]])
    return poles[np.argsort(np.abs(poles))]


def _initial_poles(order, w_lo, w_hi):
    """Start of the pole relocation: complex pairs −β/10 ± iβ with β log-spaced over the
    stored range (a smooth, broad-band response: the heavily damped start converges in a
    few iterations), and one real pole at −√(ω_lo ω_hi) for an odd order."""
    n_pair = order // 2
    beta = np.geomspace(w_lo, w_hi, n_pair) if n_pair > 1 else np.array([np.sqrt(w_lo * w_hi)])
    poles = list(-beta[:n_pair] / 10.0 + 1j * beta[:n_pair])
    if order % 2:
        poles.append(-np.sqrt(w_lo * w_hi) + 0j)
    return np.array(poles, complex)


def _weighted_rows(Phi, wr, wi):
    """Real least-squares rows of the complex equations Phi c ≈ f, weighted."""
    return np.vstack([wr[:, None] * Phi.real, wi[:, None] * Phi.imag])


def vector_fit(omega, K, order, weights_re, weights_im, n_iter: int = 30,
               zero_at_origin: bool = True, band=None):
    """(poles, coefficients) of K̂(s) = Σ r/(s − p) fitted to K(iω) (module docstring).

    Args:
        omega: (n,) frequencies; K: (n,) complex response.
        order: number of poles (conjugates counted).
        weights_re, weights_im: (n,) weights of the real and imaginary residuals.
        zero_at_origin: impose K̂(0) = 0.
        band: (ω_lo, ω_hi) of the starting poles (default: the range of omega).

    Returns the poles (a pair once, Im > 0) and the real coefficients of `_terms`.
    """
    s = 1j * np.asarray(omega, float)
    K = np.asarray(K, complex)
    floor = 1e-6 * omega[0]
    poles = _initial_poles(order, *(band or (omega[0], omega[-1])))
    rhs = np.concatenate([weights_re * K.real, weights_im * K.imag])
    for _ in range(n_iter):
        Phi = _basis(s, poles)
        rows = _weighted_rows(np.hstack([Phi, -K[:, None] * Phi]), weights_re, weights_im)
        scale = np.linalg.norm(rows, axis=0)
        scale[scale == 0.0] = 1.0
        x = np.linalg.lstsq(rows / scale, rhs, rcond=None)[0] / scale
        Lam, b, _ = _realisation(poles, np.zeros(order))
        new = _canonical_poles(np.linalg.eigvals(Lam - np.outer(b, x[order:])), floor)
        done = new.size == poles.size and np.allclose(np.sort_complex(new),
                                                      np.sort_complex(poles), rtol=1e-12)
        poles = new
        if done:
            break
    return poles, _fit_residues(s, K, poles, weights_re, weights_im, zero_at_origin)


def _fit_residues(s, K, poles, wr, wi, zero_at_origin):
    """Coefficients of fixed poles by weighted least squares, with K̂(0) = 0 if asked."""
    rows = _weighted_rows(_basis(s, poles), wr, wi)
    rhs = np.concatenate([wr * K.real, wi * K.imag])
    if zero_at_origin:
        Z = null_space(_basis_limits(poles)[0][None, :])
    else:
        Z = np.eye(rows.shape[1])
    M = rows @ Z
    scale = np.linalg.norm(M, axis=0)
    scale[scale == 0.0] = 1.0
    z = np.linalg.lstsq(M / scale, rhs, rcond=None)[0] / scale
    return Z @ z


def _trapezoid_weights(omega):
    d = np.diff(omega)
    q = np.zeros_like(omega)
    q[:-1] += d / 2
    q[1:] += d / 2
    return q


def _norm(x, q):
    return float(np.sqrt(np.sum(q * np.abs(x) ** 2)))


# ---------------------------------------------------------------------------------------
# Fit results
# ---------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class RadiationEntry:
    """Fit of one entry K_ij = K_ji (i ≤ j, Drake dof order) in pole–residue form.

    Attributes:
        i, j: the dofs.
        poles: (n_p,) complex, a conjugate pair once (Im > 0), real poles with Im = 0.
        coeffs: (order,) real coefficients of the basis (`_terms`): r of a real pole,
            (Re r, Im r) of a pair.
        error_B, error_A: relative L2 errors of B̂ and Â − A∞ over the stored range.
    """

    i: int
    j: int
    poles: np.ndarray
    coeffs: np.ndarray
    error_B: float
    error_A: float

    @property
    def order(self) -> int:
        return int(self.coeffs.size)

    @property
    def error(self) -> float:
        return max(self.error_B, self.error_A)

    @property
    def residues(self) -> np.ndarray:
        """(n_p,) complex residue at each pole (its conjugate has the conjugate one)."""
        out, k = np.zeros(self.poles.size, complex), 0
        for m, p in enumerate(self.poles):
            if p.imag == 0.0:
                out[m] = self.coeffs[k]
                k += 1
            else:
                out[m] = self.coeffs[k] + 1j * self.coeffs[k + 1]
                k += 2
        return out

    def _all_poles(self):
        pair = self.poles.imag != 0.0
        r = self.residues
        return (np.concatenate([self.poles, np.conj(self.poles[pair])]),
                np.concatenate([r, np.conj(r[pair])]))

    def response(self, omega) -> np.ndarray:
        """(n,) K̂_ij(iω) = Σ r/(iω − p) over the poles and their conjugates."""
        p, r = self._all_poles()
        # An elementwise sum, not a complex matrix product: OpenBLAS's threaded zgemv is
        # slow on a loaded machine for these thin (n, 2-16) matrices.
        return (r / (1j * np.asarray(omega, float)[:, None] - p[None, :])).sum(axis=1)

    def kernel(self, t) -> np.ndarray:
        """(m,) K̂_ij(t) = Σ r e^{pt} over the poles and their conjugates."""
        p, r = self._all_poles()
        return np.real((r * np.exp(np.asarray(t, float)[:, None] * p[None, :])).sum(axis=1))

    def realisation(self):
        """(A, b, c): real state-space form, K̂_ij(s) = c (sI − A)⁻¹ b."""
        return _realisation(self.poles, self.coeffs)

    def replace_coeffs(self, coeffs, error_B, error_A) -> RadiationEntry:
        return dataclasses.replace(self, coeffs=np.asarray(coeffs, float),
                                   error_B=float(error_B), error_A=float(error_A))


@dataclasses.dataclass(frozen=True)
class PassivityCheck:
    """Result of `check_passivity` (module docstring).

    Attributes:
        passive: all of the below ≥ −1e-9 (rounding).
        margin: min over the grid of λ_min/λ_max of D Re K̂(iω) D (D scales each dof by
            its largest |K_ii|; the dropped dofs left out): ≥ 0 passive, the distance
            from losing definiteness relative to the largest damping at that frequency.
        omega_worst: where that minimum is [rad/s].
        low_frequency, high_frequency: the same ratio of the asymptotic matrices L and H∞.
        omega, lambda_min: the grid and the ratio on it.
    """

    passive: bool
    margin: float
    omega_worst: float
    low_frequency: float
    high_frequency: float
    omega: np.ndarray
    lambda_min: np.ndarray


@dataclasses.dataclass(frozen=True)
class RadiationFit:
    """State-space fit of a hull's radiation kernel (module docstring).

    Attributes:
        entries: the kept entries (i ≤ j), each with its own poles and order.
        dof_scale: (6,) max_ω |K_ii(iω)| of the data (the passivity check's scaling).
        omega, K_data: the stored frequencies and the symmetrised K(iω) that was fitted.
        A_inf: (6, 6) the infinite-frequency added mass (for `added_mass`).
        tol: the error bound the orders were chosen by.
        tail_prior: whether the entries were fitted with the ω⁻² tail prior (stage 2).
        passivity_enforced: whether `enforce_passivity` changed the residues.
    """

    entries: tuple
    dof_scale: np.ndarray
    omega: np.ndarray
    K_data: np.ndarray
    A_inf: np.ndarray
    tol: float
    tail_prior: bool = False
    passivity_enforced: bool = False

    @property
    def orders(self) -> np.ndarray:
        """(6, 6) int: order of each entry (0 where dropped), symmetric."""
        out = np.zeros((6, 6), int)
        for e in self.entries:
            out[e.i, e.j] = out[e.j, e.i] = e.order
        return out

    @property
    def errors(self) -> np.ndarray:
        """(6, 6, 2): (e_B, e_A) of each entry (NaN where dropped)."""
        out = np.full((6, 6, 2), np.nan)
        for e in self.entries:
            out[e.i, e.j] = out[e.j, e.i] = (e.error_B, e.error_A)
        return out

    @property
    def within_tol(self) -> bool:
        return all(e.error <= self.tol for e in self.entries)

    @functools.cached_property
    def state_space(self):
        """(A_r, B_r, C_r): block-diagonal realisation, K̂(s) = C_r (sI − A_r)⁻¹ B_r,
        input V_B (6), output the 6 force components; one block per ordered entry."""
        blocks, Bs, Cs = [], [], []
        for e in self.entries:
            A, b, c = e.realisation()
            for out, inp in [(e.i, e.j)] + ([(e.j, e.i)] if e.i != e.j else []):
                blocks.append(A)
                Bc = np.zeros((b.size, 6))
                Bc[:, inp] = b
                Cc = np.zeros((6, c.size))
                Cc[out] = c
                Bs.append(Bc)
                Cs.append(Cc)
        return block_diag(*blocks), np.vstack(Bs), np.hstack(Cs)

    @property
    def n_states(self) -> int:
        return int(self.state_space[0].shape[0])

    @property
    def eigenvalues(self) -> np.ndarray:
        return np.concatenate([np.concatenate([e.poles, np.conj(e.poles[e.poles.imag != 0])])
                               for e in self.entries])

    @property
    def is_stable(self) -> bool:
        return bool(np.all(self.eigenvalues.real < 0.0))

    def frequency_response(self, omega) -> np.ndarray:
        """(n, 6, 6) K̂(iω)."""
        omega = np.asarray(omega, float)
        out = np.zeros((omega.size, 6, 6), complex)
        for e in self.entries:
            r = e.response(omega)
            out[:, e.i, e.j] = r
            out[:, e.j, e.i] = r
        return out

    def kernel(self, t) -> np.ndarray:
        """(m, 6, 6) K̂(t) = C_r exp(A_r t) B_r."""
        t = np.asarray(t, float)
        out = np.zeros((t.size, 6, 6))
        for e in self.entries:
            k = e.kernel(t)
            out[:, e.i, e.j] = k
            out[:, e.j, e.i] = k
        return out

    def damping(self, omega) -> np.ndarray:
        """(n, 6, 6) B̂(ω) = Re K̂(iω)."""
        return self.frequency_response(omega).real

    def added_mass(self, omega) -> np.ndarray:
        """(n, 6, 6) Â(ω) = A∞ + Im K̂(iω)/ω."""
        omega = np.asarray(omega, float)
        return self.A_inf + self.frequency_response(omega).imag / omega[:, None, None]

    def summary(self) -> str:
        """One line per entry: dofs, order, e_B, e_A."""
        lines = [f"{DOF_NAMES[e.i]}-{DOF_NAMES[e.j]}: order {e.order}, "
                 f"e_B {e.error_B:.2%}, e_A {e.error_A:.2%}" for e in self.entries]
        return "\n".join(lines + [f"states: {self.n_states}"])


def select_entries(K, negligible: float = 1e-2) -> list[tuple[int, int]]:
    """(i, j), i ≤ j, of the entries of (n, 6, 6) K(iω) that are not negligible (module
    docstring: max |K_ij| ≥ negligible √(max |K_ii| max |K_jj|))."""
    peak = np.abs(K).max(axis=0)
    d = np.diag(peak)
    keep = []
    for i in range(6):
        for j in range(i, 6):
            if i == j:
                ok = d[i] > 0.0
            else:
                ok = d[i] > 0.0 and d[j] > 0.0 and peak[i, j] >= negligible * np.sqrt(d[i] * d[j])
            if ok:
                keep.append((i, j))
    return keep


def _entry_weights(omega, K):
    """Row weights that make the weighted residual² = e_B² + e_A² (module docstring)."""
    q = _trapezoid_weights(omega)
    nB = _norm(K.real, q)
    nA = _norm(K.imag / omega, q)
    wr = np.sqrt(q) / nB if nB > 0 else np.zeros_like(q)
    wi = np.sqrt(q) / (omega * nA) if nA > 0 else np.zeros_like(q)
    return wr, wi


TAIL_FACTOR = 4.0
TAIL_POINTS = 24


def _fit_data(omega, K, tail: bool):
    """(ω, K, w_re, w_im) of the least squares of one entry: the stored range weighted as
    `_entry_weights`; with ``tail``, also the tail prior beyond it, up to TAIL_FACTOR ω_N:
    the decay that `retardation_kernel` assumes, B and A − A∞ ∝ ω⁻² (K = (ω_N/ω)² Re K_N
    + i (ω_N/ω) Im K_N), with the same weights per unit frequency. The tail does not enter
    the reported errors (module docstring: when it is used)."""
    wr, wi = _entry_weights(omega, K)
    if not tail:
        return omega, K, wr, wi
    wn = omega[-1]
    wt = np.geomspace(wn, TAIL_FACTOR * wn, TAIL_POINTS + 1)
    qt = _trapezoid_weights(wt)[1:]
    wt = wt[1:]
    Kt = (wn / wt) ** 2 * K[-1].real + 1j * (wn / wt) * K[-1].imag
    q_n = np.sqrt(_trapezoid_weights(omega)[-1])
    scale_r, scale_i = wr[-1] / q_n, wi[-1] * wn / q_n  # 1/‖B‖, 1/‖A − A∞‖
    return (np.concatenate([omega, wt]), np.concatenate([K, Kt]),
            np.concatenate([wr, np.sqrt(qt) * scale_r]),
            np.concatenate([wi, np.sqrt(qt) * scale_i / wt]))


def _entry_errors(omega, K, Khat):
    q = _trapezoid_weights(omega)
    nB, nA = _norm(K.real, q), _norm(K.imag / omega, q)
    eB = _norm(Khat.real - K.real, q) / nB if nB > 0 else 0.0
    eA = _norm((Khat.imag - K.imag) / omega, q) / nA if nA > 0 else 0.0
    return eB, eA


def fit_entry(omega, K, i, j, tol: float = 0.05, max_order: int = 16,
              zero_at_origin: bool = True, min_order: int = 1,
              tail: bool = False) -> RadiationEntry:
    """Fit one entry (module docstring): the smallest order min_order..max_order whose
    e_B and e_A are both ≤ tol, or the best one tried if none is; ``tail``: with the tail
    prior of `_fit_data`."""
    omega = _check_omega(omega)
    K = np.asarray(K, complex)
    we, Ke, wr, wi = _fit_data(omega, K, tail)
    best = None
    for order in range(min_order, max_order + 1):
        poles, coeffs = vector_fit(we, Ke, order, wr, wi, zero_at_origin=zero_at_origin,
                                   band=(omega[0], omega[-1]))
        eB, eA = _entry_errors(omega, K, _basis(1j * omega, poles) @ coeffs)
        entry = RadiationEntry(i, j, poles, coeffs, eB, eA)
        if best is None or entry.error < best.error:
            best = entry
        if entry.error <= tol:
            return entry
    return best


def fit_radiation(omega, A, B, A_inf, tol: float = 0.05, max_order: int = 16,
                  negligible: float = 1e-2, zero_at_origin: bool = True,
                  passive: bool = True, strict: bool = True) -> RadiationFit:
    """State-space fit of the radiation kernel of one hull (module docstring).

    Args:
        omega: (n,) frequencies [rad/s]; A, B: (n, 6, 6) added mass and damping; A_inf:
            (6, 6); all in body axes about the centre of mass, Drake order.
        tol: bound on each kept entry's relative L2 errors of B and A − A∞.
        max_order: largest order tried per entry.
        negligible: threshold of `select_entries`.
        zero_at_origin: impose K̂(0) = 0.
        passive: enforce passivity when the raw fit violates it.
        strict: raise DrakeLaunchError when an entry misses tol at max_order (else the
            result says so through ``within_tol``).
    """
    omega = _check_omega(omega)
    K = frequency_response_from_coefficients(omega, A, B, A_inf)
    K = 0.5 * (K + K.transpose(0, 2, 1))
    keep = select_entries(K, negligible)
    scale = np.abs(np.diagonal(K, axis1=1, axis2=2)).max(axis=0)

    def fit_all(tail, orders=None):
        orders = orders or {}
        return tuple(fit_entry(omega, K[:, i, j], i, j, tol, max_order, zero_at_origin,
                               min_order=orders.get((i, j), 1), tail=tail) for i, j in keep)

    fit = RadiationFit(fit_all(False), scale, omega, K, np.asarray(A_inf, float), float(tol))
    if passive and not check_passivity(fit).passive:
        # Stage 2 (module docstring): the tail prior, then the passivity correction; an
        # entry the correction takes beyond tol is refitted one order higher (more freedom
        # for the same correction) and the whole corrected again, until every entry is
        # within tol or at max_order.
        orders = {}
        while True:
            fit = RadiationFit(fit_all(True, orders), scale, omega, K,
                               np.asarray(A_inf, float), float(tol), tail_prior=True)
            fixed = enforce_passivity(fit, zero_at_origin=zero_at_origin)
            worse = [e for e in fixed.entries if e.error > tol and e.order < max_order]
            if not worse:
                fit = fixed
                break
            orders = {(e.i, e.j): e.order for e in fit.entries}
            orders.update({(e.i, e.j): e.order + 1 for e in worse})
    if strict:
        for e in fit.entries:
            if e.error > tol:
                raise DrakeLaunchError(
                    f"radiation: the {DOF_NAMES[e.i]}-{DOF_NAMES[e.j]} entry cannot be fitted "
                    f"within {tol:.3g} up to order {max_order} (best {e.error:.3g} at order "
                    f"{e.order}{', passive' if passive else ''}); raise max_order or tol")
    return fit


# ---------------------------------------------------------------------------------------
# Passivity
# ---------------------------------------------------------------------------------------

_ATOL = 1e-9
_DELTA = 1e-3


def passivity_grid(fit: RadiationFit) -> np.ndarray:
    """Dense check grid over (0, ∞) (module docstring)."""
    lo, hi = fit.omega[0] * 1e-3, fit.omega[-1] * 1e3
    grid = [np.geomspace(lo, hi, 4000)]
    for e in fit.entries:
        for p in e.poles:
            b, a = abs(p.imag), abs(p.real)
            grid.append(b + a * np.linspace(-4.0, 4.0, 41))
    g = np.unique(np.concatenate(grid))
    return g[g > 0.0]


def _dof_weights(fit):
    scale = np.asarray(fit.dof_scale, float)
    return np.where(scale > 0, 1.0 / np.sqrt(np.where(scale > 0, scale, 1.0)), 0.0)


def _asymptotes(fit):
    """(L, H∞): 6 × 6 coefficient matrices of Re K̂ ~ ω² L (ω → 0), ~ H∞/ω² (ω → ∞)."""
    L, H = np.zeros((6, 6)), np.zeros((6, 6))
    for e in fit.entries:
        lim = _basis_limits(e.poles) @ e.coeffs
        L[e.i, e.j] = L[e.j, e.i] = lim[1]
        H[e.i, e.j] = H[e.j, e.i] = lim[2]
    return L, H


def _relative_lambda_min(M, kept):
    """λ_min/λ_max of the kept dofs' block of each symmetric matrix in M (..., 6, 6); 0
    where λ_max ≤ 0 (a zero matrix)."""
    lam = np.linalg.eigvalsh(M[..., kept[:, None], kept[None, :]])
    top = np.max(np.abs(lam), axis=-1)
    return np.where(top > 0.0, lam[..., 0] / np.where(top > 0.0, top, 1.0), 0.0)


def check_passivity(fit: RadiationFit, omega=None) -> PassivityCheck:
    """Whether Re K̂(iω) is PSD for all ω ≥ 0 (module docstring); ``omega`` overrides the
    grid of `passivity_grid`."""
    grid = passivity_grid(fit) if omega is None else np.asarray(omega, float)
    d = _dof_weights(fit)
    kept = np.flatnonzero(d > 0)
    dd = np.outer(d, d)
    rel = _relative_lambda_min(fit.damping(grid) * dd, kept)
    k = int(np.argmin(rel))
    L, Hinf = _asymptotes(fit)
    low = float(_relative_lambda_min(L * dd, kept))
    high = float(_relative_lambda_min(Hinf * dd, kept))
    passive = bool(rel[k] >= -_ATOL and low >= -_ATOL and high >= -_ATOL)
    return PassivityCheck(passive, float(rel[k]), float(grid[k]), low, high, grid, rel)


def _violation_points(grid, lam, target):
    """Indices of the local minima of λ_min within each band where λ_min < target."""
    bad = lam < target
    if not bad.any():
        return np.zeros(0, int)
    idx = np.flatnonzero(bad)
    bands = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
    return np.array([b[np.argmin(lam[b])] for b in bands], int)


def enforce_passivity(fit: RadiationFit, zero_at_origin: bool = True,
                      max_iter: int = 30) -> RadiationFit:
    """The fit with residues changed, poles kept, so that `check_passivity` passes
    (module docstring: cutting planes of the LMI, weighted least change, scipy SLSQP).
    A fit that passes already is returned as it is. Raises DrakeLaunchError if the
    correction does not converge in ``max_iter`` rounds."""
    if check_passivity(fit).passive:
        return fit
    omega = fit.omega
    d = _dof_weights(fit)
    kept = np.flatnonzero(d > 0)
    dd = np.outer(d, d)
    n_kept = max(1, kept.size)
    entries = list(fit.entries)
    offsets = np.concatenate([[0], np.cumsum([e.order for e in entries])])
    c0 = np.concatenate([e.coeffs for e in entries])
    # Objective Σ ‖W_e Δc_e‖² (the fit's own weighted rows, tail included) = ‖y‖² with
    # y_e = T_e Δc_e, T_e the triangular factor of a QR of W_e.
    T_inv = []
    for e in entries:
        we, _, wr, wi = _fit_data(omega, fit.K_data[:, e.i, e.j], fit.tail_prior)
        T_inv.append(np.linalg.inv(np.linalg.qr(
            _weighted_rows(_basis(1j * we, e.poles), wr, wi), mode="r")))
    Tinv = block_diag(*T_inv)
    if zero_at_origin:  # keep K̂(0) = 0: Σ_e φ_e(0)·Δc_e = 0 for each entry
        E = block_diag(*[_basis_limits(e.poles)[0][None, :] for e in entries]) @ Tinv
    else:
        E = np.zeros((0, c0.size))

    def add_cuts(M, rows, G, h):
        """Cuts uᵀ D H(c) D u ≥ δ tr(D H D)/n for each eigenvector u of the symmetric
        D M D (kept dofs) below that bound; rows[e]: the linear map c_e → M_ij."""
        lam, U = np.linalg.eigh(M[np.ix_(kept, kept)])
        target = _DELTA * max(np.trace(M[np.ix_(kept, kept)]), 0.0) / n_kept
        for m in np.flatnonzero(lam < target):
            u = np.zeros(6)
            u[kept] = U[:, m]
            G.append(np.concatenate([
                (1.0 if e.i == e.j else 2.0) * d[e.i] * d[e.j] * u[e.i] * u[e.j] * r
                for e, r in zip(entries, rows, strict=True)]))
            h.append(target)

    G, h = [], []
    current = fit
    for _ in range(max_iter):
        chk = check_passivity(current)
        if chk.passive:
            return current
        Hs = current.damping(chk.omega) * dd
        lam = np.linalg.eigvalsh(Hs[:, kept[:, None], kept[None, :]])[:, 0]
        bound = _DELTA * np.maximum(np.trace(Hs, axis1=1, axis2=2), 0.0) / n_kept
        for k in _violation_points(chk.omega, lam - bound, 0.0):
            w_k = np.array([chk.omega[k]])
            add_cuts(Hs[k], [_basis(1j * w_k, e.poles)[0].real for e in entries], G, h)
        for which, M in zip((1, 2), _asymptotes(current), strict=True):
            add_cuts(M * dd, [_basis_limits(e.poles)[which] for e in entries], G, h)
        Gm = np.array(G) @ Tinv
        hv = np.array(h) - np.array(G) @ c0
        cons = [{"type": "ineq", "fun": lambda y, Gm=Gm, hv=hv: Gm @ y - hv,
                 "jac": lambda y, Gm=Gm: Gm}]
        if E.shape[0]:
            cons.append({"type": "eq", "fun": lambda y: E @ y, "jac": lambda y: E})
        res = minimize(lambda y: float(y @ y), np.zeros(c0.size), jac=lambda y: 2.0 * y,
                       constraints=cons, method="SLSQP",
                       options={"maxiter": 500, "ftol": 1e-14})
        c = c0 + Tinv @ res.x
        new = []
        for e, a, b in zip(entries, offsets[:-1], offsets[1:], strict=True):
            eB, eA = _entry_errors(omega, fit.K_data[:, e.i, e.j],
                                   _basis(1j * omega, e.poles) @ c[a:b])
            new.append(e.replace_coeffs(c[a:b], eB, eA))
        current = dataclasses.replace(fit, entries=tuple(new), passivity_enforced=True)
    chk = check_passivity(current)
    if chk.passive:
        return current
    raise DrakeLaunchError(
        f"radiation: passivity enforcement did not converge in {max_iter} rounds "
        f"(margin {chk.margin:.3g} at {chk.omega_worst:.3g} rad/s)")


# ---------------------------------------------------------------------------------------
# The Drake system
# ---------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class RadiationHull:
    """One hull's radiation memory: its body, centre of mass in B, reference wetted area
    S0 [m²], the index of its area in `wetted_area`, and its fit."""

    name: str
    body_index: int
    p_BoBcm_B: np.ndarray
    S0: float
    area_index: int
    fit: RadiationFit


WETTING = ("split", "output")


@njit(cache=True)
def _input_kernel(R, w, v, p_cm, g):
    """(6 nh,) g_k V_B,k of each hull k: V_B = [R_WBᵀ ω; R_WBᵀ v_Bo + ω_B × p_BoBcm_B] (body
    axes, at Bcm) from the world-frame ω_WB, v_WBo."""
    nh = R.shape[0]
    u = np.empty(6 * nh)
    for k in range(nh):
        wb = R[k].T @ w[k]
        vb = R[k].T @ v[k]
        p = p_cm[k]
        vb[0] += wb[1] * p[2] - wb[2] * p[1]
        vb[1] += wb[2] * p[0] - wb[0] * p[2]
        vb[2] += wb[0] * p[1] - wb[1] * p[0]
        u[6 * k:6 * k + 3] = g[k] * wb
        u[6 * k + 3:6 * k + 6] = g[k] * vb
    return u


@njit(cache=True)
def _derivative_kernel(x, R, w, v, p_cm, g, diag, off, partner, b, inp):
    """ẋ = A_r x + B_r u, u = g V_B (`_input_kernel`), with A_r, B_r in the compact form of
    `compact_realisation`: ẋ_k = a_kk x_k + a_k,partner x_partner + b_k u_inp(k)."""
    u = _input_kernel(R, w, v, p_cm, g)
    xd = np.empty(x.size)
    for k in range(x.size):
        xd[k] = diag[k] * x[k] + off[k] * x[partner[k]] + b[k] * u[inp[k]]
    return xd


@njit(cache=True)
def _output_kernel(x, c, out, n_out):
    """y = C_r x in the compact form: y_out(k) += c_k x_k."""
    y = np.zeros(n_out)
    for k in range(x.size):
        y[out[k]] += c[k] * x[k]
    return y


@njit(cache=True)
def _wrench_kernel(R, x, c, out, p_cm, g):
    """(nh, 6) [m_Bo; f] in W of F_B = −g_k y_k ([m_Bcm_B; f_B], y = C_r x): turned by R_WB,
    the moment shifted to Bo, m_Bo = m_Bcm + (R p_BoBcm_B) × f."""
    nh = R.shape[0]
    y = _output_kernel(x, c, out, 6 * nh)
    res = np.empty((nh, 6))
    for k in range(nh):
        m = -g[k] * (R[k] @ y[6 * k:6 * k + 3])
        f = -g[k] * (R[k] @ y[6 * k + 3:6 * k + 6])
        r = R[k] @ p_cm[k]
        res[k, 0] = m[0] + r[1] * f[2] - r[2] * f[1]
        res[k, 1] = m[1] + r[2] * f[0] - r[0] * f[2]
        res[k, 2] = m[2] + r[0] * f[1] - r[1] * f[0]
        res[k, 3:] = f
    return res


def compact_realisation(A, B, C):
    """(diag, off, partner, b, inp, c, out) of a block-diagonal realisation with 1 × 1 and
    2 × 2 blocks, one input per state row and one output per state column (the form of
    `RadiationFit.state_space`, stacked over hulls): the derivative and output loops are
    then O(n) instead of dense products. (Dense A_r x costs ~5 µs alone and, through
    OpenBLAS's threads on a loaded 2-core machine, up to ~300 µs.) Raises if the matrices
    are not of that form."""
    n = A.shape[0]
    diag = np.diag(A).copy()
    offd = A - np.diag(diag)
    partner = np.arange(n)
    nz = np.abs(offd) > 0
    if np.any(nz.sum(axis=1) > 1) or np.any((np.abs(B) > 0).sum(axis=1) > 1) \
            or np.any((np.abs(C) > 0).sum(axis=0) > 1):
        raise DrakeLaunchError("radiation: the realisation is not in block-diagonal form")
    rows, cols = np.nonzero(nz)
    partner[rows] = cols
    off = offd[np.arange(n), partner]
    inp = np.argmax(np.abs(B), axis=1)
    b = B[np.arange(n), inp]
    out = np.argmax(np.abs(C), axis=0)
    c = C[out, np.arange(n)]
    return diag, off, partner, b, inp, c, out


@dataclasses.dataclass(frozen=True)
class RadiationSpec:
    """The hulls' fits and the wetting rule (`Radiation`)."""

    hulls: tuple
    wetting: str = "split"


class RadiationFitWarning(UserWarning):
    """A hull's radiation fit is used although an entry misses the tolerance asked."""


def cached_fit(coeffs, tol: float = 0.05, max_order: int = 16) -> RadiationFit:
    """`fit_radiation` of a hull's `bem.BemCoefficients`, kept in the cache folder
    (`drake_launch.cache`, folder `radiation`) under the coefficients' key and the fit's
    parameters: a fit takes seconds, a launch needs it at every build.

    An entry that misses ``tol`` up to ``max_order`` keeps the fit the search ends with (the
    best order tried; after a passivity correction, the one at ``max_order``;
    ``within_tol`` is then false, and the caller says so): both bounds are the user's, and
    the fit is still stable and passive, so the memory force cannot add energy. A fit that
    is not both is refused (DrakeLaunchError)."""
    import hashlib
    import pickle

    from drake_launch.cache import cache_dir

    tag = hashlib.sha256(f"{coeffs.key}|{tol!r}|{max_order!r}|{FIT_VERSION}".encode())
    path = cache_dir("radiation") / f"{coeffs.name}-{tag.hexdigest()[:20]}.pickle"
    if path.is_file():
        try:
            with open(path, "rb") as f:
                stored = pickle.load(f)  # noqa: S301 - our own cache file, keyed by content
            if isinstance(stored, RadiationFit):
                return stored
        except Exception:  # a damaged or foreign file: fit again and replace it
            pass
    fit = fit_radiation(coeffs.omega, coeffs.A, coeffs.B, coeffs.A_inf, tol=tol,
                        max_order=max_order, strict=False)
    if not (fit.is_stable and check_passivity(fit).passive):
        raise DrakeLaunchError(f"radiation: the fit of the {coeffs.name} hull's BEM data is "
                               "not stable and passive; change hydrodynamics."
                               "radiation_tolerance or radiation_max_order")
    import os
    import tempfile

    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=path.parent)
    with os.fdopen(fd, "wb") as f:
        pickle.dump(fit, f)
    os.replace(tmp, path)
    return fit


#: Bump when the fit's algorithm changes, so that cached fits are not reused. 2: fits that
#: miss the tolerance are kept (an older checkout sharing the cache must not load them).
FIT_VERSION = 2


#: Scale of the memory's states in the Diagram, x' = c x. Drake's error control weighs
#: every continuous state alike, in its own units (pydrake exposes no state weights), so
#: the fitted states (up to ~6 in scenario 1 with BEM) would set the step size themselves
#: although their only effect, the force C_r x, is already controlled through the motion
#: it changes: scenario 1 with BEM took 285 steps at the default accuracy with c = 1 and
#: takes 248 with c = 1e-2 (as with 1e-4: the states are then below the control's
#: resolution), the launch's figures moving by less than 0.6 % (the peak contact force,
#: a sharp peak sampled at the steps; water entry by 1e-11 s). Linearisations and modes
#: do not depend on it (a similarity transform).
STATE_SCALE = 1e-2


class Radiation(Effect):
    """Radiation memory force of each hull, an effect with continuous states (module
    docstring).

    Reads: the hulls' poses and velocities, the `WettedSurface` result's wetted areas.

    State: the stacked states x of every hull's realisation (hull order, then entry
    order), ẋ = A_r x + B_r g_in V_B with V_B = [ω_B; v_Bcm_B] in body axes.

    Wrenches: the memory force on each hull's body, [m_Bo; f] in W. Output
    ``radiation_force``: F_B = −g_out C_r x of each hull in turn, [m_Bcm_B; f_B] in body
    axes about Bcm (6 per hull).

    g_in = g_out = √(S/S0) (``wetting="split"``) or g_in = 1, g_out = S/S0
    (``"output"``).

    Records: ``module_radiation_force_x, _y, _z`` [N] (W).
    """

    NAME = "radiation"
    UPSTREAM = ("wetted_surface",)

    def __init__(self, hulls, n_areas: int, wetting: str = "split"):
        if wetting not in WETTING:
            raise DrakeLaunchError(
                f"radiation: wetting must be one of {', '.join(WETTING)}, not {wetting!r}")
        self.hulls = list(hulls)
        if not self.hulls:
            raise DrakeLaunchError("radiation: no hull given")
        self.body_indices = tuple(int(h.body_index) for h in self.hulls)
        if len(set(self.body_indices)) != len(self.body_indices):
            raise DrakeLaunchError("radiation: two hulls on one body (give one fit per body)")
        self._bodies = np.array(self.body_indices, np.int64)
        self.wetting = wetting
        nh = len(self.hulls)
        blocks = [h.fit.state_space for h in self.hulls]
        # The states are integrated as x' = STATE_SCALE x (B' = c B_r, C' = C_r / c: the
        # same force), see STATE_SCALE.
        self.A = block_diag(*[b[0] for b in blocks])
        self.B = block_diag(*[b[1] for b in blocks]) * STATE_SCALE  # (n, 6 nh)
        self.C = block_diag(*[b[2] for b in blocks]) / STATE_SCALE  # (6 nh, n)
        (self._diag, self._off, self._partner, self._b, self._inp, self._c,
         self._out) = compact_realisation(self.A, self.B, self.C)
        self.n_states = self.num_states = int(self.A.shape[0])
        self._p_cm = np.array([h.p_BoBcm_B for h in self.hulls], float).reshape(nh, 3)
        self._S0 = np.array([h.S0 for h in self.hulls], float)
        self._area_index = np.array([h.area_index for h in self.hulls], int)
        if np.any(self._S0 <= 0.0) or np.any(self._area_index < 0) \
                or np.any(self._area_index >= n_areas):
            raise DrakeLaunchError("radiation: every hull needs S0 > 0 and an area index "
                                   f"in [0, {n_areas})")
        self.outputs = {"radiation_force": 6 * nh}
        self.records = module_force_record([h.name for h in self.hulls], "radiation",
                                           "radiation memory force")

    # -- pieces, each a pure function of arrays ---------------------------------------------

    def gains(self, areas):
        """(g_in, g_out) per hull from the wetted areas (class docstring)."""
        s = np.maximum(np.asarray(areas, float)[self._area_index] / self._S0, 0.0)
        if self.wetting == "split":
            g = np.sqrt(s)
            return g, g
        return np.ones_like(s), s

    def body_velocities(self, R, w, v):
        """(nh, 6) V_B = [R_WBᵀ ω; R_WBᵀ v_Bo + ω_B × p_BoBcm_B] of each hull (body axes,
        at Bcm), from the world-frame ω_WB and v_WBo."""
        return _input_kernel(R, w, v, self._p_cm, np.ones(len(self.hulls))).reshape(-1, 6)

    def body_force(self, x, g_out) -> np.ndarray:
        """(nh, 6) F_B = −g_out C_r x, [m_Bcm_B; f_B] per hull in body axes."""
        y = _output_kernel(x, self._c, self._out, 6 * len(self.hulls))
        return -y.reshape(-1, 6) * g_out[:, None]

    def state_derivative(self, x, R, w, v, g_in) -> np.ndarray:
        """ẋ = A_r x + B_r (g_in V_B) for the hulls' R_WB, ω_WB, v_WBo (nh, ...)."""
        return _derivative_kernel(x, R, w, v, self._p_cm, g_in, self._diag, self._off,
                                  self._partner, self._b, self._inp)

    def wrenches_of(self, x, R, g_out) -> np.ndarray:
        """(nh, 6) [m_Bo; f] of each hull's body in W: F_B turned by R_WB, the moment
        shifted from Bcm to Bo, m_Bo = m_Bcm + (R p_BoBcm_B) × f."""
        return _wrench_kernel(R, x, self._c, self._out, self._p_cm, g_out)

    # -- the host's calls -------------------------------------------------------------------

    def calc(self, ev):
        """(x, R_WB, g_in, g_out) of the evaluation."""
        R, _ = ev.pose(self._bodies)
        g_in, g_out = self.gains(ev.results["wetted_surface"].wetted_area)
        return ev.states[self.NAME], R, g_in, g_out

    def wrenches(self, result) -> np.ndarray:
        x, R, _, g_out = result
        return self.wrenches_of(x, R, g_out)

    def derivatives(self, ev, result) -> np.ndarray:
        x, R, g_in, _ = result
        w, v = ev.velocity(self._bodies)
        return self.state_derivative(x, R, w, v, g_in)

    def output(self, name: str, result) -> np.ndarray:
        if name == "radiation_force":
            x, _, _, g_out = result
            return self.body_force(x, g_out).reshape(-1)
        raise KeyError(name)

    @staticmethod
    def from_scenario(s, model) -> RadiationSpec | None:
        """Present with `effects.radiation` for the hulls on the `bem` model (wetted
        panels needed: hydrostatics or drag)."""
        if not (s.effects.radiation and (s.effects.hydrostatics or s.effects.drag)):
            return None
        from drake_launch.hydro.bem_model import radiation_hulls

        hulls = radiation_hulls(s, model)
        if not hulls:
            return None
        return RadiationSpec(tuple(hulls), s.hydrodynamics.radiation_wetting)

    @classmethod
    def build(cls, spec: RadiationSpec, model, wetted_surface) -> Radiation:
        """The hulls' area indices follow ``wetted_surface``'s `wetted_area` order."""
        return cls(list(spec.hulls), len(wetted_surface.bodies), spec.wetting)
