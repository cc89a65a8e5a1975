"""Forces in waves: a small light floating body in a long regular wave follows the
surface (the Froude–Krylov pressure on panels clipped at the wave surface)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import fit_sinusoid, make_scenario


@pytest.mark.slow
def test_small_light_body_follows_a_long_wave():
    T, H = 12.0, 1.0  # λ = 225 m against a 2 m body; heave period ~0.8 s
    s = make_scenario(
        "ramp.lock_angle_deg=20", "effects.contact=false", "initial.module.placement=pose",
        "module.length=2.0", "module.breadth=2.0", "module.height=0.5", "module.mass=1025.0",
        "module.center_of_mass=[1.0, 0.0, 0.2]", "module.inertia=[300, 300, 500]",
        "module.panel_size=0.5", "initial.module.position=[80.0, 0.0, -0.25]",
        "effects.waves=true", "waves.sea=regular", f"waves.regular.height={H}",
        f"waves.regular.period={T}", "waves.ramp_time=12", "simulation.duration=60",
        "simulation.sample_rate=20")
    ld = make_launch_diagram(s)
    r = run_launch(launch=ld)
    t = r.time
    late = t > 24.0
    w = 2 * math.pi / T
    # The surface at the body's (slowly drifting) position, from the wave field itself.
    zeta = np.array([ld.wave_field.elevation(np.array([[x, y, 0.0]]), tt)[0]
                     for x, y, tt in zip(r["module_x"], r["module_y"], t, strict=True)])
    amp_body, ph_body = fit_sinusoid(t[late], r["module_z"][late], w)
    amp_wave, ph_wave = fit_sinusoid(t[late], zeta[late], w)
    # Quasi-static: (ω_n/ω)² ≈ 200, so the response is 1 to within 1 %; 2 % allowed for
    # the drift of the body along the wave.
    assert amp_body / amp_wave == pytest.approx(1.0, abs=0.02)
    d = (ph_body - ph_wave) % (2 * math.pi)
    assert min(d, 2 * math.pi - d) < math.radians(3.0)
