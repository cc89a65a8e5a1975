"""BEM coefficients in the project's convention (`BemCoefficients`), and what follows from them.

Capytaine's Dataset is in W axes, naval order, about the rotation centre; the coefficients
here are in body axes B, Drake's spatial order [roll, pitch, yaw; surge, sway, heave], about
the centre of mass Bcm: with T = blockdiag(R_WB, R_WB) and P the naval-to-Drake
permutation, A_B = Tᵀ P A_W Pᵀ T and F_B = Tᵀ P F_W. The radiation force is
F = −A(ω) v̇_B − B(ω) v_B; a wave component a cos(k·x − ωt + φ) (x in W) exerts the
diffraction force Re(a e^{iφ} F̂ e^{−iωt}), F̂ per unit amplitude with its phase at the
origin of W. Also here: the exact shift to another centre of mass, the port–starboard
symmetrising, and the natural frequency of one dof.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from drake_launch.hydro.bem.request import KEY_ATTR, NAVAL_DOFS, BemRequest
from drake_launch.hydro.bem.store import BemCacheError, bem_dataset, merge_complex
from drake_launch.hydro.reference import NAVAL_TO_DRAKE, still_water_wrench


@dataclasses.dataclass(frozen=True, eq=False)
class BemCoefficients:
    """BEM coefficients of one hull about its centre of mass, BODY axes B, Drake spatial
    order [roll, pitch, yaw; surge, sway, heave] (units kg, kg m, kg m² for A; per second
    for B; N, N m per metre of wave amplitude for the forces).

    Attributes:
        name: the hull.
        omega: (n,) angular frequencies [rad/s] (finite, > 0).
        wavenumber: (n,) k(ω) [1/m] of the request's depth.
        A, B: (n, 6, 6) added mass and radiation damping: F_rad,B = −A v̇_B − B v_B
            with v_B = [ω_WB_B; v_WBcm_B] (the body's spatial velocity in B at Bcm).
        A_inf, A_0: (6, 6) added mass at ω = ∞ and ω = 0.
        directions: (m,) wave propagation directions β [rad] (CONVENTIONS.md).
        F_diffraction, F_froude_krylov: (m, n, 6) complex, [m_Bcm_B; f_B] per unit wave
            amplitude; for ζ = a cos(k·x − ωt + φ) the force is Re(a e^{iφ} F̂ e^{−iωt}),
            phase referenced at the origin of W (module docstring).
        X_WB: (4, 4) the reference pose; p_BoBcm_B: (3,) the centre of mass in B.
        rho, g, depth: the water.
        key: the request's key; path: the file they were read from (None if not stored).
        capytaine_version: the Capytaine that computed them.
        hull_panels, lid_panels: the BEM mesh; wall_time_s: the solve's wall-clock time.
    """

    name: str
    omega: np.ndarray
    wavenumber: np.ndarray
    A: np.ndarray
    B: np.ndarray
    A_inf: np.ndarray
    A_0: np.ndarray
    directions: np.ndarray
    F_diffraction: np.ndarray
    F_froude_krylov: np.ndarray
    X_WB: np.ndarray
    p_BoBcm_B: np.ndarray
    rho: float
    g: float
    depth: float
    key: str
    path: Path | None
    capytaine_version: str
    hull_panels: int
    lid_panels: int
    wall_time_s: float


def naval_W_to_drake_B(M: np.ndarray, R_WB: np.ndarray) -> np.ndarray:
    """A (..., 6, 6) matrix in naval order, W axes → Drake order, body axes:
    Tᵀ P M Pᵀ T with T = blockdiag(R_WB, R_WB)."""
    Md = M[..., NAVAL_TO_DRAKE, :][..., :, NAVAL_TO_DRAKE]
    T = np.zeros((6, 6))
    T[:3, :3] = T[3:, 3:] = R_WB
    return T.T @ Md @ T


def naval_W_vector_to_drake_B(F: np.ndarray, R_WB: np.ndarray) -> np.ndarray:
    """A (..., 6) generalized force in naval order, W axes → Drake order, body axes."""
    Fd = F[..., NAVAL_TO_DRAKE]
    return np.concatenate([Fd[..., :3] @ R_WB, Fd[..., 3:] @ R_WB], axis=-1)


def shift_coefficients(c: BemCoefficients, p_BoBcm_B) -> BemCoefficients:
    """The coefficients about another body point P = ``p_BoBcm_B`` (body axes): with
    r = p_PQ from P to the stored centre Q, V_Q = Φ V_P, Φ = [[I, 0], [−[r]×, I]], so
    A_P = Φᵀ A_Q Φ (and B, A∞, A0 alike), and a force [m_Q; f] becomes
    [m_Q + r × f; f] (= Φᵀ [m; f]). Exact: the BEM's potentials do not depend on the
    rotation centre."""
    p_new = np.asarray(p_BoBcm_B, float)
    r = np.asarray(c.p_BoBcm_B, float) - p_new
    if not np.any(r):
        return c
    rx = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    Phi = np.eye(6)
    Phi[3:, :3] = -rx

    def mat(M):
        return Phi.T @ M @ Phi

    def force(F):
        out = F.copy()
        out[..., :3] = F[..., :3] + np.cross(r, F[..., 3:])
        return out

    return dataclasses.replace(c, A=mat(c.A), B=mat(c.B), A_inf=mat(c.A_inf),
                               A_0=mat(c.A_0), F_diffraction=force(c.F_diffraction),
                               F_froude_krylov=force(c.F_froude_krylov), p_BoBcm_B=p_new)


def coefficients_from_dataset(ds, path: Path | None = None,
                              p_BoBcm_B=None) -> BemCoefficients:
    """The coefficients of a stored or freshly computed Dataset, in the project's
    convention (:class:`BemCoefficients`); the pose comes from the Dataset's attributes,
    the coefficients are about its stored rotation centre or, given ``p_BoBcm_B``, shifted
    to that point (`shift_coefficients`)."""
    ds = merge_complex(ds)
    X_WB = np.asarray(ds.attrs["X_WB"], float).reshape(4, 4)
    R = X_WB[:3, :3]
    dofs = list(NAVAL_DOFS)
    w = np.asarray(ds["omega"].values, float)
    am = ds["added_mass"].sel(influenced_dof=dofs, radiating_dof=dofs).transpose(
        "omega", "influenced_dof", "radiating_dof")
    bd = ds["radiation_damping"].sel(influenced_dof=dofs, radiating_dof=dofs).transpose(
        "omega", "influenced_dof", "radiating_dof")
    finite = (w > 0) & np.isfinite(w)
    i0, iinf = np.flatnonzero(w == 0), np.flatnonzero(np.isinf(w))
    if i0.size != 1 or iinf.size != 1 or not finite.any():
        raise BemCacheError("BEM dataset lacks omega = 0, omega = inf or finite frequencies")
    A_all = naval_W_to_drake_B(np.asarray(am.values, float), R)
    B_all = naval_W_to_drake_B(np.asarray(bd.values, float), R)
    order = np.argsort(w[finite])
    dif = ds["diffraction_force"].sel(influenced_dof=dofs).transpose(
        "wave_direction", "omega", "influenced_dof")
    fk = ds["Froude_Krylov_force"].sel(influenced_dof=dofs).transpose(
        "wave_direction", "omega", "influenced_dof")
    Fd = naval_W_vector_to_drake_B(np.asarray(dif.values)[:, finite][:, order], R)
    Ff = naval_W_vector_to_drake_B(np.asarray(fk.values)[:, finite][:, order], R)
    for label, arr in (("added_mass", A_all), ("radiation_damping", B_all[finite]),
                       ("diffraction_force", Fd), ("Froude_Krylov_force", Ff)):
        if not np.all(np.isfinite(arr)):
            raise BemCacheError(f"BEM dataset has non-finite {label} values")
    k = np.asarray(ds["wavenumber"].values, float)[finite][order]
    depth = float(ds.attrs.get("water_depth_m", np.inf))
    coeffs = BemCoefficients(
        name=str(ds.attrs.get("body_name", "")),
        omega=w[finite][order], wavenumber=k,
        A=A_all[finite][order], B=B_all[finite][order],
        A_inf=A_all[iinf[0]], A_0=A_all[i0[0]],
        directions=np.asarray(ds["wave_direction"].values, float),
        F_diffraction=Fd, F_froude_krylov=Ff,
        X_WB=X_WB, p_BoBcm_B=np.asarray(ds.attrs["p_BoBcm_B"], float),
        rho=float(ds.attrs["water_density"]), g=float(ds.attrs["gravity"]), depth=depth,
        key=str(ds.attrs.get(KEY_ATTR, "")), path=path,
        capytaine_version=str(ds.attrs.get("capytaine_version", "")),
        hull_panels=int(ds.attrs.get("hull_panels", 0)),
        lid_panels=int(ds.attrs.get("lid_panels", 0)),
        wall_time_s=float(ds.attrs.get("bem_wall_time_s", float("nan"))),
    )
    return coeffs if p_BoBcm_B is None else shift_coefficients(coeffs, p_BoBcm_B)


def bem_coefficients(request: BemRequest, cache_dir: Path | None = None,
                     progress: bool = False) -> BemCoefficients:
    """The coefficients of ``request`` from its stored file, or computed and stored."""
    ds, path, _ = bem_dataset(request, cache_dir, progress)
    return coefficients_from_dataset(ds, path, request.p_BoBcm_B)


#: Drake-order dofs that are symmetric (surge, heave, pitch) and antisymmetric (sway,
#: roll, yaw) under the reflection y → −y of a hull symmetric about its x–z plane.
SYMMETRIC_DOFS = (1, 3, 5)
ANTISYMMETRIC_DOFS = (0, 2, 4)


def is_port_starboard_symmetric(hull, p_BoBcm_B, tol: float = 1e-6) -> bool:
    """The hull's vertices map onto themselves under y → −y (within tol, m) and its centre
    of mass lies on the plane y = 0."""
    v = np.asarray(hull.vertices_B, float)
    if abs(float(p_BoBcm_B[1])) > tol:
        return False
    mirrored = v * np.array([1.0, -1.0, 1.0])
    from scipy.spatial import cKDTree

    d, _ = cKDTree(v).query(mirrored)
    return bool(np.max(d) <= tol)


def symmetrised(coeffs, hull):
    """The coefficients with the couplings between the symmetric and antisymmetric dofs
    set to zero when the hull is symmetric port–starboard (they vanish by symmetry; what
    the BEM returns there is its mesh's asymmetry, ~1e-3 of the diagonal for the module,
    ~2e-2 for the tilted pontoon's lid, which a radiation fit would try to follow as
    noise); A∞ and A0 also made exactly symmetric. Unchanged otherwise."""
    if not is_port_starboard_symmetric(hull, coeffs.p_BoBcm_B):
        return coeffs
    mask = np.ones((6, 6))
    for i in SYMMETRIC_DOFS:
        for j in ANTISYMMETRIC_DOFS:
            mask[i, j] = mask[j, i] = 0.0

    def sym(M):
        return 0.5 * (M + np.swapaxes(M, -1, -2)) * mask

    return dataclasses.replace(coeffs, A=coeffs.A * mask, B=coeffs.B * mask,
                               A_inf=sym(coeffs.A_inf), A_0=sym(coeffs.A_0))


def heave_pitch_stiffness(request: BemRequest) -> tuple[float, float]:
    """(C_heave [N/m], C_pitch [N m/rad]) of the hull at its reference pose, from the
    project's exact still-water hydrostatics (`hydro.reference.still_water_wrench`) by
    central differences: C_heave = −∂f_z/∂z_W, C_pitch = −∂m_y/∂θ with the hull turned by
    θ about the body's y axis through its centre of mass and m_y the buoyancy moment about
    that point along that axis (the weight acts at the centre of mass: no moment). For a
    level box these are ρ g A_wp and ρ g ∇ (KB + BM_L − KG)."""
    hull, X, rho, g = request.hull, request.X_WB, request.rho, request.g
    dz, dth = 1e-4, 1e-5
    f = []
    for s in (1.0, -1.0):
        Xs = X.copy()
        Xs[2, 3] += s * dz
        f.append(still_water_wrench(hull, Xs, rho, g)[0][2])
    c_heave = -(f[0] - f[1]) / (2 * dz)
    c = request.p_BoBcm_B
    y_W = request.R_WB[:, 1]
    m = []
    for s in (1.0, -1.0):
        a = s * dth
        ca, sa = math.cos(a), math.sin(a)
        Ry = np.array([[ca, 0, sa], [0, 1, 0], [-sa, 0, ca]])
        Xs = X.copy()
        Xs[:3, :3] = X[:3, :3] @ Ry
        Xs[:3, 3] = X[:3, :3] @ c + X[:3, 3] - Xs[:3, :3] @ c  # centre of mass stays put
        fW, mO, _ = still_water_wrench(hull, Xs, rho, g)
        p = X[:3, :3] @ c + X[:3, 3]
        m.append(float((mO - np.cross(p, fW)) @ y_W))
    c_pitch = -(m[0] - m[1]) / (2 * dth)
    return float(c_heave), float(c_pitch)


def natural_frequency(coeffs: BemCoefficients, dof: int, inertia: float, stiffness: float):
    """(ω_n [rad/s], A(ω_n), B(ω_n), damping ratio) of one uncoupled dof (Drake index):
    the root of ω² (M + A(ω)) = C with A interpolated linearly in ω over the stored
    frequencies, and ζ = B(ω_n) / (2 ω_n (M + A(ω_n))). None if there is no root in the
    stored range."""
    from scipy.optimize import brentq

    w = coeffs.omega
    a = coeffs.A[:, dof, dof]
    b = coeffs.B[:, dof, dof]
    f = w**2 * (inertia + a) - stiffness
    sign = np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))
    if stiffness <= 0 or sign.size == 0:
        return None
    i = sign[0]

    def resid(x):
        return x**2 * (inertia + np.interp(x, w, a)) - stiffness

    wn = brentq(resid, w[i], w[i + 1], xtol=1e-12)
    an, bn = float(np.interp(wn, w, a)), float(np.interp(wn, w, b))
    return wn, an, bn, bn / (2.0 * wn * (inertia + an))
