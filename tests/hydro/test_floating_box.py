"""A free-floating box module comes to rest at the analytic draught and heels under a
known moment as the analytic metacentric height says.

References: a wall-sided box of length L, breadth B and mass M floats at the draught
T = M / (ρ L B); its transverse metacentric height is GM = KB + BM − KG with KB = T/2,
BM = B² / (12 T); under a heeling moment M_h it rests at the heel φ with
M_h = M g sin φ (GM + ½ BM tan² φ) (wall-sided formula, exact while deck and bilge stay
out of and in the water).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.systems.framework import LeafSystem

from drake_launch.diagram.hull_forces import EffectSystem
from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.forces.ports import ForceList, declare_spatial_force_output
from drake_launch.hydro.linear_damping import LinearDamping
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario


class ConstantMoment(LeafSystem):
    """A constant moment about +x_W on one body: a heeling moment."""

    def __init__(self, body_index, moment):
        super().__init__()
        self.set_name("test_heeling_moment")
        self._out = ForceList([body_index])
        self._body = body_index
        self._m = np.array([moment, 0.0, 0.0])
        declare_spatial_force_output(self, self._calc, [self.time_ticket()])

    def _calc(self, context, output):
        output.set_value(self._out.make([(self._body, np.zeros(3), self._m)]))


def damper(builder, plant, bodies):
    """Linear damping near critical in heave, roll and pitch of the module (M = 43.6 t,
    C_heave = ρ g L B ≈ 7e5 N/m, GM ≈ 3.6 m): it only brings the box to rest, and it
    vanishes there, so the rest state is the static equilibrium of the hydrostatics."""
    return EffectSystem.AddToBuilder(
        builder, plant, LinearDamping.on_body(bodies["module"], (2e5, 2e5, 3e5),
                                              (4e5, 4e6, 4e6)), name="linear_damping_module")


def floating_box(*extra):
    # The module alone in the water far aft of the ramp (locked, out of reach), with its
    # centre of mass at mid-length so that it floats without trim.
    return make_scenario(
        "ramp.lock_angle_deg=20", "initial.module.placement=pose",
        "initial.module.position=[60.0, 0.0, -0.45]", "module.center_of_mass=[6.15, 0.0, 1.09]",
        "simulation.sample_rate=20", "effects.contact=false", *extra)


def test_box_floats_at_the_analytic_draught():
    s = floating_box("simulation.duration=40")
    m = s.module
    T = m.mass / (s.environment.water_density * m.length * m.breadth)
    r = run_launch(launch=make_launch_diagram(s, extra_forces=[damper]))
    # Keel depth at mid-length: CoM z minus z_G0 (level box).
    keel = r["module_z"] - m.center_of_mass[2]
    tail = r.time > 30.0
    # Released 0.16 m from equilibrium, at rest after 30 s.
    assert np.ptp(keel[tail]) < 1e-5
    # The hydrostatics are exact for a box, so the rest draught is the analytic one up to
    # the integrator's tolerance; 0.1 mm is 0.02 % of T.
    assert -np.mean(keel[tail]) == pytest.approx(T, abs=1e-4)
    assert T == pytest.approx(0.612, abs=1e-3)  # NOTES.md


def test_box_heels_as_its_metacentric_height_says():
    s = floating_box("simulation.duration=40")
    m, env = s.module, s.environment
    T = m.mass / (env.water_density * m.length * m.breadth)
    BM = m.breadth**2 / (12 * T)
    GM = T / 2 + BM - m.center_of_mass[2]
    phi = math.radians(4.0)
    M_h = m.mass * env.gravity * math.sin(phi) * (GM + 0.5 * BM * math.tan(phi) ** 2)

    def heel(builder, plant, bodies):
        return builder.AddSystem(ConstantMoment(int(bodies["module"].index()), M_h))

    r = run_launch(launch=make_launch_diagram(s, extra_forces=[heel, damper]))
    roll = r["module_roll_deg"]
    tail = r.time > 30.0
    assert np.ptp(roll[tail]) < 1e-4
    # The wall-sided formula is exact for this box; 0.005 deg of 4 deg is GM to 0.13 %
    # (about 5 mm of GM = 3.56 m), far tighter than any stability criterion needs.
    assert np.mean(roll[tail]) == pytest.approx(4.0, abs=0.005)
