"""The radiation memory of a hull: its retardation kernel and the kernel's state-space fit.

A hull with spatial velocity V = [ω_B; v_Bcm_B] (body axes B at the centre of mass Bcm,
Drake order [roll, pitch, yaw, surge, sway, heave]) feels the radiation force
F_r = −A∞ V̇ − ∫₀ᵗ K(t − τ) V(τ) dτ, K(t) = (2/π) ∫₀^∞ B(ω) cos ωt dω, whose transform is
K(iω) = B(ω) + iω (A(ω) − A∞). `retardation_kernel` evaluates K(t) from B(ω) alone;
`fit_radiation` fits each kept entry K_ij = K_ji as a rational function with K̂(0) = 0
(`rational.py`), in two stages, made passive if it is not (`passivity.py`); `RadiationFit`
holds the fit and its realisation ẋ = A_r x + B_r V, y = C_r x. `cached_fit` keeps fits
in the cache folder. docs/radiation.md: the method and why.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from scipy.linalg import block_diag
from scipy.special import sici

from drake_launch.errors import DrakeLaunchError
from drake_launch.hydro.bem.passivity import check_passivity, enforce_passivity
from drake_launch.hydro.bem.rational import (
    _basis,
    _entry_errors,
    _fit_data,
    _realisation,
    vector_fit,
)

DOF_NAMES = ("roll", "pitch", "yaw", "surge", "sway", "heave")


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

    Quadrature (docs/radiation.md): B linear between samples and from B(0) = 0 to B(ω_1);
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
class RadiationFit:
    """State-space fit of a hull's radiation kernel (docs/radiation.md).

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


def fit_entry(omega, K, i, j, tol: float = 0.05, max_order: int = 16,
              zero_at_origin: bool = True, min_order: int = 1,
              tail: bool = False) -> RadiationEntry:
    """Fit one entry (docs/radiation.md): the smallest order min_order..max_order whose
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
    """State-space fit of the radiation kernel of one hull (docs/radiation.md).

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
        # Stage 2 (docs/radiation.md): the tail prior, then the passivity correction; an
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


class RadiationFitWarning(UserWarning):
    """A hull's radiation fit is used although an entry misses the tolerance asked."""


def cached_fit(coeffs, tol: float = 0.05, max_order: int = 16) -> RadiationFit:
    """`fit_radiation` of a hull's `coefficients.BemCoefficients`, kept in the cache folder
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


#: Bump when the fit's algorithm or its pickled layout changes, so that cached fits are not
#: reused. 2: fits that miss the tolerance are kept (an older checkout sharing the cache
#: must not load them). 3: the fit's classes live in `hydro.bem.memory` (a pickle names
#: its classes' module; the same fit as 2).
FIT_VERSION = 3
