"""`Slamming`: the force of the growth of the added mass (paper eqs. 14–17, 19).

With the added mass as inertia, the growth of the added mass gives, per hull, the wrench

    [M_slam; F_slam] at G = −(Ṡ⁺ / S0) · A_C0 · [ω; v_G − v_w(G)]     (body axes at G)

(the continuous form of eqs. 14–17, with M_slam = −İ ω of eq. 19), where Ṡ⁺ = Σ_f max(Ṡ_f, 0)
is the growth of the faces' wetted areas, A_C0 the reference added mass about the
reference wetted-area centroid, and G the growth-weighted mean of the faces' cut points,
where the hull is being wetted; the wrench is shifted to the body origin for the plant.
Ṡ_f is the exact derivative of each face's wetted area along the current motion (a central
difference, h = 1e-4 s); a shrinking wetted area gives no force.
Theory: docs/slamming.md.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np
from numba import njit

from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import add_wrench, point_velocity, sub
from drake_launch.forces.records import Column, Record, module_force_record
from drake_launch.geometry.panels import (
    AreaRates,
    PanelSet,
    wetted_area_rates_sparse,
)
from drake_launch.hydro.assembly import HullModels

STEP = 1e-4


@dataclasses.dataclass(frozen=True)
class SlammingSpec:
    """The added mass of every hull (A0, S0, reference points), in wetted-surface order."""

    hulls: tuple


class SlammingState(NamedTuple):
    """One evaluation: the wrench rows [m_Bo; f] per hull (W) and the hulls' area rates."""

    wrenches: np.ndarray
    rates: AreaRates


@njit(cache=True)
def _slam_kernel(growth, p_WG, R_WB, p_WBo, w_WB, v_WBo, u, A_C0):
    """Per-hull slamming wrench [m_Bo; f] in W (module docstring).

    growth (nh,): Ṡ⁺/S0; p_WG (nh, 3): where the wetted area grows; R_WB, p_WBo, w_WB,
    v_WBo: pose and spatial velocity (at Bo) of each hull's body; u (nh, 3): water velocity
    at G; A_C0 (nh, 6, 6): the added mass about the wetted part, body axes, [rot; trans].
    """
    nh = growth.shape[0]
    out = np.zeros((nh, 6))
    for k in range(nh):
        if growth[k] <= 0.0:
            continue
        R = R_WB[k]
        r = sub(p_WG[k], p_WBo[k])  # p_BoG in W
        v_G = sub(point_velocity(v_WBo[k], w_WB[k], r), u[k])  # relative to the water
        V = np.empty(6)  # [ω; v_G − u] in body axes
        V[:3] = R.T @ w_WB[k]
        V[3:] = R.T @ np.array(v_G)
        W = -growth[k] * (A_C0[k] @ V)  # −(Ṡ⁺/S0) A_C0 V, at G in body axes
        m = R @ W[:3]
        f = R @ W[3:]
        out[k, 0], out[k, 1], out[k, 2] = m[0], m[1], m[2]
        add_wrench(out, k, r, f)  # shift to Bo: m_Bo = m_G + r × f
    return out


@njit(cache=True)
def _slam_pass(p_WV, vertex_body, faces, face_body, p_WBo, w_WB, v_WBo, depth, zt, zx, zy, h,
               wet_centroid, S0, R_WB, A_C0):
    """Still water: the area rates (`wetted_area_rates`) and `_slam_kernel` in one call;
    returns (wrenches, net, growth, growth_point)."""
    net, growth, point = wetted_area_rates_sparse(p_WV, vertex_body, faces, face_body, p_WBo,
                                                  w_WB, v_WBo, depth, zt, zx, zy, h,
                                                  wet_centroid)
    u = np.zeros((p_WBo.shape[0], 3))
    W = _slam_kernel(growth / S0, point, R_WB, p_WBo, w_WB, v_WBo, u, A_C0)
    return W, net, growth, point


