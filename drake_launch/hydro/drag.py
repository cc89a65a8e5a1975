"""`PanelDrag`: friction and pressure drag on the wetted panels (paper eqs. 4–5).

For a wetted panel with outward unit normal n, wetted area S_wet and velocity relative to
the water v = v_panel − u_water at the centroid of its wetted part:

    V_n = (v · n) n,   V_T = v − V_n                                  (eq. 5)
    R_HD = −½ ρ (C_F |V_T| V_T + C_P |V_n| V_n) S_wet                 (eq. 4)

applied at that centroid. As in the paper, every wetted panel takes its share, leeward
faces included.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numba import njit

from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import add_wrench, dot, point_velocity, sub, vec
from drake_launch.forces.records import module_force_record
from drake_launch.geometry.panels import interpolate_on_panels
from drake_launch.hydro.wetted import WettedState


@dataclasses.dataclass(frozen=True)
class PanelDragSpec:
    """Water density [kg/m³]; C_F and C_P come with each hull (`HydroBody`)."""

    rho: float


def panel_drag(
    v_rel: np.ndarray, n: np.ndarray, area: np.ndarray, rho: float, C_F: float, C_P: float
) -> np.ndarray:
    """(m, 3) eq. (4) drag force on m panels [N], all vectors in W.

    Args:
        v_rel: (m, 3) panel velocity relative to the water [m/s].
        n: (m, 3) outward unit normals.
        area: (m,) wetted areas [m²].
    """
    vn = (v_rel * n).sum(axis=1)
    Vn = vn[:, None] * n
    VT = v_rel - Vn
    vt = np.linalg.norm(VT, axis=1)
    return -0.5 * rho * area[:, None] * (C_F * vt[:, None] * VT + C_P * np.abs(vn)[:, None] * Vn)


@njit(cache=True)
def _drag_kernel(c, n, area, u, panel_body, w_WB, v_WBo, p_WBo, rho, CF, CP):
    """Compiled sum of eq. (4) over the wetted panels of all hulls: per-body wrench
    [moment about the body origin; force], W. `panel_drag` is the vectorised statement of
    the same law (the tests compare them)."""
    wrench = np.zeros((p_WBo.shape[0], 6))
    for k in range(c.shape[0]):
        b = panel_body[k]
        if CF[b] == 0.0 and CP[b] == 0.0:
            continue
        r = sub(c[k], p_WBo[b])  # p_BoC: the wetted centroid from the body origin
        vx, vy, vz = sub(point_velocity(v_WBo[b], w_WB[b], r), u[k])  # v_rel
        nx, ny, nz = vec(n, k)
        vn = dot((vx, vy, vz), (nx, ny, nz))  # eq. (5)
        tx, ty, tz = vx - vn * nx, vy - vn * ny, vz - vn * nz
        vt = np.sqrt(tx * tx + ty * ty + tz * tz)
        q = -0.5 * rho * area[k]  # eq. (4)
        fx = q * (CF[b] * vt * tx + CP[b] * abs(vn) * vn * nx)
        fy = q * (CF[b] * vt * ty + CP[b] * abs(vn) * vn * ny)
        fz = q * (CF[b] * vt * tz + CP[b] * abs(vn) * vn * nz)
        add_wrench(wrench, b, r, (fx, fy, fz))
    return wrench


@njit(cache=True)
def _drag_pass(p_WV, faces, vel_v, waves, c, n, area, panel_index, panel_body, w_WB, v_WBo,
               p_WBo, rho, CF, CP):
    """`PanelDrag.wrenches_of` in one compiled call: the water velocity interpolated to the
    wetted centroids (in waves; zero in still water), then `_drag_kernel`."""
    if waves:
        u = interpolate_on_panels(p_WV, faces, vel_v, panel_index, c)
    else:
        u = np.zeros_like(c)
    return _drag_kernel(c, n, area, u, panel_body, w_WB, v_WBo, p_WBo, rho, CF, CP)


class PanelDrag(Effect):
    """Friction and pressure drag on each hull.

    Reads: the `WettedSurface` result, the hulls' velocities and the sea (the water
    velocity at the panel centroids). Wrenches: [m_Bo; f] of each hull in turn (W).

    Records: ``module_drag_force_x, _y, _z`` [N] (W).
    """

    NAME = "panel_drag"
    UPSTREAM = ("wetted_surface",)

    def __init__(self, rho: float, bodies: list, faces: np.ndarray):
        """``faces``: the (nf, 3) global faces of the `WettedSurface` panel set."""
        self.rho = float(rho)
        self._faces = faces
        self.body_indices = tuple(b.body_index for b in bodies)
        self._bodies = np.array(self.body_indices, np.int64)
        self.C_F = np.array([b.C_F for b in bodies], float)
        self.C_P = np.array([b.C_P for b in bodies], float)
        self._no_u = np.zeros((1, 3))
        self.records = module_force_record([b.name for b in bodies], "drag",
                                           "friction + pressure drag (eq. 4)")

    def wrenches_of(self, ws: WettedState, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(nb, 6) [m_Bo; f] of eq. (4) on each hull, in W, for the hulls' body velocities
        ω_WB, v_WBo (nb, 3)."""
        P = ws.panels
        if ws.surface is None:
            u = np.zeros_like(P.wetted_centroid)
        else:
            # The water velocity at the vertices comes with the surface (same pass over the
            # components); it is interpolated linearly to each wetted centroid.
            u = interpolate_on_panels(ws.p_WV, self._faces, ws.surface.velocity,
                                      P.panel_index, P.wetted_centroid)
        return _drag_kernel(P.wetted_centroid, P.unit_normal, P.wetted_area, u, ws.panel_body,
                            w, v, ws.p_WBo, self.rho, self.C_F, self.C_P)

    def calc(self, ev) -> np.ndarray:
        """The wrench rows (zero rows for dry hulls): `wrenches_of` in one compiled call."""
        ws = ev.results["wetted_surface"]
        P = ws.panels
        waves = ws.surface is not None
        w, v = ev.velocity(self._bodies)
        return _drag_pass(ws.p_WV, self._faces, ws.surface.velocity if waves else self._no_u,
                          waves, P.wetted_centroid, P.unit_normal, P.wetted_area,
                          P.panel_index, ws.panel_body, w, v, ws.p_WBo, self.rho, self.C_F,
                          self.C_P)

    @staticmethod
    def from_scenario(s, model) -> PanelDragSpec | None:
        return PanelDragSpec(s.environment.water_density) if s.effects.drag else None

    @classmethod
    def build(cls, spec: PanelDragSpec, model, wetted_surface) -> PanelDrag:
        drag = cls(spec.rho, wetted_surface.bodies, wetted_surface.panel_set.faces)
        drag._bodies = wetted_surface.hull_body_indices  # gathered once with the others
        return drag
