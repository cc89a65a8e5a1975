"""`WettedSurface`: clips every hull at the instantaneous water surface, once per evaluation.

Hydrostatics, drag, added mass and slamming all need the wetted part of the same panels;
computing it in one cached output keeps each of those systems to its own physics.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from drake_launch.hydro.bodies import HydroBody
from drake_launch.hydro.panels import WettedPanels, cross, wet_panels
from drake_launch.plant.ports import declare_pose_inputs, pose_arrays
from drake_launch.waves.field import WaveSnapshot


@dataclasses.dataclass
class WettedBody:
    """The wetted surface of one hull at one instant, all in W."""

    spec: HydroBody
    R_WB: np.ndarray
    p_WBo: np.ndarray
    panels: WettedPanels

    @property
    def wetted_area(self) -> float:
        return self.panels.total_wetted_area


class WettedSurface(LeafSystem):
    """Wetted panels of every hull, clipped exactly at the water surface.

    Input ports:
        body_poses: the plant's body poses X_WB.
        wave_field: ``WaveSnapshot`` from the `Waves` system (still water has none).

    Output ports:
        wetted_surface: list of ``WettedBody`` (one per hull, in the order given).
        wetted_area: vector, wetted area of each hull [m²].
    """

    def __init__(self, bodies: list[HydroBody]):
        super().__init__()
        self.bodies = list(bodies)
        self._poses, _ = declare_pose_inputs(self, with_velocities=False)
        self._waves = self.DeclareAbstractInputPort(
            "wave_field", AbstractValue.Make(WaveSnapshot.model())
        )
        # Rigid hulls: panel area vectors, normals and areas are fixed in B.
        self._hulls = []
        for b in self.bodies:
            T = b.hull.triangles_B
            S_B = 0.5 * cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
            A = np.sqrt((S_B * S_B).sum(axis=1))
            self._hulls.append((b.hull.vertices_B, b.hull.faces, S_B, S_B / A[:, None], A))
        prereq = {
            self.input_port_ticket(self._poses.get_index()),
            self.input_port_ticket(self._waves.get_index()),
        }
        self._cache = self.DeclareCacheEntry(
            "wetted",
            ValueProducer(lambda: AbstractValue.Make([]), self._calc_wetted),
            prerequisites_of_calc=prereq,
        )
        self.DeclareAbstractOutputPort(
            "wetted_surface",
            lambda: AbstractValue.Make([]),
            lambda ctx, out: out.set_value(self._cache.Eval(ctx)),
            prerequisites_of_calc={self._cache.ticket()},
        )
        self.DeclareVectorOutputPort(
            "wetted_area",
            BasicVector(len(self.bodies)),
            self._calc_area,
            prerequisites_of_calc={self._cache.ticket()},
        )

    def _calc_wetted(self, context, value):
        poses = self._poses.Eval(context)
        waves: WaveSnapshot = self._waves.Eval(context)
        out = []
        for spec, (V_B, faces, S_B, n_B, A) in zip(self.bodies, self._hulls):
            R, p = pose_arrays(poses[spec.body_index])
            V_W = V_B @ R.T + p
            if waves.is_still:
                depth_v = -V_W[:, 2]
            else:
                depth_v = waves.elevation(V_W) - V_W[:, 2]
            if depth_v.max() <= 0.0:
                panels = WettedPanels.empty()
            else:
                panels = wet_panels(V_W, faces, depth_v, S_B @ R.T, n_B @ R.T, A)
            out.append(WettedBody(spec, R, p, panels))
        value.set_value(out)

    def _calc_area(self, context, output):
        wetted = self._cache.Eval(context)
        output.SetFromVector(np.array([w.wetted_area for w in wetted]))

    @staticmethod
    def AddToBuilder(builder, plant, waves, bodies: list[HydroBody]) -> WettedSurface:
        sys = builder.AddNamedSystem("wetted_surface", WettedSurface(bodies))
        builder.Connect(plant.get_body_poses_output_port(), sys.GetInputPort("body_poses"))
        builder.Connect(waves.GetOutputPort("wave_field"), sys.GetInputPort("wave_field"))
        return sys
