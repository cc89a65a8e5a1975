"""Which hull carries which hydrodynamic model in one build, with what each model needs.

The closed hulls, the module and the pontoon, each have their model in the scenario
(``<hull>.hydrodynamic_model``): ``paper`` (strip-theory added mass at the reference state,
scaled by the wetted area as in eq. 18 and acting on the acceleration relative to the
water; no radiation damping) or ``bem`` (Capytaine's A∞ as that added mass, the radiation
memory, and in waves the BEM diffraction force). The ramp's flooded structure and a free
ship stay on ``paper``. `HullModels.of(model)` is the one object of a Diagram build that
holds, each made at its first use: the hull table, the `bem` hulls' coefficients, every
hull's added mass and the radiation fits; the effects' ``from_scenario`` take their hulls
from it. docs/bem.md: the model.
"""

from __future__ import annotations

import dataclasses
import functools
import sys
import warnings

import numpy as np

from drake_launch.hydro.bem.coefficients import BemCoefficients, bem_coefficients, symmetrised
from drake_launch.hydro.bem.memory import (
    DOF_NAMES,
    RadiationFit,
    RadiationFitWarning,
    cached_fit,
)
from drake_launch.hydro.bem.request import scenario_bem_requests
from drake_launch.hydro.bem.store import find_stored
from drake_launch.hydro.bodies import HydroBody, hydro_bodies
from drake_launch.hydro.reference import AddedMassHull, added_mass_hulls

#: The hulls that can have a BEM model, with their scenario section.
BEM_HULLS = ("module", "pontoon")


def hydrodynamic_model(s, hull: str) -> str:
    """"paper" or "bem" for hull ``hull`` of scenario ``s``."""
    if hull in BEM_HULLS:
        return getattr(s, hull).hydrodynamic_model
    return "paper"


@dataclasses.dataclass(frozen=True)
class BemHull:
    """One hull on the `bem` model in a build.

    Attributes:
        name: the hull ("module", "pontoon").
        body_index: its plant body (BodyIndex as int).
        area_index: its entry in the wetted surface's `wetted_area`.
        S0: its wetted area at the reference state [m²] (eq. 18's scaling).
        coefficients: its `BemCoefficients` (about its centre of mass, body axes, Drake
            order), port–starboard symmetrised (`bem.coefficients.symmetrised`).
    """

    name: str
    body_index: int
    area_index: int
    S0: float
    coefficients: BemCoefficients

    @property
    def p_BoBcm_B(self) -> np.ndarray:
        """(3,) the centre of mass the coefficients are about, in B [m]."""
        return np.asarray(self.coefficients.p_BoBcm_B, float)


class HullModels:
    """The hydrodynamic model of every hull of one build (module docstring).

    Attributes (each computed once, at its first use):
        bodies: the hull table (`bodies.hydro_bodies`), in wetted-surface order.
        bem_names: the present hulls on the `bem` model, in that order.
        coefficients: name → symmetrised `BemCoefficients` of every `bem` hull (read from
            the shipped files or the cache, or solved with Capytaine, announced on stderr).
        added_mass_hulls: the `AddedMassHull` of every hull (strip theory or the
            scenario's override for a `paper` hull, A∞ for a `bem` one).
        bem_hulls: the `BemHull` of every `bem` hull.
        radiation_fits: name → `RadiationFit` of every `bem` hull (cached on disk; a fit
            beyond its tolerance is used with a `RadiationFitWarning`).
    """

    def __init__(self, model):
        self.model = model
        self.scenario = model.scenario

    @classmethod
    def of(cls, model) -> HullModels:
        """The `HullModels` of the build of ``model`` (a `PlantModel`), made once."""
        return model.derived(cls)

    @functools.cached_property
    def bodies(self) -> list[HydroBody]:
        return hydro_bodies(self.scenario, self.model)

    @functools.cached_property
    def bem_names(self) -> list[str]:
        return [b.name for b in self.bodies
                if hydrodynamic_model(self.scenario, b.name) == "bem"]

    @functools.cached_property
    def coefficients(self) -> dict[str, BemCoefficients]:
        names = self.bem_names
        if not names:
            return {}
        requests = scenario_bem_requests(self.scenario, self.model.layout)
        out = {}
        for name in names:
            req = requests[name]
            if find_stored(req) is None:
                print(f"drake-launch: computing the BEM coefficients of the {name} hull "
                      "with Capytaine (once; they are cached)", file=sys.stderr, flush=True)
            out[name] = symmetrised(bem_coefficients(req), req.hull)
        return out

    @functools.cached_property
    def added_mass_hulls(self) -> tuple[AddedMassHull, ...]:
        return tuple(added_mass_hulls(self.scenario, self.model.layout, self.bodies,
                                      self.coefficients))

    @functools.cached_property
    def bem_hulls(self) -> tuple[BemHull, ...]:
        am = {h.name: h for h in self.added_mass_hulls}
        return tuple(BemHull(name, am[name].body_index, am[name].area_index, am[name].S0, c)
                     for name, c in self.coefficients.items())

    @functools.cached_property
    def radiation_fits(self) -> dict[str, RadiationFit]:
        h = self.scenario.hydrodynamics
        out = {}
        for hull in self.bem_hulls:
            fit = cached_fit(hull.coefficients, tol=h.radiation_tolerance,
                             max_order=h.radiation_max_order)
            if not fit.within_tol:
                warn_fit_tolerance(hull.name, fit, h.radiation_max_order)
            out[hull.name] = fit
        return out


def warn_fit_tolerance(name: str, fit, max_order: int) -> None:
    """Warn (`bem.memory.RadiationFitWarning`) that hull ``name``'s radiation fit is used
    with entries beyond its tolerance, naming them and the scenario keys."""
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
