"""The module slides down a locked ramp, contact only, at g (sin α − μ cos α).

Reference: a block on an incline with Coulomb (here rolling) friction μ; the node contact
regularises friction below v_reg = 0.01 m/s, which the module passes within the first few
milliseconds, so after that the analytic acceleration holds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario


@pytest.mark.parametrize("angle,mu", [(26.0, 0.05), (15.0, 0.2)])
def test_module_slides_at_the_incline_acceleration(angle, mu):
    s = make_scenario(
        f"ramp.lock_angle_deg={angle}", f"contact.friction={mu}", "effects.hydrostatics=false",
        "effects.drag=false", "initial.module.station=0.3", "simulation.duration=1.2",
        "ship.hinge_height=20.0")
    r = run_launch(s)
    a = math.radians(angle)
    u = np.array([math.cos(a), 0.0, -math.sin(a)])  # down the ramp, in W
    g = s.environment.gravity
    expected = g * (math.sin(a) - mu * math.cos(a))
    acc = np.stack([r["module_ax"], r["module_ay"], r["module_az"]], axis=1) @ u
    window = (r.time > 0.1) & (r.time < 1.2)
    assert np.mean(acc[window]) == pytest.approx(expected, rel=0.01)
    # And from the travel itself: s(t) = s0 + v0 t + a t^2 / 2 fitted over the window.
    pos = np.stack([r["module_x"], r["module_y"], r["module_z"]], axis=1) @ u
    fit = np.polyfit(r.time[window], pos[window], 2)
    assert 2 * fit[0] == pytest.approx(expected, rel=0.01)
