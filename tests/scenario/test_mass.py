"""The mass properties a body inside its hull can have (`scenario/mass.py`), checked
when a scenario is loaded (box hulls) or its mesh is read (`diagram/inputs.py`)."""

from __future__ import annotations

import re

import pytest

from drake_launch.errors import ScenarioError
from drake_launch.scenario.mass import MEAN_DENSITY_RANGE, check_mass_properties
from tests.conftest import make_scenario

L, B, H = 12.0, 6.0, 2.0
CORNERS = [[x, y, z] for x in (0.0, L) for y in (-B / 2, B / 2) for z in (0.0, H)]
SMALL = [[x, y, z] for x in (0.0, 5.0) for y in (-2.0, 2.0) for z in (0.0, 2.0)]  # 40 m³


def _module(mass, inertia, size=(L, B, H)):
    """A scenario whose module box is ``size`` (the loader checks it too)."""
    return make_scenario(f"module.mass={mass}", f"module.inertia={list(inertia)}",
                         f"module.length={size[0]}", f"module.breadth={size[1]}",
                         f"module.height={size[2]}",
                         f"module.center_of_mass=[{size[0] / 2}, 0.0, {size[2] / 2}]")


def test_inertia_bound_is_all_the_mass_at_the_farthest_corner():
    """About the centre of a box the largest moment any mass inside can have is
    m ((b/2)² + (h/2)²) about x (all of it at the corners), by hand; at the bound the
    inertia passes, 0.1 % above it is refused naming the axis. The bound is strictly
    above a uniform solid box's m (b² + h²)/12."""
    m = 40000.0
    bound = [m * ((B / 2) ** 2 + (H / 2) ** 2), m * ((L / 2) ** 2 + (H / 2) ** 2),
             m * ((L / 2) ** 2 + (B / 2) ** 2)]
    solid = [m * (B**2 + H**2) / 12, m * (L**2 + H**2) / 12, m * (L**2 + B**2) / 12]
    check_mass_properties(_module(m, solid), "module", CORNERS, L * B * H)
    check_mass_properties(_module(m, bound), "module", CORNERS, L * B * H)
    for i, key in enumerate(("module.inertia[0]", "module.inertia[1]", "module.inertia[2]")):
        over = list(bound)
        over[i] *= 1.001
        # Still a rigid body's (the triangle inequality, with a margin of 2 m h^2 / 4 or
        # more), so only the new bound can refuse it.
        assert all(over[k] < over[(k + 1) % 3] + over[(k + 2) % 3] for k in range(3))
        expect = re.escape(key) + ".*at most " + re.escape(f"{bound[i]:.4g} kg m^2")
        with pytest.raises(ScenarioError, match=expect):
            check_mass_properties(_module(m, over), "module", CORNERS, L * B * H)


def test_mean_density_range_at_its_ends():
    """m / V inside MEAN_DENSITY_RANGE passes at both ends; just outside is refused (a
    5 x 4 x 2 m hull, so that the whole range lies within module.mass's own)."""
    V = 40.0
    lo, hi = MEAN_DENSITY_RANGE
    small = [1.0, 1.0, 1.0]
    for rho in (lo, hi):
        check_mass_properties(_module(rho * V, small, (5.0, 4.0, 2.0)), "module", SMALL, V)
    for rho in (lo * 0.99, hi * 1.01):
        with pytest.raises(ScenarioError, match=r"'module.mass'.*mean density"):
            check_mass_properties(_module(rho * V, small, (5.0, 4.0, 2.0)), "module", SMALL, V)
