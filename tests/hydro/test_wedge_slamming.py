"""The paper model's slamming force on a wedge: a user hull, a 20° deadrise V
prism, entering calm water at constant speed, against the momentum theories of water
entry for that wedge (von Kármán 1929, Wagner 1932).

Both theories give the force per unit length as d(m V)/dt of the flat-plate added mass
m = ½ ρ π c² of the wetted half-beam c at penetration z: von Kármán with c = z cot β
(the still water level), F_vK = ρ π V² z cot² β; Wagner with the water piled up,
c = (π/2) z cot β, F_W = (π²/4) F_vK. The paper's model (eq. 18: the added mass grows with
the wetted area, a wedge's S ∝ z) gives a force that does not grow with depth,
F = a33(T0) V² / T0 with a33(T0) the strip-theory added mass per unit length at the
reference draught T0: it lies between the two theories in the middle of the entry and
above or below them outside it. The force is evaluated at prescribed poses and velocity
(no dynamics: the slamming force is a function of the state), so the speed is exactly
constant.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely.geometry
import trimesh
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.hydro.strip_theory import section_coefficients
from tests.conftest import make_scenario

BETA = math.radians(20.0)
L, HALF_BEAM, HEIGHT = 12.0, 2.0, 2.0
T0 = 0.5  # reference draught: inside the V (chine at HALF_BEAM tan β = 0.73 m)
V = 2.0  # entry speed [m/s]


def wedge_stl(path):
    """The V prism along x_M: section keel (0, 0), chines (±b, b tan β), deck at HEIGHT."""
    chine = HALF_BEAM * math.tan(BETA)
    section = shapely.geometry.Polygon([(0.0, 0.0), (HALF_BEAM, chine), (HALF_BEAM, HEIGHT),
                                        (-HALF_BEAM, HEIGHT), (-HALF_BEAM, chine)])
    prism = trimesh.creation.extrude_polygon(section, L)  # (y, z) section extruded along z
    # (y, z, x) -> (x, y, z): the extrusion axis becomes x_M.
    prism.vertices = prism.vertices[:, [2, 0, 1]]
    prism.fix_normals()
    prism.export(path)
    return path


def scenario(tmp_path):
    rho = 1025.0
    c0 = T0 / math.tan(BETA)
    mass = rho * L * c0 * T0  # floats at T0: the immersed triangle c0 T0 per metre
    return make_scenario(
        "module.hydrodynamic_model=paper", f"module.hull_mesh={wedge_stl(tmp_path / 'w.stl')}",
        f"module.length={L}", f"module.breadth={2 * HALF_BEAM}", f"module.height={HEIGHT}",
        f"module.mass={mass}", f"module.center_of_mass=[{L / 2}, 0.0, 1.0]",
        "module.inertia=[2e4, 3e5, 3e5]", "occupants.seats=[6.0, 0.0, 1.0]",
        "contact.node_side_inset=0.5", "ramp.lock_angle_deg=20", "effects.contact=false",
        "initial.module.placement=pose")


def test_paper_slamming_on_a_wedge_against_von_karman_and_wagner(tmp_path):
    s = scenario(tmp_path)
    ld = make_launch_diagram(s)
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    slam = ld.effects["slamming"]
    row = [b.name for b in slam.bodies].index("module")
    (hull,) = [h for h in slam.hulls if h.name == "module"]
    rho = s.environment.water_density
    cot2 = 1.0 / math.tan(BETA) ** 2
    # The paper model's own momentum result: a33 of the reference section (Lewis, via the
    # same strip theory) over T0, times V².
    c0 = T0 / math.tan(BETA)
    _, a33, _ = section_coefficients(np.array([2 * c0]), np.array([T0]), np.array([c0 * T0]),
                                     rho)
    F_paper = a33[0] * V**2 / T0
    zs = np.linspace(0.02, 0.7, 35)  # penetration of the keel [m]
    F = []
    for z in zs:
        ld.plant.SetFreeBodyPose(pc, ld.bodies["module"], RigidTransform([40.0, 0.0, -z]))
        ld.plant.SetFreeBodySpatialVelocity(pc, ld.bodies["module"],
                                            SpatialVelocity(np.zeros(3), [0.0, 0.0, -V]))
        W = ld.output(ctx, "slamming.wrenches").reshape(-1, 6)
        F.append(W[row, 5] / L)  # vertical force per metre of length
    F = np.array(F)
    inside = zs < HALF_BEAM * math.tan(BETA) - 0.02  # the V part, before the chines
    # By hand, the model's force (`slamming.py`): Ṡ⁺/S0 · A33 · V with the V's sides
    # wetting at 2 L V / sin β and the two end walls (triangles z² cot β) at 4 z V cot β,
    # S0 = 2 L T0 / sin β + 2 T0² cot β, A33 the strip-theory sum over the length.
    S0 = 2 * L * T0 / math.sin(BETA) + 2 * T0**2 / math.tan(BETA)
    assert hull.S0 == pytest.approx(S0, rel=1e-6)  # T0 from brentq to 1e-10 m
    rate = 2 * L * V / math.sin(BETA) + 4 * zs * V / math.tan(BETA)
    F_model = rate / S0 * hull.A0[5, 5] * V / L
    np.testing.assert_allclose(F[inside], F_model[inside], rtol=1e-3)
    # The strip sum is the Lewis section's a33 per metre over the length (the prism has
    # one section), so per metre the sides alone give a33 V² / T0.
    assert hull.A0[5, 5] / L == pytest.approx(a33[0], rel=0.01)
    F_vK = rho * math.pi * V**2 * zs * cot2
    F_W = (math.pi**2 / 4) * F_vK
    # Between the two theories where the depth-independent force crosses them:
    # z ∈ [F/(π²/4 ρ π V² cot²β), F/(ρ π V² cot²β)], for this wedge 0.17 T0 .. 0.43 T0.
    z_W = F_paper / ((math.pi**2 / 4) * rho * math.pi * V**2 * cot2)
    z_vK = F_paper / (rho * math.pi * V**2 * cot2)
    assert z_W == pytest.approx(0.174 * T0, rel=0.02)
    between = (zs > z_W * 1.05) & (zs < z_vK * 0.95)
    assert between.sum() >= 5
    assert np.all((F[between] > F_vK[between]) & (F[between] < F_W[between]))
    # Over the whole entry to T0 the impulse per metre is a33(T0) V: 0.86 of von Kármán's
    # ½ ρ π c0² V (the Lewis triangle's added mass against the flat plate's), 0.35 of
    # Wagner's. Reported in the closing note; checked here as what the model is.
    impulse_ratio = a33[0] / (0.5 * rho * math.pi * c0**2)
    assert impulse_ratio == pytest.approx(0.857, abs=0.01)
    assert hull.S0 > 0
