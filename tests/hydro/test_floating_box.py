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
from drake_launch.hydro.hydrostatics import Hydrostatics
from drake_launch.hydro.linear_damping import LinearDamping
from drake_launch.sim.run import run_launch
from tests.conftest import (
    Rx,
    Ry,
    Rz,
    box_evaluation,
    box_mesh,
    make_scenario,
    sliced_volume,
    transform,
)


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
    assert T == pytest.approx(0.612, abs=1e-3)  # docs/paper_data.md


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


# -- the effect on hand-built arrays ---------------------------------------------------------


@pytest.mark.parametrize("fraction", [1.0, 0.25])
def test_hydrostatics_of_a_level_box_is_its_buoyancy_at_its_centre(fraction):
    """A box L x B x H, yawed 30°, level at draught T: F = φ ρ g L B T upwards, through
    the centre of the immersed block, (L/2, B/2, T/2) above the keel corner in body axes;
    the moment about the body origin is p_BoCB × F. By hand, no Diagram."""
    L, B, H, T, rho, g = 8.0, 3.0, 2.0, 0.7, 1025.0, 9.81
    R, p = Rz(math.radians(30.0)), np.array([4.0, -2.0, -T])
    ev, _, body = box_evaluation([L, B, H], R, p, displacement_fraction=fraction)
    effect = Hydrostatics(rho, g, [body])
    assert effect.body_indices == (1,)
    (W,) = effect.wrenches(effect.calc(ev))
    F = np.array([0.0, 0.0, fraction * rho * g * L * B * T])
    c = p + R @ np.array([L / 2, B / 2, T / 2])  # the immersed block's centre, z = −T/2
    # The clipped panels are integrated exactly (pressure linear in depth): round-off only,
    # 1e-12 of the force (and of the force times the box's size for the moment).
    np.testing.assert_allclose(W[3:], F, rtol=0, atol=1e-12 * F[2])
    np.testing.assert_allclose(W[:3], np.cross(c - p, F), rtol=0, atol=1e-12 * F[2] * L)


def test_hydrostatics_of_a_heeled_box_against_trimesh():
    """Heeled 12° and pitched 3°: the buoyancy ρ g V and its line of action through the
    centre of the immersed volume, both from trimesh's capped slice of the same box (an
    independent computation: divergence theorem on the sliced mesh)."""
    L, B, H, rho, g = 8.0, 3.0, 2.0, 1025.0, 9.81
    R = Rx(math.radians(12.0)) @ Ry(math.radians(3.0))
    p = np.array([1.0, 0.5, -0.9])
    ev, _, body = box_evaluation([L, B, H], R, p)
    effect = Hydrostatics(rho, g, [body])
    (W,) = effect.wrenches(effect.calc(ev))
    V, c = sliced_volume(transform(box_mesh([0, 0, 0], [L, B, H]), R, p))
    F = np.array([0.0, 0.0, rho * g * V])
    # Both exact for a polyhedron: agreement to round-off (1e-9 relative leaves room for
    # trimesh's slicing arithmetic, still 1e5 times below a panel's share of the force).
    np.testing.assert_allclose(W[3:], F, rtol=0, atol=1e-9 * F[2])
    np.testing.assert_allclose(W[:3], np.cross(c - p, F), rtol=0, atol=1e-9 * F[2] * L)
