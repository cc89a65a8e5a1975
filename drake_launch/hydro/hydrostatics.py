"""`Hydrostatics`: pressure forces on the wetted panels (paper eq. 3, integrated exactly).

In still water the pressure is p = ρ g d, d the depth below z_W = 0; in waves
it is the hydrostatic plus the Froude–Krylov (incident-wave) pressure, p = ρ g (−z) +
p_dyn, evaluated at the corners of the wetted sub-triangles, which are clipped at the
instantaneous wave surface. Both are integrated with the exact linear rule of `panels.py`.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numba import njit

from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import cross, vec
from drake_launch.forces.records import module_force_record
from drake_launch.geometry.panels import pressure_wrenches
from drake_launch.hydro.wetted import WettedState
from drake_launch.waves.field import WaveSnapshot


@dataclasses.dataclass(frozen=True)
class HydrostaticsSpec:
    """Water density [kg/m³] and gravity [m/s²] of the pressure ρ g d."""

    rho: float
    g: float


def panel_pressures(ws: WettedState, waves: WaveSnapshot, rho: float, g: float) -> np.ndarray:
    """(s, 3) gauge pressure [Pa] at the corners of the wetted sub-triangles.

    Still water: ρ g d (d ≥ 0 the corner's depth, zero on the cut edge). Waves: hydrostatic
    plus Froude–Krylov, ρ g (−z) + p_dyn = ρ g d + (p_dyn − ρ g ζ), the bracket evaluated
    at the hull's vertices with Wheeler stretching (waves/kernels.py); on a cut, which lies
    on the surface, the total pressure is exactly zero (the stretched profile is 1 there).
    """
    p = rho * g * ws.panels.sub_depths
    if not waves.is_still:
        p = np.maximum(p + ws.panels.sub_extra, 0.0)
    return p


@njit(cache=True)
def _hydrostatic_kernel(sub, subd, subx, S, sub_body, origins, rho_g, waves, fraction):
    """`panel_pressures` and `geometry.panels.pressure_wrenches` of all sub-triangles,
    scaled by each hull's displacement fraction, in one pass (the same operations)."""
    wrench = np.zeros((origins.shape[0], 6))
    p = np.empty(3)
    for k in range(sub.shape[0]):
        b = sub_body[k]
        for c in range(3):
            p[c] = rho_g * subd[k, c]
            if waves:
                p[c] = max(p[c] + subx[k, c], 0.0)
        ps = p[0] + p[1] + p[2]
        fx = 0.0
        fy = 0.0
        fz = 0.0
        for c in range(3):
            fx += (p[c] + ps) * (sub[k, c, 0] - origins[b, 0])
            fy += (p[c] + ps) * (sub[k, c, 1] - origins[b, 1])
            fz += (p[c] + ps) * (sub[k, c, 2] - origins[b, 2])
        Sk = vec(S, k)
        m = cross((fx, fy, fz), Sk)
        wrench[b, 0] -= m[0] / 12.0
        wrench[b, 1] -= m[1] / 12.0
        wrench[b, 2] -= m[2] / 12.0
        wrench[b, 3] -= Sk[0] * ps / 3.0
        wrench[b, 4] -= Sk[1] * ps / 3.0
        wrench[b, 5] -= Sk[2] * ps / 3.0
    for b in range(origins.shape[0]):
        for j in range(6):
            wrench[b, j] = wrench[b, j] * fraction[b]
    return wrench


class Hydrostatics(Effect):
    """Hydrostatic (+ Froude–Krylov) pressure force on each hull.

    Reads: the `WettedSurface` result and the sea. Wrenches: [m_Bo; f] of each hull in
    turn (W), applied at its body origin Bo.

    Records: ``module_hydrostatic_force_x, _y, _z`` [N] (W).
    """

    NAME = "hydrostatics"
    UPSTREAM = ("wetted_surface",)

    def __init__(self, rho: float, g: float, bodies: list):
        self.rho = float(rho)
        self.g = float(g)
        self.body_indices = tuple(b.body_index for b in bodies)
        self.fraction = np.array([b.displacement_fraction for b in bodies])
        self._rho_g = self.rho * self.g  # as `panel_pressures` forms it
        self.records = module_force_record([b.name for b in bodies], "hydrostatic",
                                           "hydrostatic + Froude-Krylov pressure force")

    def wrenches_of(self, ws: WettedState, waves: WaveSnapshot) -> np.ndarray:
        """(nb, 6) [m_Bo; f] on each hull (W), scaled by its displacement fraction."""
        p = panel_pressures(ws, waves, self.rho, self.g)
        w = pressure_wrenches(ws.panels.sub_vertices, ws.panels.sub_area_vectors, p,
                              ws.sub_body, ws.p_WBo)
        return w * self.fraction[:, None]

    def calc(self, ev) -> np.ndarray:
        """The wrench rows (zero rows for a dry hull): `wrenches_of` in one compiled
        call."""
        ws = ev.results["wetted_surface"]
        P = ws.panels
        return _hydrostatic_kernel(P.sub_vertices, P.sub_depths, P.sub_extra,
                                   P.sub_area_vectors, ws.sub_body, ws.p_WBo, self._rho_g,
                                   not ev.waves.is_still, self.fraction)

    @staticmethod
    def from_scenario(s, model) -> HydrostaticsSpec | None:
        if not s.effects.hydrostatics:
            return None
        return HydrostaticsSpec(s.environment.water_density, s.environment.gravity)

    @classmethod
    def build(cls, spec: HydrostaticsSpec, model, wetted_surface) -> Hydrostatics:
        return cls(spec.rho, spec.g, wetted_surface.bodies)
