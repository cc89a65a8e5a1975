"""Linearisation of the launch Diagram about an equilibrium, and its modes.

`linearize` uses Drake's `Linearize` when every system of the Diagram supports AutoDiffXd.
The launch Diagram's force systems are Python LeafSystems with compiled numba kernels,
which cannot be scalar-converted, so for it the linearisation is a central difference of
the Diagram's time derivatives ẋ = f(x) about x*:

    A[:, j] = (f(x* + h_j e_j) − f(x* − h_j e_j)) / (2 h_j)

for each state j, repeated for steps h_j = c · 10^−k (c the state's scale) and kept at the
step whose Richardson estimate |A_h − A_{h/2}| / 3 is smallest; that estimate is reported
as the linearisation error. The result is a Drake `LinearSystem` (A, B = 0 × 0 inputs,
C = I, D = 0).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.primitives import Linearize as DrakeLinearize
from pydrake.systems.primitives import LinearSystem


@dataclasses.dataclass
class Linearization:
    system: LinearSystem
    A: np.ndarray
    method: str  # "autodiff" (Drake's Linearize) or "central difference"
    step: np.ndarray | None  # chosen h_j
    error: float  # estimated max |ΔA| (0 for autodiff)


def central_difference(diagram, context, steps=(1e-3, 1e-4, 1e-5, 1e-6), scale=None):
    """(A, h, error): the central-difference Jacobian of ẋ = f(x) at the context's state,
    with per-column steps chosen by the Richardson error estimate (module docstring)."""
    x0 = context.get_continuous_state_vector().CopyToVector()
    n = x0.size
    scale = np.ones(n) if scale is None else np.asarray(scale, float)

    def f(x):
        context.SetContinuousState(x)
        return diagram.EvalTimeDerivatives(context).CopyToVector()

    def column(j, h):
        e = np.zeros(n)
        e[j] = h
        return (f(x0 + e) - f(x0 - e)) / (2 * h)

    A = np.zeros((n, n))
    H = np.zeros(n)
    err = np.zeros(n)
    for j in range(n):
        best = None
        for c in steps:
            h = c * scale[j]
            a1 = column(j, h)
            a2 = column(j, h / 2)
            e = float(np.max(np.abs(a1 - a2))) / 3.0
            a = a2 + (a2 - a1) / 3.0  # Richardson extrapolation
            if best is None or e < best[0]:
                best = (e, a, h)
        err[j], A[:, j], H[j] = best
    context.SetContinuousState(x0)
    return A, H, float(err.max())


def linearize(diagram, context, scale=None) -> Linearization:
    """Drake's `Linearize` if the Diagram converts to AutoDiffXd, else central differences."""
    try:
        lin = DrakeLinearize(diagram, context, equilibrium_check_tolerance=1e-5)
        return Linearization(lin, np.array(lin.A()), "autodiff", None, 0.0)
    except RuntimeError as exc:
        if "AutoDiff" not in str(exc) and "scalar" not in str(exc).lower() \
                and "not support" not in str(exc).lower():
            raise
    A, h, err = central_difference(diagram, context, scale=scale)
    n = A.shape[0]
    sys = LinearSystem(A, np.zeros((n, 0)), np.eye(n), np.zeros((n, 0)))
    return Linearization(sys, A, "central difference", h, err)


@dataclasses.dataclass
class Mode:
    eigenvalue: complex
    period: float | None  # undamped natural period 2π/|λ| [s] of an oscillatory mode
    damping_ratio: float | None  # −Re λ / |λ|
    vector: np.ndarray  # eigenvector (normalised, largest component real positive)
    dominant: list  # [(state name, |component|)]: largest entries (mixed units: rad, m, /s)


def modes(A: np.ndarray, names: list[str], top: int = 3) -> list[Mode]:
    """All eigenvalues of A with their modes, sorted by |λ|; complex pairs listed once
    (positive imaginary part)."""
    lam, V = np.linalg.eig(A)
    out = []
    for i in np.argsort(np.abs(lam)):
        l = lam[i]
        if l.imag < -1e-12:
            continue
        v = V[:, i]
        k = int(np.argmax(np.abs(v)))
        v = v / v[k] if abs(v[k]) > 0 else v
        mag = np.abs(v)
        order = np.argsort(mag)[::-1][:top]
        oscill = abs(l.imag) > 1e-9
        w = abs(l)
        neutral = w < 1e-6  # a rigid-body or constraint mode, within round-off of zero
        out.append(Mode(
            eigenvalue=complex(l),
            period=2 * np.pi / w if oscill and not neutral else None,
            damping_ratio=None if neutral else -l.real / w,
            vector=v, dominant=[(names[j], float(mag[j])) for j in order]))
    return out
