"""`Hydrostatics`: pressure forces on the wetted panels (paper eq. 3, integrated exactly).

In still water the pressure is p = ρ g d, d the depth below z_W = 0; in waves (issue 4)
it is the hydrostatic plus the Froude–Krylov (incident-wave) pressure, p = ρ g (−z) +
p_dyn, evaluated at the corners of the wetted sub-triangles, which are clipped at the
instantaneous wave surface. Both are integrated with the exact linear rule of `panels.py`.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_launch.hydro.panels import integrate_linear_pressure
from drake_launch.hydro.wetted import WettedBody
from drake_launch.plant.ports import declare_spatial_force_output, make_force
from drake_launch.waves.field import WaveSnapshot


def panel_pressures(wb: WettedBody, waves: WaveSnapshot, rho: float, g: float) -> np.ndarray:
    """(s, 3) gauge pressure [Pa] at the corners of the wetted sub-triangles.

    Still water: ρ g d (d ≥ 0 the corner's depth, zero on the cut edge). Waves: hydrostatic
    plus Froude–Krylov, ρ g (−z) + p_dyn(x) with Wheeler stretching (waves/field.py).
    """
    sub = wb.panels.sub_vertices
    if waves.is_still:
        return rho * g * wb.panels.sub_depths
    pts = sub.reshape(-1, 3)
    _, p_dyn, _ = waves.kinematics(pts, want_velocity=False)
    p = rho * g * (-pts[:, 2]) + p_dyn
    # Corners on the cut edge are on the surface; numerical noise there must not pull.
    return np.maximum(p, 0.0).reshape(sub.shape[:-1])


class Hydrostatics(LeafSystem):
    """Hydrostatic (+ Froude–Krylov) pressure force on each hull.

    Input ports:
        wetted_surface: list of ``WettedBody`` from `WettedSurface`.
        wave_field: ``WaveSnapshot`` from `Waves`.

    Output ports:
        spatial_force: one ``ExternallyAppliedSpatialForce`` per hull, applied at the body
            origin Bo (moment about Bo), expressed in W.
    """

    def __init__(self, rho: float, g: float, n_bodies: int):
        super().__init__()
        self.rho = float(rho)
        self.g = float(g)
        self.n_bodies = n_bodies
        self._wetted = self.DeclareAbstractInputPort("wetted_surface", AbstractValue.Make([]))
        self._waves = self.DeclareAbstractInputPort(
            "wave_field", AbstractValue.Make(WaveSnapshot.model())
        )
        declare_spatial_force_output(
            self,
            self._calc,
            [self.input_port_ticket(self._wetted.get_index()),
             self.input_port_ticket(self._waves.get_index())],
        )

    def forces(self, wetted: list[WettedBody], waves: WaveSnapshot):
        """[(body_index, f_W, m_Bo_W)] for every hull."""
        out = []
        for wb in wetted:
            if wb.panels.is_dry:
                out.append((wb.spec.body_index, np.zeros(3), np.zeros(3)))
                continue
            p = panel_pressures(wb, waves, self.rho, self.g)
            f, m = integrate_linear_pressure(
                wb.panels.sub_vertices, wb.panels.sub_area_vectors, p, wb.p_WBo
            )
            s = wb.spec.displacement_fraction
            out.append((wb.spec.body_index, s * f, s * m))
        return out

    def _calc(self, context, output):
        wetted = self._wetted.Eval(context)
        waves = self._waves.Eval(context)
        output.set_value([make_force(i, f, m) for i, f, m in self.forces(wetted, waves)])

    @staticmethod
    def AddToBuilder(builder, wetted_surface, waves, rho: float, g: float) -> Hydrostatics:
        sys = builder.AddNamedSystem(
            "hydrostatics", Hydrostatics(rho, g, len(wetted_surface.bodies))
        )
        builder.Connect(wetted_surface.GetOutputPort("wetted_surface"),
                        sys.GetInputPort("wetted_surface"))
        builder.Connect(waves.GetOutputPort("wave_field"), sys.GetInputPort("wave_field"))
        return sys
