"""The net force on every body (which the added-mass solve hands the plant through its τ,
or the plant receives as a list when there is no added mass) is the sum of what the force
systems' `spatial_force` lists say: `wrench_sum` (which adds their `wrenches` vectors)
against the lists added up here the way the plant adds a list (each force shifted from
its point Bq to Bo)."""

from __future__ import annotations

import numpy as np

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from tests.conftest import SCENARIO1


def test_plant_gets_the_sum_of_the_force_lists():
    # 2.5 s of scenario 1: sliding on the ramp, the water entry, slamming; the upper stop
    # lowered to 26.5° so that the ramp, pushed down to ~27° by the module, reaches it.
    s = load_scenario(SCENARIO1, ["simulation.duration=2.5", "ramp.max_angle_deg=26.5"])
    ld = make_launch_diagram(s)
    run_launch(launch=ld)
    rec = ld.systems["recorder"]
    wsum = ld.systems["wrench_sum"]
    sources = [ld.systems[n] for n in ("hydrostatics", "panel_drag", "node_contact",
                                       "ramp_stop", "slamming")]
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    plant = ld.plant
    seen = set()
    for x in rec.x[:: max(1, len(rec.x) // 40)]:
        plant.SetPositionsAndVelocities(pc, x)
        expected = {}
        for sys_ in sources:
            sc = sys_.GetMyContextFromRoot(ctx)
            for F in sys_.GetOutputPort("spatial_force").Eval(sc):
                X = plant.EvalBodyPoseInWorld(pc, plant.get_body(F.body_index))
                r = X.rotation().matrix() @ F.p_BoBq_B
                f = F.F_Bq_W.translational()
                w = np.concatenate([F.F_Bq_W.rotational() + np.cross(r, f), f])
                i = int(F.body_index)
                expected[i] = expected.get(i, np.zeros(6)) + w
                seen.add(sys_.get_name())
            # The `wrenches` vector holds the same numbers as the list.
            rows = sys_.GetOutputPort("wrenches").Eval(sc).reshape(-1, 6)
            listed = {int(F.body_index): F.F_Bq_W.get_coeffs()
                      for F in sys_.GetOutputPort("spatial_force").Eval(sc)}
            for k, i in enumerate(sys_.wrench_body_indices):
                np.testing.assert_array_equal(rows[k], listed.get(i, np.zeros(6)))
        got = {int(F.body_index): F.F_Bq_W.get_coeffs()
               for F in wsum.GetOutputPort("spatial_force").Eval(
                   wsum.GetMyContextFromRoot(ctx))}
        assert set(got) == {i for i, w in expected.items() if np.any(w)}
        scale = max([np.abs(w).max() for w in expected.values()] + [1.0])
        for i, w in expected.items():
            # Round-off of a different order of summation only.
            np.testing.assert_allclose(got.get(i, np.zeros(6)), w, rtol=0, atol=1e-12 * scale)
    # Every force system acted at some sampled state (the test is not vacuous).
    assert seen == {sys_.get_name() for sys_ in sources}
