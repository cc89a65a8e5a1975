"""`Wind`: steady wind on the module's above-water (dry) surface.

For each panel of the module's hull, its dry part (the panel less its wetted part, from
`WettedSurface`) with outward normal n, area A_dry and centroid c_dry takes, when the air
blows onto it (u · n < 0, u = V_wind − v_panel the air's velocity relative to the panel),

    f = −½ ρ_air C_D (u · n)² A_dry n

at c_dry; lee faces take nothing. For a box this is C_D · ½ ρ_air U² times the projected
dry area, face by face. Mean wind only (no gusts); the speed is `wind.speed` at all heights.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import add_wrench, dot, point_velocity, sub


@dataclasses.dataclass(frozen=True)
class WindSpec:
    """Steady wind on one hull's dry faces: the hull's name, speed [m/s], direction [deg]
    (blowing towards, from +x_W towards +y_W), drag coefficient C_D, air density [kg/m³]."""

    hull: str
    speed: float
    direction_deg: float
    drag_coefficient: float
    air_density: float


@njit(cache=True)
def _wind_kernel(p_WV, faces, f0, f1, area, n_W, wet_index, wet_area, wet_cent,
                 p_WBo, w_WB, v_WBo, wind, q):
    """Wrench [m_Bo; f] of the wind on faces f0 … f1 − 1 of one body (module docstring);
    q = ½ ρ_air C_D. n_W: unit normals of those faces (row f − f0). wet_index/wet_area/
    wet_cent: the wetted panels (global face index)."""
    nf = f1 - f0
    A_wet = np.zeros(nf)
    C_wet = np.zeros((nf, 3))
    for r in range(wet_index.shape[0]):
        f = wet_index[r]
        if f0 <= f < f1:
            A_wet[f - f0] = wet_area[r]
            C_wet[f - f0] = wet_cent[r]
    out = np.zeros((1, 6))
    for f in range(f0, f1):
        A = area[f]
        Ad = A - A_wet[f - f0]
        if Ad <= 1e-12 * A:
            continue
        cx = (p_WV[faces[f, 0], 0] + p_WV[faces[f, 1], 0] + p_WV[faces[f, 2], 0]) / 3.0
        cy = (p_WV[faces[f, 0], 1] + p_WV[faces[f, 1], 1] + p_WV[faces[f, 2], 1]) / 3.0
        cz = (p_WV[faces[f, 0], 2] + p_WV[faces[f, 1], 2] + p_WV[faces[f, 2], 2]) / 3.0
        aw = A_wet[f - f0]
        dx = (A * cx - aw * C_wet[f - f0, 0]) / Ad
        dy = (A * cy - aw * C_wet[f - f0, 1]) / Ad
        dz = (A * cz - aw * C_wet[f - f0, 2]) / Ad
        r = sub((dx, dy, dz), p_WBo)  # dry centroid from the body origin
        u = sub(wind, point_velocity(v_WBo, w_WB, r))  # air relative to the panel
        n = (n_W[f - f0, 0], n_W[f - f0, 1], n_W[f - f0, 2])
        un = dot(u, n)
        if un >= 0.0:
            continue  # lee face
        mag = q * un * un * Ad
        add_wrench(out, 0, r, (-mag * n[0], -mag * n[1], -mag * n[2]))
    return out


class Wind(Effect):
    """Wind drag on the dry faces of one hull (the module's).

    Reads: the `WettedSurface` result (placed vertices, wet parts) and the hull's
    velocity. Wrenches: the wind's force and moment on the module, [m_Bo; f] in W.
    """

    NAME = "wind"
    UPSTREAM = ("wetted_surface",)

    def __init__(self, panel_set, hull_k: int, body_index: int, speed: float,
                 direction_deg: float, drag_coefficient: float, air_density: float):
        self.panel_set = panel_set
        faces = np.flatnonzero(panel_set.face_body == hull_k)
        self.f0, self.f1 = int(faces.min()), int(faces.max()) + 1
        self.k = hull_k
        self.body_index = int(body_index)
        self.body_indices = (self.body_index,)
        b = math.radians(direction_deg)
        self.wind = np.array([speed * math.cos(b), speed * math.sin(b), 0.0])
        self.q = 0.5 * air_density * drag_coefficient

    def wrench(self, ws, w_WB, v_WBo) -> np.ndarray:
        """[m_Bo; f] of the wind on the hull, in W, for its body velocity ω_WB, v_WBo."""
        ps = self.panel_set
        n_W = ps.n_B[self.f0:self.f1] @ ws.R_WB[self.k].T  # this hull's faces only
        P = ws.panels
        return _wind_kernel(ws.p_WV, ps.faces, self.f0, self.f1, ps.area, n_W,
                            P.panel_index, P.wetted_area, P.wetted_centroid, ws.p_WBo[self.k],
                            w_WB, v_WBo, self.wind, self.q)[0]

    def calc(self, ev) -> np.ndarray:
        """(1, 6) [m_Bo; f] of the wind on the hull, in W."""
        i = self.body_index
        return self.wrench(ev.results["wetted_surface"], ev.w_WB[i], ev.v_WBo[i])[None, :]

    @staticmethod
    def from_scenario(s, model) -> WindSpec | None:
        """Present with `effects.wind` on the module (its dry faces come from the wetted
        surface: `load.check_consistency` asks for hydrostatics or drag)."""
        if not (s.effects.wind and model.has("module")
                and (s.effects.hydrostatics or s.effects.drag)):
            return None
        w = s.wind
        return WindSpec("module", w.speed, w.direction_deg, w.drag_coefficient,
                        w.air_density)

    @classmethod
    def build(cls, spec: WindSpec, model, wetted_surface) -> Wind:
        names = [b.name for b in wetted_surface.bodies]
        k = names.index(spec.hull)
        return cls(wetted_surface.panel_set, k, wetted_surface.bodies[k].body_index,
                   spec.speed, spec.direction_deg, spec.drag_coefficient, spec.air_density)
