"""The launch outcomes (summary.json "outcomes") against hand calculations: a
module sliding down a locked ramp high above the water passes the ramp's end at the time
of uniform acceleration g (sin θ − μ cos θ), falls freely after its last contact and
enters the water when ballistic flight says; the clearance to the ramp's end edge against
the distance of a segment to a box by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario

THETA = 20.0
H_HINGE = 14.0


def incline():
    return make_scenario(f"ramp.lock_angle_deg={THETA}", f"ship.hinge_height={H_HINGE}",
                         "simulation.duration=7.0", "simulation.accuracy=1e-5",
                         "effects.slamming=false")


@pytest.fixture(scope="module")
def run():
    s = incline()
    ld = make_launch_diagram(s)
    return s, ld, run_launch(launch=ld)


@pytest.mark.slow
def test_phases_of_a_slide_off_a_high_ramp(run):
    s, ld, r = run
    ph = r.summary["outcomes"]["phases"]
    th = math.radians(THETA)
    a = s.environment.gravity * (math.sin(th) - s.contact.friction * math.cos(th))
    # The centre of mass starts at x_R = station + x_G0 (plus its height above the deck,
    # which does not move it along x_R) and must travel to x_R = L.
    x0 = s.initial.module.station + s.module.center_of_mass[0]
    t_end = math.sqrt(2 * (s.ramp.length - x0) / a)
    # Uniform acceleration but for the first instants of the regularised friction and
    # the node springs' settling: 1 % of the time.
    assert ph["rotation_start_time"] == pytest.approx(t_end, rel=0.01)
    assert ph["ramp_start_time"] == 0.0
    assert ph["free_fall_start_time"] > ph["rotation_start_time"]
    assert ph["water_entry_start_time"] > ph["free_fall_start_time"]
    assert not ph["water_entry_before_leaving_ramp"]


def test_free_fall_ends_where_ballistic_flight_meets_the_water(run):
    """From the state at the end of the last ramp contact, a rigid body under gravity
    alone (no wind, air drag, contact): centre of mass on a parabola, rotating about its
    principal y axis at a constant rate. The water entry is when its lowest point first
    reaches z = 0."""
    s, ld, r = run
    ph = r.summary["outcomes"]["phases"]
    t0 = ph["free_fall_start_time"]
    st = r.steps
    k = int(np.flatnonzero(st["time"] == t0)[0])
    p0 = np.array([st[f"module_{ax}"][k] for ax in "xyz"])
    v0 = np.array([st[f"module_v{ax}"][k] for ax in "xyz"])
    wy = st["module_wy"][k]
    assert abs(st["module_wx"][k]) < 1e-9 and abs(st["module_wz"][k]) < 1e-9
    pitch0 = math.radians(st["module_pitch_deg"][k])
    g = s.environment.gravity
    v_M = ld.layout.module_hull.vertices_B - np.asarray(s.module.center_of_mass)

    def lowest(t):
        dt = t - t0
        ph_ = pitch0 + wy * dt
        c, sn = math.cos(ph_), math.sin(ph_)
        z = (-sn * v_M[:, 0] + c * v_M[:, 2]).min()  # z_W of R_y(pitch) v
        return p0[2] + v0[2] * dt - 0.5 * g * dt**2 + z

    t_hit = brentq(lowest, t0, t0 + 5.0)
    # The recorded entry is the first integrator step with a wetted panel: at most one
    # step after the true contact (steps ~ 10 ms in free fall at accuracy 1e-5).
    assert 0.0 <= ph["water_entry_start_time"] - t_hit < 0.02
    we = r.summary["outcomes"]["water_entry"]
    assert we["hull_first"]
    assert we["pitch_deg"] == pytest.approx(np.interp(ph["water_entry_start_time"],
                                                      r.time, r["module_pitch_deg"]), abs=0.05)


def test_headway_is_the_motion_away_from_the_stern_after_entry(run):
    """This launch dives steeply (9 m/s down at ~34°), loses its way in the dive and is
    pushed back out of the water along its own axis (its added mass is small along x_M):
    it comes back towards the ship, a failed headway that the outcome must show. The ship
    is fixed, so the distance gained is Δx_W of the centre of mass over the window."""
    s, ld, r = run
    h = r.summary["outcomes"]["headway"]
    t_e = r.summary["outcomes"]["phases"]["water_entry_start_time"]
    t1 = t_e + h["window_s"]
    dx = np.interp(t1, r.time, r["module_x"]) - np.interp(t_e, r.time, r["module_x"])
    assert h["distance_gained"] == pytest.approx(dx, abs=0.01)  # step vs sample grid
    assert h["mean_velocity_away_from_ship"] == pytest.approx(dx / h["window_s"], abs=0.01)
    assert not h["positive"] and dx < -1.0
    assert not h["complete_window"]  # the run ends 3.3 s after entry, the window is 5 s


def test_clearance_to_the_ramp_end_against_a_segment_to_box_distance(run):
    """At the last sample the module floats aft of the ramp: the distance of the ramp's
    end edge (a segment across the ramp) to the module's box hull, by hand: the largest
    over the box's faces of the signed distance... for a convex box, the distance of a
    point q is |max(|q − c| − h, 0)| in the box's axes; the segment's closest point is
    found by a fine search along it."""
    s, ld, r = run
    c = r.summary["outcomes"]["clearance_after_last_ramp_contact"]
    X_M, X_R = r.poses["module"][-1], r.poses["ramp"][-1]
    y = np.linspace(-s.ramp.breadth / 2, s.ramp.breadth / 2, 20001)
    edge_W = (np.column_stack([np.full_like(y, s.ramp.length), y, 0 * y]) @ X_R[:3, :3].T
              + X_R[:3, 3])
    q = (edge_W - X_M[:3, 3]) @ X_M[:3, :3]  # in M
    m = s.module
    centre = np.array([m.length / 2, 0.0, m.height / 2])
    half = np.array([m.length / 2, m.breadth / 2, m.height / 2])
    d = np.linalg.norm(np.maximum(np.abs(q - centre) - half, 0.0), axis=1).min()
    assert d > 1.0  # clear of it
    assert c["ramp_end_edge_at_end_m"] == pytest.approx(d, abs=1e-3)
