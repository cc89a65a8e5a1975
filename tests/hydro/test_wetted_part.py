"""Added mass and slamming where the hull is wetted: the wetted area's
growth face by face against closed forms, the slamming force's line of action through
where the area grows, and the added mass carried with the wetted part (its heave–pitch
coupling follows the wetted end, as strip theory at the actual pose says)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.geometry.hull import make_box_hull
from drake_launch.geometry.panels import PanelSet, place, wetted_area_rates
from drake_launch.hydro.reference import shift_added_mass
from drake_launch.hydro.strip_theory import strip_added_mass
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from tests.conftest import SCENARIO1, Ry, Rz, box_evaluation, make_scenario

L, B, H = 12.3, 5.65, 2.5


def box_rates(R, p, w, v):
    hull = make_box_hull("box", [-L / 2, -B / 2, -H / 2], [L / 2, B / 2, H / 2], 0.5)
    ps = PanelSet.from_hulls([hull])
    p_WV, _, _ = place(ps, R[None], p[None])
    z = np.zeros(len(p_WV))
    return wetted_area_rates(p_WV, ps.vertex_body, ps.faces, ps.face_body, p[None], w[None],
                             v[None], -p_WV[:, 2], z, z, z, 1e-4, p[None])


def test_a_pitching_box_wets_one_end_while_the_other_dries():
    """A box floating level with its centre on the water line, pitching at ω about y: each
    side wall wets at ∫_0^{L/2} ω x dx = ω L²/8 and the end going down at ω (L/2) B; the
    other halves dry as fast, so the net rate is zero and the growth is not."""
    omega = 0.3
    r = box_rates(np.eye(3), np.zeros(3), np.array([0.0, omega, 0.0]), np.zeros(3))
    growth = 2 * omega * L**2 / 8 + omega * (L / 2) * B
    assert r.net[0] == pytest.approx(0.0, abs=1e-6 * growth)
    # The faces straddling the water line at the far corners change slope within ±h:
    # the central difference is exact to O(h²) for every face (1e-6 relative).
    assert r.growth[0] == pytest.approx(growth, rel=1e-6)
    # Where: the end going down (+x: ω_y > 0 lowers +x) and the forward halves of the walls.
    x_wall = 2 * L / 6  # centroid of ∫ x · x dx / ∫ x dx over [0, L/2]
    x_expected = (2 * omega * L**2 / 8 * x_wall + omega * L / 2 * B * L / 2) / growth
    # Each face's growth sits at its cut's midpoint: on the walls the rate varies along a
    # cut (ω x), so the midpoint rule over 0.5 m panels errs by about Δx²/12 of arm per
    # face (observed 0.9 mm): 5 mm.
    assert r.growth_point[0] == pytest.approx([x_expected, 0.0, 0.0], abs=5e-3)


def test_a_sinking_box_grows_everywhere_and_the_net_rate_is_the_growth():
    r = box_rates(np.eye(3), np.array([0.0, 0.0, 0.3]), np.zeros(3), np.array([0, 0, -2.0]))
    assert r.growth[0] == pytest.approx(2.0 * 2 * (L + B), rel=1e-9)  # perimeter × speed
    assert r.net[0] == pytest.approx(r.growth[0], rel=1e-12)


PHI = math.radians(8.0)  # bow-down pitch of the dropped box
W0 = -3.0


def bow_drop_scenario():
    """The module box dropped bow (leading end, +x_M) first at 8° of pitch, its rotation
    frozen (fixture `rotation_frozen_by_inertia`), with an added mass that is central
    about the wetted-area centroid C0 of the floating state: isotropic in translation
    (a), no rotational part there."""
    s = make_scenario(
        "ramp.lock_angle_deg=20", "effects.contact=false", "effects.drag=false",
        "initial.module.placement=pose", "module.center_of_mass=[6.15, 0.0, 1.25]",
        "module.inertia=[1e12, 1e12, 1e12]", "simulation.duration=0.12",
        "simulation.sample_rate=1000", f"initial.module.rpy_deg=[0, {math.degrees(PHI)}, 0]",
        f"initial.module.velocity=[0, 0, {W0}]")
    rho = s.environment.water_density
    T = s.module.mass / (rho * L * B)
    # C0 of the level floating box by hand: bottom at z = 0, walls at T/2.
    z_C0 = 2 * (L + B) * T * (T / 2) / (L * B + 2 * (L + B) * T)
    r0 = np.array([L / 2, 0.0, z_C0]) - np.array(s.module.center_of_mass)
    a = 5.0e4
    A_C0 = np.diag([0.0, 0.0, 0.0, a, a, a])  # Drake order [rot; trans]
    A0 = shift_added_mass(A_C0, r0)  # about the centre of mass
    naval = [3, 4, 5, 0, 1, 2]
    s.module.added_mass = A0[np.ix_(naval, naval)].ravel().tolist()
    lowest = (Ry(PHI) @ np.array([L, 0.0, 0.0]))[2]
    s.initial.module.position = [60.0, 0.0, 1e-3 - lowest]
    return s


@pytest.mark.usefixtures("rotation_frozen_by_inertia")
def test_slamming_acts_where_the_wetted_area_grows():
    """While the bow enters, the new wetted area lies on three lines, by hand: the cut
    across the bottom at d/sin φ from the bow edge (rate B ḋ/sin φ), the cut across the
    bow's end wall at d/cos φ up (B ḋ/cos φ), and the hypotenuses of the two wetted
    triangles on the side walls (d ḋ/(sin φ cos φ) each, at their midpoints). The slamming
    force must act at their rate-weighted centroid G: its moment about the module's origin
    is p_MoG × F."""
    s = bow_drop_scenario()
    ld = make_launch_diagram(s)
    run_launch(launch=ld)
    recorder, slam = ld.systems["recorder"], ld.effects["slamming"]
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    row = [b.name for b in slam.bodies].index("module")
    sn, cs = math.sin(PHI), math.cos(PHI)
    checked = 0
    for k in range(len(recorder.t)):
        ld.plant.SetPositionsAndVelocities(pc, recorder.x[k])
        W = ld.output(ctx, "slamming.wrenches").reshape(-1, 6)
        m_Mo, f = W[row, :3], W[row, 3:]
        X = ld.plant.EvalBodyPoseInWorld(pc, ld.bodies["module"]).GetAsMatrix4()
        d = -(X[:3, :3] @ np.array([L, 0.0, 0.0]) + X[:3, 3])[2]  # bow edge's depth
        if not (0.02 < d < 0.5) or np.linalg.norm(f) < 1e3:
            continue  # entered, and still on the bow's end wall and bottom only
        rb, re, rs = B / sn, B / cs, d / (sn * cs)  # rates per unit ḋ
        G_M = (rb * np.array([L - d / sn, 0, 0]) + re * np.array([L, 0, d / cs])
               + 2 * rs * np.array([L - d / (2 * sn), 0, d / (2 * cs)])) / (rb + re + 2 * rs)
        p_MoG_W = X[:3, :3] @ G_M
        # 5 mm of moment arm: the finite-difference step (1e-4 s at 3 m/s) and the
        # kernel's cut midpoints, exact for the straight cut lines of a box.
        assert np.linalg.norm(m_Mo - np.cross(p_MoG_W, f)) < 5e-3 * np.linalg.norm(f)
        # And not where the old model put it (the centre of mass, ~6 m aft of G).
        p_MoBcm_W = X[:3, :3] @ np.array(s.module.center_of_mass)
        assert np.linalg.norm(m_Mo - np.cross(p_MoBcm_W, f)) > 1.0 * np.linalg.norm(f)
        checked += 1
    assert checked >= 5


def test_added_mass_is_A0_at_the_reference_and_follows_the_wetted_end():
    """At its floating reference state the module's added mass is A0 (strip theory about
    its centre of mass). Entering bow first in scenario 1 (t = 1.8–2.5 s), its heave–pitch
    coupling A35 has the sign of strip theory evaluated at the actual pose (water at the bow:
    negative about the centre of mass, as −Σ a33 x Δx with x > 0 forward), where eq. (18)
    applied to the level-floating matrix about the centre of mass has the other sign."""
    s = load_scenario(SCENARIO1, ["simulation.duration=2.5"])
    ld = make_launch_diagram(s)
    run_launch(launch=ld)
    am = ld.effects["added_mass"]
    (h,) = [h for h in am.hulls if h.name == "module"]
    assert h.A0[5, 1] > 0.0  # level floating, centre of mass forward of mid-length
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    rec = ld.systems["recorder"]
    for t in (1.8, 2.0, 2.2, 2.5):
        i = int(np.argmin(np.abs(np.array(rec.t) - t)))
        ld.plant.SetPositionsAndVelocities(pc, rec.x[i])
        areas = ld.output(ctx, "wetted_surface.wetted_area")
        cen = ld.output(ctx, "wetted_surface.wetted_centroid")
        A = am.current(rec.x[i], areas, cen)[0]
        X = ld.plant.EvalBodyPoseInWorld(pc, ld.bodies["module"]).GetAsMatrix4()
        A_strip = strip_added_mass(ld.layout.module_hull, X, s.module.center_of_mass,
                                   s.environment.water_density)
        assert A_strip[5, 1] < 0.0 and A[5, 1] < 0.0
        # Two approximations of a 26°-pitched entry (the wetted-area centroid lies further
        # forward than strip theory's heave-weighted sections, which see only the
        # bottom): within a factor 2.5 of each other (observed 1.7-2.4).
        assert 1 / 2.5 < A[5, 1] / A_strip[5, 1] < 2.5
    # The floating reference: A = A0 to round-off.
    from drake_launch.hydro.reference import reference_poses

    X_ref = reference_poses(s, ld.layout)["module"]
    m = ld.bodies["module"]
    x = rec.x[0].copy()
    from pydrake.math import RigidTransform

    ld.plant.SetPositionsAndVelocities(pc, x)
    ld.plant.SetFreeBodyPose(pc, m, RigidTransform(X_ref))
    x = ld.plant.GetPositionsAndVelocities(pc)
    A = am.current(x, ld.output(ctx, "wetted_surface.wetted_area"),
                   ld.output(ctx, "wetted_surface.wetted_centroid"))[0]
    np.testing.assert_allclose(A, h.A0, atol=1e-9 * np.abs(h.A0).max())


def test_wetted_surface_of_a_box_at_a_known_draught():
    """The `WettedSurface` stage on hand-built arrays: a box L x B x H, yawed 40°, level at
    draught T is wetted over its bottom and the lower T of its four walls,
    S = L B + 2 (L + B) T, with its centroid over the box's centre at depth
    (L B T + (L + B) T²) / S (the bottom at −T, the walls' strips at −T/2); lifted out of
    the water it is dry, its centroid the body origin."""
    Lb, Bb, Hb, T = 8.0, 3.0, 2.0, 0.7
    R, p = Rz(math.radians(40.0)), np.array([-3.0, 5.0, -T])
    ev, stage, _ = box_evaluation([Lb, Bb, Hb], R, p)
    ws = ev.results[stage.NAME]
    S = Lb * Bb + 2 * (Lb + Bb) * T
    centre = p + R @ np.array([Lb / 2, Bb / 2, 0.0])
    centre[2] = -(Lb * Bb * T + (Lb + Bb) * T**2) / S
    # Exact clipping of flat panels: round-off only (1e-12 of the area, of the box size).
    np.testing.assert_allclose(stage.output("wetted_area", ws), [S], rtol=1e-12)
    np.testing.assert_allclose(stage.output("wetted_centroid", ws), centre, rtol=0,
                               atol=1e-12 * Lb)
    ev, stage, _ = box_evaluation([Lb, Bb, Hb], R, p + [0.0, 0.0, T + 0.1])
    ws = ev.results[stage.NAME]
    assert ws.panels.is_dry and stage.output("wetted_area", ws)[0] == 0.0
    np.testing.assert_array_equal(stage.output("wetted_centroid", ws), p + [0.0, 0.0, T + 0.1])
