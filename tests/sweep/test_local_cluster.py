"""A sweep of 8 short launches (scenario 1, 0.5 s; 2 x 2 x 2 over ramp angle, friction and
hinge height) on a 2-worker local Dask cluster (the session's `local_client`) gives, bit
for bit, the outcomes and time series of the same launches run one by one in this
process through `load_scenario` with `--set` overrides and `run_launch` (the reference
path, which the sweep code does not use). Also: the table's layout, and what the worker
makes of a failing launch."""

from __future__ import annotations

import math
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from drake_launch.sweep import load_sweep, read_results, run_sweep
from drake_launch.sweep.table import BACK, FRONT, flatten
from drake_launch.sweep.worker import run_launch_task
from tests.conftest import SCENARIO1
from tests.sweep.conftest import write_sweep

BODY = """\
set:
  simulation.duration: 0.5
grid:
  initial.ramp_angle_deg: [24.0, 28.0]
  contact.friction: [0.03, 0.08]
  ship.hinge_height: [6.5, 7.5]
output:
  keep_timeseries: true
"""
#: Wall-clock outcomes: the only columns that may differ between two runs.
WALL = {"wall_time_s", "startup_time_s", "simulated_to_wall_time_ratio"}


@pytest.fixture(scope="module")
def swept(tmp_path_factory, local_client):
    d = tmp_path_factory.mktemp("local")
    sw = load_sweep(write_sweep(d, BODY))
    t0 = time.perf_counter()
    report = run_sweep(sw, d / "out", client=local_client)
    wall = time.perf_counter() - t0
    df, manifest = read_results(d / "out")
    print(f"\n8 launches on 2 local workers: {wall:.1f} s (the workers' first imports "
          f"included); per launch in a worker "
          f"{df.launch_wall_time_s.min():.2f}-{df.launch_wall_time_s.max():.2f} s")
    return sw, report, df, manifest, d / "out"


@pytest.mark.slow
def test_rows_equal_the_launches_run_one_by_one(swept):
    sw, report, df, manifest, out = swept
    assert report.counts == {"ok": 8} and len(df) == 8
    assert manifest["complete"]
    assert df.worker.nunique() == 2  # both workers took launches
    for launch, (_, row) in zip(sw.launches, df.iterrows(), strict=True):
        assert row.launch_id == launch.launch_id and row.launch_index == launch.index
        for k, v in launch.params.items():
            assert row[k] == v
        scenario = load_scenario(SCENARIO1, [f"{k}={v!r}" for k, v in launch.overrides.items()])
        ref = run_launch(scenario)
        flat = flatten(ref.summary)
        compared = 0
        for k, v in flat.items():
            if k in WALL:
                continue
            got = row[k]
            if v is None:
                assert got is None or (isinstance(got, float) and math.isnan(got)), k
            else:
                assert got == v, (k, got, v)  # bit for bit: same numbers, same process type
            compared += 1
        assert compared >= 30
        ts = pq.read_table(out / row.timeseries_file).to_pydict()
        assert list(ts) == list(ref.columns)
        for name, col in ref.columns.items():
            np.testing.assert_array_equal(np.asarray(ts[name]), np.asarray(col, float))


def test_table_layout(swept):
    sw, _, df, manifest, _ = swept
    cols = list(df.columns)
    assert cols[:5] == list(FRONT)
    assert cols[5:8] == ["initial.ramp_angle_deg", "contact.friction", "ship.hinge_height"]
    assert cols[-len(BACK):] == list(BACK)
    assert "peak_specific_force_g.value_g" in cols and "integrator.num_steps" in cols
    assert (df.status == "ok").all() and (df.reason == "").all()
    assert (df.launch_wall_time_s > df.wall_time_s).all()  # build + run > run alone
    assert (df.launch_cpu_time_s > 0).all()
    assert manifest["sweep_hash"] == sw.sweep_hash and manifest["num_launches"] == 8


def test_a_failing_launch_becomes_a_row_not_an_exception():
    s = load_scenario(SCENARIO1, ["simulation.duration=0.5", "simulation.max_speed=1.5"])
    r = run_launch_task("x", s, False)
    assert r["status"] == "diverged" and "max_speed" in r["reason"] and r["summary"] is None
    r = run_launch_task("x", None, False)  # no scenario at all: refused by run_launch
    assert r["status"] == "bad input" and "Scenario" in r["reason"]


def test_an_exception_inside_a_launch_becomes_a_failed_row(monkeypatch):
    """Any other exception in the worker (a bug, a library error) is the launch's row."""
    import drake_launch.sim.run as run_module

    def broken(*args, **kwargs):
        raise AttributeError("'NoneType' object has no attribute 'x'")

    monkeypatch.setattr(run_module, "run_launch", broken)
    s = load_scenario(SCENARIO1, ["simulation.duration=0.5"])
    r = run_launch_task("x", s, False)
    assert r["status"] == "failed" and r["reason"].startswith("AttributeError")
