"""Rational functions in pole–residue form, and their weighted least squares (vector fitting).

K̂(s) = Σ r_k/(s − p_k) over real poles and complex-conjugate pairs, s = iω [rad/s], with
real coefficients (r of a real pole; Re r and Im r of a pair: `_terms`) and the real
realisation c (sI − A)⁻¹ b of 1 × 1 and 2 × 2 blocks (`_realisation`). `vector_fit`
relocates the poles by Gustavsen and Semlyen's iteration (unstable ones reflected) and fits
the residues, with K̂(0) = 0 if asked. The rows are weighted so that the residual is the
relative L2 error of B and of A − A∞ over the data (`_entry_weights`), optionally with the
ω⁻² tail prior beyond the data (`_fit_data`). docs/radiation.md: the method.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import block_diag, null_space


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
    ω⁻² coefficient as ω → ∞ (docs/radiation.md)."""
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
    """(poles, coefficients) of K̂(s) = Σ r/(s − p) fitted to K(iω) (docs/radiation.md).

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


def _entry_weights(omega, K):
    """Row weights that make the weighted residual² = e_B² + e_A² (docs/radiation.md)."""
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
    the reported errors (docs/radiation.md: when it is used)."""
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

