"""With every dissipative term off (no drag, no contact damping, no friction, no stop
damping) the launch conserves mechanical energy.

Energy = kinetic + gravity (Drake's) + buoyancy potential + contact and stop spring
energy. The buoyancy potential of a hull is U = ρ g φ ∫_imm (−z) dV = ρ g φ V (−z_B),
computed here from trimesh's capped slice of the hull (independent of our panels); the
force −∇U is the hydrostatic force, so U is exact for still water.
"""

from __future__ import annotations

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario, sliced_volume


def buoyancy_potential(ld, pc, rho, g):
    U = 0.0
    for hb in ld.effects["wetted_surface"].bodies:
        X = ld.plant.EvalBodyPoseInWorld(pc, ld.plant.get_body(_index(hb.body_index)))
        mesh = hb.hull.to_trimesh()
        mesh.apply_transform(X.GetAsMatrix4())
        vol, c = sliced_volume(mesh)
        U += rho * g * hb.displacement_fraction * vol * (-c[2])
    return U


def _index(i):
    from pydrake.multibody.tree import BodyIndex

    return BodyIndex(int(i))


def spring_potential(ld, pc, s):
    contact = ld.effects["node_contact"]
    # The poses and velocities of the contact's bodies, read from the plant.
    X = [ld.plant.EvalBodyPoseInWorld(pc, ld.plant.get_body(_index(i)))
         for i in contact.body_indices]
    V = [ld.plant.EvalBodySpatialVelocityInWorld(pc, ld.plant.get_body(_index(i)))
         for i in contact.body_indices]
    pen = contact.evaluate(np.array([x.rotation().matrix() for x in X]),
                           np.array([x.translation() for x in X]),
                           np.array([v.rotational() for v in V]),
                           np.array([v.translational() for v in V])).penetration
    E, Rmax = s.contact.stiffness, s.contact.max_force
    d_cap = Rmax / E
    U = np.where(pen <= d_cap, 0.5 * E * pen**2, 0.5 * E * d_cap**2 + Rmax * (pen - d_cap))
    U = float(U.sum())
    theta = ld.hinge.get_angle(pc)
    hi = np.radians(s.ramp.max_angle_deg)
    if theta > hi:
        U += 0.5 * s.ramp.stop_stiffness * (theta - hi) ** 2
    return U


@pytest.mark.slow
def test_energy_is_conserved_without_dissipation():
    s = make_scenario(
        "effects.drag=false", "contact.damping=0", "contact.friction=0",
        # Slamming dissipates and a wetted-area-scaled added mass is not conservative:
        # both belong to the contact tests, not to this one.
        "effects.added_mass=false", "effects.slamming=false",
        "ramp.stop_damping=0", "initial.module.station=0.3", "simulation.duration=1.5",
        "simulation.integrator=runge_kutta5", "simulation.accuracy=1e-8",
        "simulation.max_step=0.005", "simulation.sample_rate=50")
    ld = make_launch_diagram(s)
    run_launch(launch=ld)
    rec = ld.systems["recorder"]
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    rho, g = s.environment.water_density, s.environment.gravity
    E, KE = [], []
    for x in rec.x:
        ld.plant.SetPositionsAndVelocities(pc, x)
        ke = ld.plant.CalcKineticEnergy(pc)
        pe = ld.plant.CalcPotentialEnergy(pc)
        E.append(ke + pe + buoyancy_potential(ld, pc, rho, g) + spring_potential(ld, pc, s))
        KE.append(ke)
    E, KE = np.array(E), np.array(KE)
    # The module reaches the water (t ~ 1.3 s) and the ramp swings: every term takes part.
    assert KE.max() > 5e5
    # Drift relative to the energy exchanged (the peak kinetic energy): the total energy
    # depends on the datum of the potentials, the exchanged energy does not.
    drift = np.max(np.abs(E - E[0])) / KE.max()
    assert drift < 1e-3
