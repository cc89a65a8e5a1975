"""`WettedSurface`: clips every hull at the instantaneous water surface, once per evaluation.

Hydrostatics, drag, added mass, slamming and wind all need the wetted part of the same
panels; computing it in one cached output keeps each of those systems to its own physics.
All hulls (`hydro.bodies.hydro_bodies`) are one `PanelSet` and are clipped together.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_launch.forces.effect import Effect
from drake_launch.forces.records import Column, Record, SummaryInput, first_time
from drake_launch.geometry.panels import (
    PanelSet,
    WetBuffers,
    WettedPanels,
    place_vertices,
    wet_hulls_into,
)
from drake_launch.hydro.bodies import HydroBody, hydro_bodies
from drake_launch.model import kinematics
from drake_launch.waves.field import SurfaceKinematics, WaveSnapshot


@dataclasses.dataclass
class WettedState:
    """The wetted surface of all hulls at one instant, in W.

    Attributes:
        bodies: the hulls (HydroBody), in PanelSet order.
        R_WB, p_WBo: (nb, 3, 3), (nb, 3) pose of each hull's body.
        p_WV: (nv, 3) all hull vertices in W.
        panels: the wetted panels of all hulls together.
        panel_body: (m,) hull of each wetted panel; sub_body: (s,) of each sub-triangle.
        wetted_area: (nb,) wetted area of each hull [m²].
        wetted_centroid: (nb, 3) centroid of each hull's wetted area in W [m] (its body
            origin while it is dry).
        vertex_depth: (nv,) depth of each vertex below the local surface [m].
        surface: in waves, the `SurfaceKinematics` at the vertices (None in still water).
    """

    bodies: list
    R_WB: np.ndarray
    p_WBo: np.ndarray
    p_WV: np.ndarray
    panels: WettedPanels
    panel_body: np.ndarray
    sub_body: np.ndarray
    wetted_area: np.ndarray
    wetted_centroid: np.ndarray
    vertex_depth: np.ndarray = None
    surface: SurfaceKinematics | None = None


def wet_hulls(panel_set: PanelSet, bodies: list, R_WB: np.ndarray, p_WBo: np.ndarray,
              waves: WaveSnapshot, buffers: WetBuffers | None = None) -> WettedState:
    """Clip all hulls with body poses R_WB, p_WBo at the water surface of ``waves``.

    ``buffers``: where the wetted panels are written (`geometry.panels.WetBuffers`); the
    state's panel arrays then view them until the next call with the same buffers
    (fresh ones when None)."""
    ps = panel_set
    nv = len(ps.p_BV_B)
    if buffers is None:
        buffers = WetBuffers(len(ps.faces), nv, len(p_WBo))
    p_WV = np.empty((nv, 3))
    place_vertices(ps.p_BV_B, ps.vertex_body, R_WB, p_WBo, p_WV)
    surface = None
    if waves.is_still:
        depth_v = -p_WV[:, 2]
        extra = buffers.zeros_v
    else:
        surface = waves.hull_surface(p_WV, ps.grid, R_WB, p_WBo)
        depth_v = surface.zeta - p_WV[:, 2]
        extra = surface.pressure_correction
    B = buffers
    area = np.empty(len(p_WBo))
    centroid = np.empty((len(p_WBo), 3))
    ns, nw = wet_hulls_into(p_WV, depth_v, ps.faces, ps.face_body, ps.S_B, ps.n_B, R_WB,
                            ps.area, extra, p_WBo, B.sub, B.subd, B.subS, B.subp, B.subx,
                            B.subb, B.index, B.wa, B.wc, B.wn, B.pb, area, centroid)
    panels = WettedPanels(sub_vertices=B.sub[:ns], sub_depths=B.subd[:ns],
                          sub_area_vectors=B.subS[:ns], sub_panel=B.subp[:ns],
                          panel_index=B.index[:nw], wetted_area=B.wa[:nw],
                          wetted_centroid=B.wc[:nw], unit_normal=B.wn[:nw],
                          sub_extra=B.subx[:ns])
    return WettedState(bodies, R_WB, p_WBo, p_WV, panels, B.pb[:nw], B.subb[:ns], area,
                       centroid, depth_v, surface)


def wetted_area_column(hull: str) -> str:
    """The timeseries column of a hull's wetted area [m²]."""
    return f"{hull}_wetted_area"


