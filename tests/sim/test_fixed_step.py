"""A fixed-step explicit scheme whose step cannot resolve the module's contact oscillation
is warned of (`sim.run.warn_fixed_step`)."""

from __future__ import annotations

import math
import warnings

import pytest

from drake_launch.sim.run import IntegratorWarning, warn_fixed_step
from tests.conftest import make_scenario


def test_a_fixed_explicit_step_longer_than_the_contact_allows_is_warned_of():
    """ω = √(14 × 5e6 / 43626) = 40.06 rad/s by hand (14 nodes of 5 MN/m under the paper's
    module): explicit Euler at the default 0.1 s (h ω = 4) is warned of, at 0.01 s (0.4)
    not; runge_kutta3 under error control never, without it at 0.1 s yes."""
    w = math.sqrt(14 * 5.0e6 / 43626.0)
    assert w == pytest.approx(40.06, abs=0.01)
    with pytest.warns(IntegratorWarning, match=r"40.1 rad/s .* h w = 4, above 0\.5"):
        warn_fixed_step(make_scenario("simulation.integrator=explicit_euler"))
    with pytest.warns(IntegratorWarning, match="runge_kutta3"):
        warn_fixed_step(make_scenario("simulation.use_error_control=false"))
    with warnings.catch_warnings():
        warnings.simplefilter("error", IntegratorWarning)
        warn_fixed_step(make_scenario("simulation.integrator=explicit_euler",
                                      "simulation.max_step=0.01"))
        warn_fixed_step(make_scenario())
