"""Same scenario, same numbers: two runs agree to the last digit."""

from __future__ import annotations

import numpy as np

from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from tests.conftest import SCENARIO1


def test_two_runs_are_identical():
    s = load_scenario(SCENARIO1, ["simulation.duration=2.0"])
    a, b = run_launch(s), run_launch(s)
    assert a.columns.keys() == b.columns.keys()
    for k in a.columns:
        np.testing.assert_array_equal(a.columns[k], b.columns[k], err_msg=k)
