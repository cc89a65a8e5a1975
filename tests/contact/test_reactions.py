"""Contact reactions on module, ramp and ship are equal and opposite at every sample of a
launch: the net contact force and its net moment about a common point vanish."""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import BodyIndex

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from tests.conftest import SCENARIO1


def test_contact_forces_cancel_at_every_sample():
    s = load_scenario(SCENARIO1, ["simulation.duration=5.0", "simulation.sample_rate=50"])
    ld = make_launch_diagram(s)
    run_launch(launch=ld)
    rec = ld.systems["recorder"]
    contact = ld.effects["node_contact"]
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    active_samples = 0
    for x in rec.x:
        ld.plant.SetPositionsAndVelocities(pc, x)
        # Rows [m_Bo; f] (W) on the contact's bodies, from the force host.
        rows = ld.output(ctx, "node_contact.wrenches").reshape(-1, 6)
        if not rows.any():
            continue
        active_samples += 1
        f_sum = np.zeros(3)
        m_sum = np.zeros(3)  # about the world origin
        scale = 0.0
        for i, row in zip(contact.body_indices, rows, strict=True):
            X = ld.plant.EvalBodyPoseInWorld(pc, ld.plant.get_body(BodyIndex(i)))
            p = X.translation()  # the moment is about the body origin Bo
            f = row[3:]
            f_sum += f
            m_sum += row[:3] + np.cross(p, f)
            scale = max(scale, np.linalg.norm(f))
        # Round-off only: relative 1e-9 of the largest body force (and per metre).
        assert np.linalg.norm(f_sum) <= 1e-9 * scale
        assert np.linalg.norm(m_sum) <= 1e-9 * scale * 30.0
    assert active_samples > 50
