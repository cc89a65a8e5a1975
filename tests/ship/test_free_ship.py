"""The free-floating ship: at rest it floats at the hinge height (its default mass is its
displacement), and in a long regular wave it heaves with the surface."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import fit_sinusoid, make_scenario


def free_ship(*extra):
    # No module: the ship and its ramp alone (the ramp's pontoon in the water).
    return make_scenario("ship.motion=free", "module.present=false",
                         "simulation.sample_rate=20", *extra)


def test_free_ship_floats_at_the_hinge_height():
    s = free_ship("simulation.duration=10", "initial.ramp_angle_deg=21.71")
    r = run_launch(s)
    z = r.poses["ship"][:, 2, 3]
    # The ramp's weight and buoyancy load the stern a little: the ship settles by a few
    # centimetres at most and stays upright.
    assert np.max(np.abs(z - s.ship.hinge_height)) < 0.1
    assert np.ptp(z[r.time > 8]) < 0.02
    assert r.stats["num_steps"] > 0


@pytest.mark.slow
def test_free_ship_heaves_with_a_long_wave():
    T, H = 30.0, 1.0  # λ = 1400 m against a 30 m hull: quasi-static heave
    s = free_ship("effects.waves=true", "waves.sea=regular", f"waves.regular.height={H}",
                  f"waves.regular.period={T}", "waves.ramp_time=30", "simulation.duration=120",
                  "initial.ramp_angle_deg=21.71",
                  "ship.linear_damping=[1e5, 1e5, 1e6, 1e8, 1e9, 1e9]")
    ld = make_launch_diagram(s)
    r = run_launch(launch=ld)
    t = r.time
    late = t > 60
    w = 2 * math.pi / T
    # Heave of the centre of mass: the hinge at the transom also feels the pitch.
    com = ld.bodies["ship"].default_com()
    z = np.array([X[:3, :3] @ com + X[:3, 3] for X in r.poses["ship"]])[:, 2]
    amp, _ = fit_sinusoid(t[late], z[late], w)
    # The surface at the ship's centre (it drifts little): amplitude H/2; a stiff body
    # (heave period ~ 6 s) in a 30 s wave follows it to within (6/30)² ≈ 4 %.
    assert amp == pytest.approx(H / 2, rel=0.04)