@dataclasses.dataclass(frozen=True)
class WettedSurfaceSpec:
    """The hulls to clip (`hydro.bodies.hydro_bodies`)."""

    bodies: tuple[HydroBody, ...]


def _entry_summary(x: SummaryInput) -> dict:
    """Water entry: the first step with the module wetted, and its velocity then (absolute
    and relative to the water at its centre of mass)."""
    c = x.columns
    if wetted_area_column("module") not in c:
        return {}
    entry = first_time(x.t, c[wetted_area_column("module")] > 0.0)
    v = v_rel = None
    if entry is not None:
        k = int(np.flatnonzero(x.t == entry)[0])
        v = [float(c[n][k]) for n in kinematics.MODULE_VELOCITY]
        v_rel = [float(c[n][k]) for n in kinematics.MODULE_RELATIVE_VELOCITY]
    return {"water_entry_time": entry, "module_velocity_at_water_entry": v,
            "module_velocity_relative_to_water_at_entry": v_rel}


class WettedSurface(Effect):
    """Wetted panels of every hull, clipped exactly at the water surface (a stage: no
    force of its own).

    Result: the ``WettedState`` of all hulls. Outputs: ``wetted_area``, wetted area of
    each hull [m²] (in the order given); ``wetted_centroid``, the centroid of each hull's
    wetted area in W, 3 per hull [m] (the body origin while dry).

    Records: ``<hull>_wetted_area`` [m²] of each hull; summary: the water entry time and
    the module's velocity at entry.
    """

    NAME = "wetted_surface"
    UPSTREAM = ()

    def __init__(self, bodies: list[HydroBody]):
        self.bodies = list(bodies)
        self.panel_set = PanelSet.from_hulls([b.hull for b in self.bodies])
        self.hull_body_indices = np.array([b.body_index for b in self.bodies], np.int64)
        self.buffers = WetBuffers(len(self.panel_set.faces), len(self.panel_set.p_BV_B),
                                  len(self.bodies))
        self.outputs = {"wetted_area": len(self.bodies),
                        "wetted_centroid": 3 * len(self.bodies)}
        self.records = (Record("wetted_area", tuple(
            Column(wetted_area_column(b.name), "m^2", f"wetted area of the {b.name} hull", k)
            for k, b in enumerate(self.bodies)), summary=_entry_summary),)

    def hull_index(self, name: str) -> int | None:
        """Row of hull ``name`` in the panel set (and in `wetted_area`), or None."""
        names = [b.name for b in self.bodies]
        return names.index(name) if name in names else None

    def calc(self, ev) -> WettedState:
        R, p = ev.pose(self.hull_body_indices)
        return wet_hulls(self.panel_set, self.bodies, R, p, ev.waves, self.buffers)

    def output(self, name: str, ws: WettedState) -> np.ndarray:
        if name == "wetted_area":
            return ws.wetted_area
        if name == "wetted_centroid":
            return ws.wetted_centroid.ravel()
        raise KeyError(name)

    @staticmethod
    def from_scenario(s, model) -> WettedSurfaceSpec | None:
        """Present when a panel force needs it (hydrostatics or drag)."""
        if not (s.effects.hydrostatics or s.effects.drag):
            return None
        return WettedSurfaceSpec(tuple(hydro_bodies(s, model)))

    @classmethod
    def build(cls, spec: WettedSurfaceSpec, model) -> WettedSurface:
        return cls(list(spec.bodies))
