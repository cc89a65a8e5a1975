"""The net force on every body (which the added-mass solve hands the plant through its τ,
or the plant receives as a list when there is no added mass) is the sum of what the
effects say: the force host's `body_wrenches` and `spatial_force` against the host's
`<effect>.wrenches` rows added up here per body, and a user's own force system
(`EffectSystem`, an ``extra_forces`` entry) is added to them too."""

from __future__ import annotations

import numpy as np

from drake_launch.diagram.hull_forces import EffectSystem
from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.hydro.linear_damping import LinearDamping
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from tests.conftest import SCENARIO1


def effect_sum(ld, ctx, extras=()):
    """Body index → [m_Bo; f] (W): the host's `<effect>.wrenches` rows of every force
    effect, and the `wrenches` of the systems ``extras``, added per body. Also checks that
    the host's rows of each effect are the effect's own (`Effect.wrenches` of its result).
    Returns (sums, names of the effects with a nonzero row)."""
    expected, acted = {}, set()
    for name, e in ld.effects.items():
        if not getattr(e, "body_indices", ()):  # a stage (wetted surface) or the solve
            continue
        rows = ld.output(ctx, f"{name}.wrenches").reshape(-1, 6)
        np.testing.assert_array_equal(rows, e.wrenches(ld.result(ctx, name)))
        for i, row in zip(e.body_indices, rows, strict=True):
            expected[int(i)] = expected.get(int(i), np.zeros(6)) + row
        if rows.any():
            acted.add(name)
    for f in extras:
        rows = f.GetOutputPort("wrenches").Eval(f.GetMyContextFromRoot(ctx)).reshape(-1, 6)
        for i, row in zip(f.wrench_body_indices, rows, strict=True):
            expected[int(i)] = expected.get(int(i), np.zeros(6)) + row
        if rows.any():
            acted.add(f.get_name())
    return expected, acted


def check_host_sum(ld, ctx, expected):
    """The host's `body_wrenches` and `spatial_force` list against ``expected``."""
    plant, pc = ld.plant, ld.plant_context(ctx)
    host = ld.forces
    scale = max([np.abs(w).max() for w in expected.values()] + [1.0])
    net = ld.output(ctx, "body_wrenches").reshape(-1, 6)
    assert set(host.body_indices) == set(expected)
    for i, row in zip(host.body_indices, net, strict=True):
        # Round-off of a different order of summation only.
        np.testing.assert_allclose(row, expected[i], rtol=0, atol=1e-12 * scale)
    # The list, added up the way the plant adds it (each force shifted from Bq to Bo).
    got = {}
    for F in ld.output(ctx, "spatial_force"):
        X = plant.EvalBodyPoseInWorld(pc, plant.get_body(F.body_index))
        r = X.rotation().matrix() @ F.p_BoBq_B
        f = F.F_Bq_W.translational()
        got[int(F.body_index)] = np.concatenate([F.F_Bq_W.rotational() + np.cross(r, f), f])
    assert set(got) == {i for i, w in expected.items() if np.any(w)}
    for i, w in expected.items():
        np.testing.assert_allclose(got.get(i, np.zeros(6)), w, rtol=0, atol=1e-12 * scale)


def test_host_gives_the_sum_of_the_effects_rows():
    # 2.5 s of scenario 1: sliding on the ramp, the water entry, slamming; the upper stop
    # lowered to 26.5° so that the ramp, pushed down to ~27° by the module, reaches it.
    s = load_scenario(SCENARIO1, ["simulation.duration=2.5", "ramp.max_angle_deg=26.5"])
    ld = make_launch_diagram(s)
    run_launch(launch=ld)
    rec = ld.systems["recorder"]
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    seen = set()
    for x in rec.x[:: max(1, len(rec.x) // 40)]:
        ld.plant.SetPositionsAndVelocities(pc, x)
        expected, acted = effect_sum(ld, ctx)
        seen |= acted
        check_host_sum(ld, ctx, expected)
    # Every force effect acted at some sampled state (the test is not vacuous).
    assert seen >= {"hydrostatics", "panel_drag", "node_contact", "ramp_stop", "slamming"}


def test_host_adds_a_users_effect_system():
    # A damper of the user's on the module, as its own LeafSystem: its `wrenches` join the
    # host's sum (and, with the added-mass solve of scenario 1, the plant's τ).
    def damper(builder, plant, bodies):
        return EffectSystem.AddToBuilder(
            builder, plant, LinearDamping.on_body(bodies["module"], (1e4, 2e4, 3e4),
                                                  (1e5, 2e5, 3e5)), name="user_damper")

    ld = make_launch_diagram(load_scenario(SCENARIO1), extra_forces=[damper])
    extra = ld.systems["user_damper"]
    ctx = ld.create_context()
    plant, pc = ld.plant, ld.plant_context(ctx)
    rng = np.random.default_rng(3)
    plant.SetVelocities(pc, plant.GetVelocities(pc)
                        + rng.normal(scale=0.5, size=plant.num_velocities()))
    expected, acted = effect_sum(ld, ctx, [extra])
    assert "user_damper" in acted  # the damper pushes the moving module
    check_host_sum(ld, ctx, expected)
    # Without the damper's rows the module's net would differ by them.
    without, _ = effect_sum(ld, ctx)
    i = extra.wrench_body_indices[0]
    d = np.abs(expected[i] - without.get(i, np.zeros(6))).max()
    assert d > 1e3
