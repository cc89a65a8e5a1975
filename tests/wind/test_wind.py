"""Wind on the module: C_D · ½ ρ_air U² times the projected dry area, face by face (in the
Diagram, and the effect alone on hand-built arrays)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.wind.system import Wind
from tests.conftest import Rz, box_evaluation, make_scenario


@pytest.mark.parametrize("direction", [0.0, 90.0, 30.0, 200.0])
def test_wind_force_on_the_floating_box(direction):
    U, CD, rho_a = 20.0, 1.1, 1.225
    s = make_scenario("ramp.lock_angle_deg=20", "effects.contact=false", "effects.wind=true",
                      f"wind.speed={U}", f"wind.direction_deg={direction}",
                      f"wind.drag_coefficient={CD}", f"wind.air_density={rho_a}",
                      "initial.module.placement=pose")
    m, env = s.module, s.environment
    T = m.mass / (env.water_density * m.length * m.breadth)
    s.initial.module.position = [60.0, 0.0, -T]  # level, at rest, floating
    ld = make_launch_diagram(s)
    ctx = ld.create_context()
    assert ld.effects["wind"].body_indices == (ld.body_index("module"),)
    (W,) = ld.output(ctx, "wind.wrenches").reshape(-1, 6)  # [m_Bo; f] on the module, W
    f = W[3:]
    b = math.radians(direction)
    free = m.height - T
    q = 0.5 * rho_a * CD
    # Windward end face (B x freeboard) takes the x part, a side face (L x freeboard) the y.
    fx = q * (U * math.cos(b)) ** 2 * m.breadth * free * np.sign(math.cos(b))
    fy = q * (U * math.sin(b)) ** 2 * m.length * free * np.sign(math.sin(b))
    np.testing.assert_allclose(f, [fx, fy, 0.0], rtol=1e-9, atol=1e-6)
    # Head wind (along +x): it presses on the trailing end face (x_M = 0), at mid-freeboard,
    # T + free/2 above the keel origin: m_y = r_z f_x.
    if direction == 0.0:
        assert W[1] == pytest.approx(fx * (T + free / 2), rel=1e-9)


@pytest.mark.parametrize("V", [0.0, 4.0])
def test_wind_on_the_dry_end_face_on_hand_built_arrays(V):
    """The `Wind` effect on an `Evaluation` built by hand: a box L x B x H, yawed 30°,
    floating at draught T in a wind of U from the same 30° (along the box), drifting
    downwind at V. Only the windward end face meets the air, over its dry part
    B x (H − T): f = ½ ρ_air C_D (U − V)² B (H − T) downwind, at the dry part's centre,
    (H + T)/2 above the keel on the face's centre line."""
    L, B, H, T, U, CD, rho_a = 8.0, 3.0, 2.0, 0.7, 20.0, 1.1, 1.225
    e = np.array([math.cos(math.radians(30.0)), math.sin(math.radians(30.0)), 0.0])
    R, p = Rz(math.radians(30.0)), np.array([5.0, -1.0, -T])
    ev, stage, _ = box_evaluation([L, B, H], R, p, v_WBo=V * e)
    wind = Wind(stage.panel_set, 0, 1, U, 30.0, CD, rho_a)
    assert wind.body_indices == (1,)
    (W,) = wind.wrenches(wind.calc(ev))
    f = 0.5 * rho_a * CD * (U - V) ** 2 * B * (H - T) * e
    r = R @ np.array([0.0, B / 2, (H + T) / 2])
    # Dry parts of flat faces from the exact clipping: round-off only (1e-12 of the force,
    # and of the force times the box's height for the moment).
    F = np.linalg.norm(f)
    np.testing.assert_allclose(W[3:], f, rtol=0, atol=1e-12 * F)
    np.testing.assert_allclose(W[:3], np.cross(r, f), rtol=0, atol=1e-12 * F * H)
