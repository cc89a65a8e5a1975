"""Panel drag (eqs. 4–5): the compiled kernel against the vectorised statement, a
submerged box against the closed-form sum, and a decelerating body against the analytic
solution of m dv/dt = −k v²."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.geometry.hull import make_box_hull
from drake_launch.geometry.panels import clip_triangles
from drake_launch.hydro.drag import PanelDrag, _drag_kernel, panel_drag
from drake_launch.hydro.linear_damping import LinearDamping  # noqa: F401 (import check)
from drake_launch.sim.run import run_launch
from tests.conftest import Rz, box_evaluation, make_scenario

RHO = 1025.0


def test_kernel_matches_the_vectorised_law(rng):
    m = 50
    c = rng.normal(size=(m, 3))
    n = rng.normal(size=(m, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    A = rng.uniform(0.1, 2.0, m)
    u = rng.normal(size=(m, 3)) * 0.3
    w = rng.normal(size=(1, 3))
    v = rng.normal(size=(1, 3))
    o = rng.normal(size=(1, 3))
    v_rel = v[0] + np.cross(w[0], c - o[0]) - u
    f = panel_drag(v_rel, n, A, RHO, 0.004, 0.7)
    W = _drag_kernel(c, n, A, u, np.zeros(m, np.int64), w, v, o, RHO,
                     np.array([0.004]), np.array([0.7]))
    np.testing.assert_allclose(W[0, 3:], f.sum(axis=0), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(W[0, :3], np.cross(c - o[0], f).sum(axis=0), rtol=1e-12,
                               atol=1e-9)


def test_submerged_box_in_uniform_flow():
    """Box L x B x H moving at U along x, fully wet: pressure drag on both end faces
    (eq. 4 applies to lee faces too), friction on the four faces parallel to the flow."""
    L, B, H, U, CF, CP = 6.0, 2.0, 1.0, 1.5, 0.003, 0.6
    hull = make_box_hull("box", [0, 0, -3], [L, B, -3 + H], 0.5)
    wp = clip_triangles(hull.triangles_B, -hull.triangles_B[..., 2])
    f = panel_drag(np.tile([U, 0.0, 0.0], (len(wp.wetted_area), 1)), wp.unit_normal,
                   wp.wetted_area, RHO, CF, CP).sum(axis=0)
    expected = -0.5 * RHO * U**2 * (CP * 2 * B * H + CF * 2 * (L * B + L * H))
    assert f[0] == pytest.approx(expected, rel=1e-12)
    assert abs(f[1]) < 1e-9 and abs(f[2]) < 1e-9


@pytest.mark.parametrize("added_mass", [False, True])
def test_box_decelerates_as_quadratic_drag_says(added_mass):
    """The module afloat, pushed along x at 2 m/s with drag only in x: surge obeys
    (M + A11) dv/dt = −k v², k = ½ ρ (C_P A_ends + C_F A_sides,wet), so
    v = v0 / (1 + k v0 t / (M + A11)); A11 = 0 without added mass, else the strip-theory
    surge added mass the Diagram uses (constant: the wetted area does not change)."""
    s = make_scenario(
        "ramp.lock_angle_deg=20", "effects.contact=false", "initial.module.placement=pose",
        "module.center_of_mass=[6.15, 0.0, 1.09]", "initial.module.velocity=[2.0, 0, 0]",
        "simulation.duration=8.0", "simulation.sample_rate=20",
        f"effects.added_mass={str(added_mass).lower()}",
        f"effects.slamming={str(added_mass).lower()}")
    m, env = s.module, s.environment
    T = m.mass / (env.water_density * m.length * m.breadth)
    s.initial.module.position = [60.0, 0.0, -T]  # at rest in heave, floating level
    ld = make_launch_diagram(s)
    A11 = 0.0
    if added_mass:
        (hull,) = [h for h in ld.effects["added_mass"].hulls if h.name == "module"]
        A11 = hull.A0[3, 3]
        assert A11 > 0.05 * m.mass  # the surge added mass is there and matters
    r = run_launch(launch=ld)
    CP, CF = m.pressure_drag_coefficient, m.friction_drag_coefficient
    k = 0.5 * env.water_density * (CP * 2 * m.breadth * T
                                   + CF * (m.length * m.breadth + 2 * m.length * T))
    v_exact = 2.0 / (1 + k * 2.0 * r.time / (m.mass + A11))
    np.testing.assert_allclose(r["module_vx"], v_exact, rtol=2e-3)


def test_plate_on_the_water_pushed_down_on_hand_built_arrays():
    """The `PanelDrag` effect on an `Evaluation` built by hand: a flat plate L x B x h,
    yawed 25°, floating at draught T and moving down at U. Its wet bottom takes the
    flat-plate pressure drag ½ ρ C_P U² L B, the wet strips of its four edges (height T)
    friction ½ ρ C_F U² 2 (L + B) T, all upwards; by symmetry the sum acts over the plate's
    centre. The dry top takes nothing."""
    L, B, h, T, U, CF, CP = 6.0, 2.0, 0.2, 0.05, 2.0, 0.004, 0.9
    R, p = Rz(math.radians(25.0)), np.array([2.0, 1.0, -T])
    ev, stage, body = box_evaluation([L, B, h], R, p, v_WBo=[0.0, 0.0, -U], C_F=CF, C_P=CP)
    effect = PanelDrag(RHO, [body], stage.panel_set.faces)
    assert effect.body_indices == (1,)
    (W,) = effect.wrenches(effect.calc(ev))
    F = np.array([0.0, 0.0, 0.5 * RHO * U**2 * (CP * L * B + CF * 2 * (L + B) * T)])
    c = p + R @ np.array([L / 2, B / 2, 0.0])
    # Eq. (4) on exactly clipped flat panels: round-off only (1e-12 of the force, and of
    # the force times the plate's length for the moment).
    np.testing.assert_allclose(W[3:], F, rtol=0, atol=1e-12 * F[2])
    np.testing.assert_allclose(W[:3], np.cross(c - p, F), rtol=0, atol=1e-12 * F[2] * L)
