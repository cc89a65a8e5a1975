"""`PanelDrag`: friction and pressure drag on the wetted panels (paper eqs. 4–5).

For a wetted panel with outward unit normal n, wetted area S_wet and velocity relative to
the water v = v_panel − u_water at the centroid of its wetted part:

    V_n = (v · n) n,   V_T = v − V_n                                  (eq. 5)
    R_HD = −½ ρ (C_F |V_T| V_T + C_P |V_n| V_n) S_wet                 (eq. 4)

applied at that centroid. As in the paper, every wetted panel takes its share, leeward
faces included.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.framework import LeafSystem

from drake_launch.hydro.panels import cross
from drake_launch.hydro.wetted import WettedBody
from drake_launch.plant.ports import (
    declare_spatial_force_output,
    make_force,
    velocity_arrays,
)
from drake_launch.waves.field import WaveSnapshot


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


class PanelDrag(LeafSystem):
    """Friction and pressure drag on each hull.

    Input ports:
        wetted_surface: list of ``WettedBody`` from `WettedSurface`.
        body_spatial_velocities: the plant's V_WB.
        wave_field: ``WaveSnapshot`` (the water velocity at the panel centroids).

    Output ports:
        spatial_force: one ``ExternallyAppliedSpatialForce`` per hull, at Bo, in W.
    """

    def __init__(self, rho: float):
        super().__init__()
        self.rho = float(rho)
        self._wetted = self.DeclareAbstractInputPort("wetted_surface", AbstractValue.Make([]))
        self._vels = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()])
        )
        self._waves = self.DeclareAbstractInputPort(
            "wave_field", AbstractValue.Make(WaveSnapshot.model())
        )
        declare_spatial_force_output(
            self,
            self._calc,
            [self.input_port_ticket(p.get_index()) for p in (self._wetted, self._vels, self._waves)],
        )

    def forces(self, wetted: list[WettedBody], vels, waves: WaveSnapshot):
        out = []
        for wb in wetted:
            pan = wb.panels
            if pan.is_dry or (wb.spec.C_F == 0 and wb.spec.C_P == 0):
                out.append((wb.spec.body_index, np.zeros(3), np.zeros(3)))
                continue
            w, v0 = velocity_arrays(vels[wb.spec.body_index])
            r = pan.wetted_centroid - wb.p_WBo
            v = v0 + cross(w, r)
            if not waves.is_still:
                _, _, u = waves.kinematics(pan.wetted_centroid, want_velocity=True)
                v = v - u
            f = panel_drag(v, pan.unit_normal, pan.wetted_area, self.rho, wb.spec.C_F, wb.spec.C_P)
            out.append((wb.spec.body_index, f.sum(axis=0), cross(r, f).sum(axis=0)))
        return out

    def _calc(self, context, output):
        out = self.forces(self._wetted.Eval(context), self._vels.Eval(context),
                          self._waves.Eval(context))
        output.set_value([make_force(i, f, m) for i, f, m in out])

    @staticmethod
    def AddToBuilder(builder, plant, wetted_surface, waves, rho: float) -> PanelDrag:
        sys = builder.AddNamedSystem("panel_drag", PanelDrag(rho))
        builder.Connect(wetted_surface.GetOutputPort("wetted_surface"),
                        sys.GetInputPort("wetted_surface"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        sys.GetInputPort("body_spatial_velocities"))
        builder.Connect(waves.GetOutputPort("wave_field"), sys.GetInputPort("wave_field"))
        return sys
