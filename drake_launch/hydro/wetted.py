"""`WettedSurface`: clips every hull at the instantaneous water surface, once per evaluation.

Hydrostatics, drag, added mass and slamming all need the wetted part of the same panels;
computing it in one cached output keeps each of those systems to its own physics. All
hulls are one `PanelSet` and are clipped together.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_launch.hydro.bodies import HydroBody
from drake_launch.hydro.panels import PanelSet, WettedPanels, per_body_sum, place, wet_panels
from drake_launch.plant.ports import declare_pose_inputs, pose_arrays
from drake_launch.waves.field import WaveSnapshot


@dataclasses.dataclass
class WettedState:
    """The wetted surface of all hulls at one instant, in W.

    Attributes:
        bodies: the hulls (HydroBody), in PanelSet order.
        R, p: (nb, 3, 3), (nb, 3) pose of each hull's body (R_WB, p_WBo).
        V_W: (nv, 3) all hull vertices in W.
        panels: the wetted panels of all hulls together.
        panel_body: (m,) hull of each wetted panel; sub_body: (s,) of each sub-triangle.
        wetted_area: (nb,) wetted area of each hull [m²].
        vertex_depth: (nv,) depth of each vertex below the local surface [m].
        surface: in waves, (ζ, ∂ζ/∂t, ∂ζ/∂x, ∂ζ/∂y, c, u) at the vertices (else None).
    """

    bodies: list
    R: np.ndarray
    p: np.ndarray
    V_W: np.ndarray
    panels: WettedPanels
    panel_body: np.ndarray
    sub_body: np.ndarray
    wetted_area: np.ndarray
    vertex_depth: np.ndarray = None
    surface: tuple = None  # in waves: (ζ, ζ_t, ζ_x, ζ_y, c, u) at the vertices



def wet_hulls(panel_set: PanelSet, bodies: list, R: np.ndarray, p: np.ndarray,
              waves: WaveSnapshot) -> WettedState:
    """Clip all hulls with body poses R, p at the water surface of ``waves``."""
    V_W, S_W, n_W = place(panel_set, R, p)
    surface = None
    if waves.is_still:
        depth_v = -V_W[:, 2]
        extra = None
    else:
        surface = waves.surface(V_W)  # ζ, ζ_t, ζ_x, ζ_y, pressure correction, u
        depth_v = surface[0] - V_W[:, 2]
        extra = surface[4]
    panels = wet_panels(V_W, panel_set.faces, depth_v, S_W, n_W, panel_set.area, extra)
    panel_body = panel_set.face_body[panels.panel_index]
    nb = len(bodies)
    return WettedState(bodies, R, p, V_W, panels, panel_body, panel_body[panels.sub_panel],
                       per_body_sum(panels.wetted_area, panel_body, nb), depth_v, surface)


class WettedSurface(LeafSystem):
    """Wetted panels of every hull, clipped exactly at the water surface.

    Input ports:
        body_poses: the plant's body poses X_WB.
        wave_field: ``WaveSnapshot`` from the `Waves` system (still water has none).

    Output ports:
        wetted_surface: ``WettedState`` of all hulls.
        wetted_area: vector, wetted area of each hull [m²] (in the order given).
    """

    def __init__(self, bodies: list[HydroBody]):
        super().__init__()
        self.bodies = list(bodies)
        self.panel_set = PanelSet.from_hulls([b.hull for b in self.bodies])
        self.body_indices = [b.body_index for b in self.bodies]
        self._R = np.zeros((len(bodies), 3, 3))
        self._p = np.zeros((len(bodies), 3))
        self._poses, _ = declare_pose_inputs(self, with_velocities=False)
        self._waves = self.DeclareAbstractInputPort(
            "wave_field", AbstractValue.Make(WaveSnapshot.model())
        )
        prereq = {
            self.input_port_ticket(self._poses.get_index()),
            self.input_port_ticket(self._waves.get_index()),
        }
        self._surface = self.DeclareAbstractOutputPort(
            "wetted_surface",
            lambda: AbstractValue.Make(None),
            self.CalcWettedSurface,
            prerequisites_of_calc=prereq,
        )
        self.DeclareVectorOutputPort(
            "wetted_area",
            BasicVector(len(self.bodies)),
            self._calc_area,
            prerequisites_of_calc=prereq,
        )

    def CalcWettedSurface(self, context, value):
        poses = self._poses.Eval(context)
        R, p = self._R.copy(), self._p.copy()
        pose_arrays(poses, self.body_indices, R, p)
        value.set_value(wet_hulls(self.panel_set, self.bodies, R, p, self._waves.Eval(context)))

    def _calc_area(self, context, output):
        output.SetFromVector(self._surface.Eval(context).wetted_area)

    @staticmethod
    def AddToBuilder(builder, plant, waves, bodies: list[HydroBody]) -> WettedSurface:
        sys = builder.AddNamedSystem("wetted_surface", WettedSurface(bodies))
        builder.Connect(plant.get_body_poses_output_port(), sys.GetInputPort("body_poses"))
        builder.Connect(waves.GetOutputPort("wave_field"), sys.GetInputPort("wave_field"))
        return sys
