"""Wind on the module: C_D · ½ ρ_air U² times the projected dry area, face by face."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from tests.conftest import make_scenario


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
