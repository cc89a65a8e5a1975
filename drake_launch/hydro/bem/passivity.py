"""Passivity of a radiation fit (`memory.RadiationFit`): the check and the correction.

The water can only absorb energy: Re K̂(iω), which for the symmetric entry-wise fit is the
real symmetric 6 × 6 damping B̂(ω), must be positive semidefinite at every ω ≥ 0.
`check_passivity` evaluates λ_min/λ_max of D B̂(ω) D (D = diag(1/√max|K_ii|)) on a dense
grid and at the asymptotes ω → 0 and ω → ∞. `enforce_passivity` keeps the poles (so the
stability) and changes the residues as little as the fit's own weighted norm allows,
under linear cuts of that condition at the worst frequencies (scipy SLSQP), until the
check passes. docs/radiation.md: the grid and the cuts.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.linalg import block_diag
from scipy.optimize import minimize

from drake_launch.errors import DrakeLaunchError
from drake_launch.hydro.bem.rational import (
    _basis,
    _basis_limits,
    _entry_errors,
    _fit_data,
    _weighted_rows,
)

_ATOL = 1e-9
_DELTA = 1e-3


@dataclasses.dataclass(frozen=True)
class PassivityCheck:
    """Result of `check_passivity` (docs/radiation.md).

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


def passivity_grid(fit) -> np.ndarray:
    """Dense check grid over (0, ∞) (docs/radiation.md)."""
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


def check_passivity(fit, omega=None) -> PassivityCheck:
    """Whether Re K̂(iω) is PSD for all ω ≥ 0 (docs/radiation.md); ``omega`` overrides the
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


def enforce_passivity(fit, zero_at_origin: bool = True, max_iter: int = 30):
    """The fit with residues changed, poles kept, so that `check_passivity` passes
    (docs/radiation.md: cutting planes of the LMI, weighted least change, scipy SLSQP).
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

