"""The module tipping over the ramp's end, its centre of mass past the end and its
trailing end still on the ramp, bears on the ramp's end edge instead of falling through
it between two bearing nodes."""

from __future__ import annotations

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario


def tipping(edge_nodes: int | None):
    over = ["ramp.lock_angle_deg=10", "effects.hydrostatics=false", "effects.drag=false",
            "ship.hinge_height=30.0", "contact.friction=0.0",
            # Trailing end 12.7 m down an 18.3 m ramp: CoM (6.3 m from it) 0.7 m past the end.
            "initial.module.station=12.7", "simulation.duration=1.0",
            "simulation.sample_rate=200"]
    s = make_scenario(*over)
    ld = make_launch_diagram(s)
    if edge_nodes == 0:
        # Take the ramp's end-edge pair out to see what is lost without it.
        contact = ld.effects["node_contact"]
        idx = [k for k, p in enumerate(contact.pairs) if p.nodes.name == "ramp_end_edge"][0]
        contact.model.pair_box[idx, 4] = -1.0  # depth limit below zero: never in contact
    r = run_launch(launch=ld)
    return s, ld, r


def edge_penetration(s, ld, r):
    """Largest depth of the ramp's end-edge points inside the module's bottom face [m]."""
    rec = ld.systems["recorder"]
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    worst = 0.0
    edge = ld.layout.ramp_edge_nodes_R
    for x in rec.x:
        ld.plant.SetPositionsAndVelocities(pc, x)
        X_WM = ld.plant.EvalBodyPoseInWorld(pc, ld.bodies["module"])
        X_WR = ld.plant.EvalBodyPoseInWorld(pc, ld.bodies["ramp"])
        p_M = X_WM.inverse().multiply(X_WR.multiply(edge.T)).T
        inside = (p_M[:, 0] > 0) & (p_M[:, 0] < s.module.length)
        if inside.any():
            worst = max(worst, float(p_M[inside, 2].max()))
    return worst


def test_module_pivots_on_the_end_edge():
    s, ld, r = tipping(edge_nodes=None)
    # The module pitches nose-down about the edge ...
    assert r["module_pitch_deg"][-1] > 10.0 + 5.0
    # ... and the edge stays on the module's bottom face: it dents it by no more than
    # the capped spring's travel R_MAX / E_spr = 60 mm (plus the cap's overshoot).
    assert edge_penetration(s, ld, r) < s.contact.max_force / s.contact.stiffness + 0.03


def test_without_the_edge_the_module_would_fall_through_it():
    s, ld, r = tipping(edge_nodes=0)
    assert edge_penetration(s, ld, r) > 0.2
