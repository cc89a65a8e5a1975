"""Same scenario, same numbers: two runs agree to the last digit."""

from __future__ import annotations

import numpy as np
import pytest

from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from tests.conftest import SCENARIO1


def test_two_runs_are_identical():
    s = load_scenario(SCENARIO1, ["simulation.duration=2.0"])
    a, b = run_launch(s), run_launch(s)
    assert a.columns.keys() == b.columns.keys()
    for k in a.columns:
        np.testing.assert_array_equal(a.columns[k], b.columns[k], err_msg=k)


@pytest.mark.slow
def test_rough_sea_same_seed_same_run_other_seed_other_run():
    from tests.conftest import REPO

    path = REPO / "scenarios" / "rough_head_seas_hs3.yaml"
    over = ["simulation.duration=3.0", "waves.ramp_time=1.0", "initial.module.release_time=2.0"]
    a = run_launch(load_scenario(path, over))
    b = run_launch(load_scenario(path, over))
    c = run_launch(load_scenario(path, over + ["seed=99"]))
    for k in ("module_z", "ramp_angle_deg", "wave_elevation_ramp_end"):
        np.testing.assert_array_equal(a.columns[k], b.columns[k], err_msg=k)
    assert np.max(np.abs(a["wave_elevation_ramp_end"] - c["wave_elevation_ramp_end"])) > 0.05
