"""The `bem` hydrodynamic model of a hull, put together from its BEM coefficients.

Each hull with a closed hull mesh (the module, the pontoon) has its hydrodynamic model in
the scenario (`module.hydrodynamic_model`, `pontoon.hydrodynamic_model`):

- ``paper``: the paper's model: strip-theory added mass at the reference state scaled by
  the wetted area (eq. 18), acting on the acceleration relative to the water in waves (the
  long-wave diffraction force), and no radiation damping;
- ``bem``: linear potential flow from Capytaine (`bem.py`) at the same reference state:
  A∞ as the added mass (carried with the wetted part and scaled by it as in eq. 18,
  `added_mass.py`), the radiation memory of B(ω) as a state-space system
  (`radiation.py`), and in waves the BEM diffraction force (`diffraction.py`) in place of
  the long-wave term. The incident-wave (Froude–Krylov) and hydrostatic pressure stay the
  panels' exact integration in both models.

The ramp's flooded structure (a girder grid) and a free ship stay on the paper model.

Coefficients come from the shipped files (`models/bem/`), the cache, or a Capytaine solve
(the `bem` extra) announced on stderr; radiation fits are cached beside them.
"""

from __future__ import annotations

import sys

import numpy as np

from drake_launch.hydro.bodies import hydro_bodies

#: The hulls that can have a BEM model, with their scenario section.
BEM_HULLS = ("module", "pontoon")


def hydrodynamic_model(s, hull: str) -> str:
    """"paper" or "bem" for hull ``hull`` of scenario ``s``."""
    if hull in BEM_HULLS:
        return getattr(s, hull).hydrodynamic_model
    return "paper"


def bem_hulls(s, model) -> list[str]:
    """Names of the present hulls on the `bem` model, in wetted-surface order."""
    return [b.name for b in hydro_bodies(s, model) if hydrodynamic_model(s, b.name) == "bem"]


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
    import dataclasses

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


def scenario_coefficients(s, model) -> dict:
    """name → `bem.BemCoefficients` of every `bem` hull (once per build), `symmetrised`."""

    def load():
        from drake_launch.hydro import bem

        names = bem_hulls(s, model)
        if not names:
            return {}
        requests = bem.scenario_bem_requests(s, model.layout)
        out = {}
        for name in names:
            req = requests[name]
            if bem.find_stored(req) is None:
                print(f"drake-launch: computing the BEM coefficients of the {name} hull "
                      "with Capytaine (once; they are cached)", file=sys.stderr, flush=True)
            out[name] = symmetrised(bem.bem_coefficients(req), req.hull)
        return out

    return model.cached("bem_coefficients", load)


def radiation_hulls(s, model) -> list:
    """`radiation.RadiationHull` of every `bem` hull (its fit cached on disk)."""
    from drake_launch.hydro.radiation import RadiationHull, cached_fit
    from drake_launch.hydro.reference import scenario_added_mass_hulls

    coeffs = scenario_coefficients(s, model)
    if not coeffs:
        return []
    bodies = hydro_bodies(s, model)
    am = {h.name: h for h in scenario_added_mass_hulls(s, model, bodies)}
    h = s.hydrodynamics
    out = []
    for name, c in coeffs.items():
        fit = cached_fit(c, tol=h.radiation_tolerance, max_order=h.radiation_max_order)
        if not fit.within_tol:
            warn_fit_tolerance(name, fit, h.radiation_max_order)
        a = am[name]
        out.append(RadiationHull(name, a.body_index, np.asarray(c.p_BoBcm_B, float), a.S0,
                                 a.area_index, fit))
    return out


def warn_fit_tolerance(name: str, fit, max_order: int) -> None:
    """Warn (`radiation.RadiationFitWarning`) that hull ``name``'s radiation fit is used
    with entries beyond its tolerance, naming them and the scenario keys."""
    import warnings

    from drake_launch.hydro.radiation import DOF_NAMES, RadiationFitWarning

    missed = ", ".join(f"{DOF_NAMES[e.i]}-{DOF_NAMES[e.j]} {e.error:.3g} at order {e.order}"
                       for e in fit.entries if e.error > fit.tol)
    more = ("raise hydrodynamics.radiation_max_order (up to 40) or radiation_tolerance to "
            "fit within it" if max_order < 40 else "raise hydrodynamics.radiation_tolerance "
            "to silence this")
    warnings.warn(RadiationFitWarning(
        f"radiation fit of the {name} hull: {missed} (relative L2 error of B or A - A_inf), "
        f"beyond the {fit.tol:.3g} asked (hydrodynamics.radiation_tolerance) up to order "
        f"{max_order} (hydrodynamics.radiation_max_order); the fit is stable and passive "
        f"and is used as it is; {more}"), stacklevel=2)


def diffraction_hulls(s, model) -> list:
    """`diffraction.DiffractionHull` of every `bem` hull."""
    from drake_launch.hydro.diffraction import DiffractionHull
    from drake_launch.hydro.reference import scenario_added_mass_hulls

    coeffs = scenario_coefficients(s, model)
    if not coeffs:
        return []
    am = {h.name: h for h in scenario_added_mass_hulls(s, model, hydro_bodies(s, model))}
    return [DiffractionHull(name, am[name].body_index, np.asarray(c.p_BoBcm_B, float),
                            am[name].S0, am[name].area_index, np.asarray(c.X_WB, float),
                            c.omega, c.directions, c.F_diffraction)
            for name, c in coeffs.items()]