class Slamming(Effect):
    """Slamming force and moment on each hull from the growth of its added mass.

    Reads: the `WettedSurface` result (the hulls' poses), their velocities and the sea
    (water velocity where the area grows). Result: `SlammingState`. Wrenches: the
    slamming wrench of each hull whose wetted area grows (at Bo, W). Output
    ``wetted_area_rate``: per hull (Ṡ, Ṡ⁺), the net rate of its wetted area and its
    growth (module docstring) [m²/s], 2 per hull.

    Records: ``module_slamming_force_x, _y, _z`` [N] (W), ``module_wetted_area_rate`` and
    ``module_wetted_area_growth`` [m²/s].
    """

    NAME = "slamming"
    UPSTREAM = ("wetted_surface",)

    def __init__(self, bodies, hulls, panel_set: PanelSet):
        """``bodies``, ``panel_set``: the HydroBody list (area order) and the panel set of
        `WettedSurface`; ``hulls``: the AddedMassHull list (A0, S0, reference points), one
        per body, same order."""
        self.bodies = list(bodies)
        self.hulls = list(hulls)
        self.panel_set = panel_set
        self.body_indices = tuple(b.body_index for b in self.bodies)
        self._bodies = np.array(self.body_indices, np.int64)
        self._S0 = np.array([h.S0 for h in self.hulls], float)
        self._A_C0 = np.array([h.A_C0 for h in self.hulls], float).reshape(-1, 6, 6)
        self._zeros = np.zeros(len(self.panel_set.p_BV_B))
        self.outputs = {"wetted_area_rate": 2 * len(self.bodies)}
        names = [b.name for b in self.bodies]
        self.records = module_force_record(names, "slamming", "slamming force (eqs. 14-19)")
        if "module" in names:
            k = 2 * names.index("module")
            self.records += (Record("wetted_area_rate", (
                Column("module_wetted_area_rate", "m^2/s", "dS_wet/dt of the module", k),
                Column("module_wetted_area_growth", "m^2/s",
                       "growth of the module's wetted area, face by face (drives the "
                       "slamming)", k + 1))),)

    def area_rates(self, ws, w, v) -> AreaRates:
        """How every hull's wetted area changes (module docstring;
        `geometry.panels.wetted_area_rates`)."""
        ps = self.panel_set
        if ws.surface is None:
            zt = zx = zy = self._zeros  # still water: a flat, fixed surface
        else:
            zt, zx, zy = ws.surface.zeta_t, ws.surface.zeta_x, ws.surface.zeta_y
        return AreaRates(*wetted_area_rates_sparse(
            ws.p_WV, ps.vertex_body, ps.faces, ps.face_body, ws.p_WBo, w, v, ws.vertex_depth,
            zt, zx, zy, STEP, ws.wetted_centroid))

    def state_of(self, ws, w, v, waves) -> SlammingState:
        """The slamming wrench of each hull and its wetted-area rates, for the hulls' body
        velocities ω_WB, v_WBo (nh, 3)."""
        n = len(self.body_indices)
        rates = self.area_rates(ws, w, v)
        growth = rates.growth / self._S0
        u = np.zeros((n, 3))
        if not waves.is_still and growth.any():
            u = waves.velocity(rates.growth_point)
        return SlammingState(_slam_kernel(growth, rates.growth_point, ws.R_WB, ws.p_WBo, w, v,
                                          u, self._A_C0), rates)

    def calc(self, ev) -> SlammingState:
        ws = ev.results["wetted_surface"]
        w, v = ev.velocity(self._bodies)
        if ws.surface is not None:
            return self.state_of(ws, w, v, ev.waves)
        ps, z = self.panel_set, self._zeros
        W, net, growth, point = _slam_pass(ws.p_WV, ps.vertex_body, ps.faces, ps.face_body,
                                           ws.p_WBo, w, v, ws.vertex_depth, z, z, z, STEP,
                                           ws.wetted_centroid, self._S0, ws.R_WB, self._A_C0)
        return SlammingState(W, AreaRates(net, growth, point))

    def wrenches(self, result: SlammingState) -> np.ndarray:
        """(nh, 6) [m_Bo; f] of each hull, in W (zero while its wetted area shrinks)."""
        return result.wrenches

    def output(self, name: str, result: SlammingState) -> np.ndarray:
        if name == "wetted_area_rate":
            r = result.rates
            return np.column_stack([r.net, r.growth]).ravel()
        raise KeyError(name)

    @staticmethod
    def from_scenario(s, model) -> SlammingSpec | None:
        """Present with `effects.slamming` where there are wetted panels."""
        if not (s.effects.slamming and (s.effects.hydrostatics or s.effects.drag)):
            return None
        return SlammingSpec(HullModels.of(model).added_mass_hulls)

    @classmethod
    def build(cls, spec: SlammingSpec, model, wetted_surface) -> Slamming:
        slam = cls(wetted_surface.bodies, list(spec.hulls), wetted_surface.panel_set)
        slam._bodies = wetted_surface.hull_body_indices  # gathered once with the others
        return slam
