"""The outcomes of one launch that a naval architect signs off (summary.json "outcomes").

Read off the integrator's steps and, for the clearances, the output samples: the phases
of a ramp launch as MSC/Circ.616 (1993), annex 3.1.2, names them (ramp, rotation,
free fall, water entry); water entry (first wetted part in the lower half of the hull,
z_M < height/2; pitch; velocity relative to the water); headway (mean velocity along the
ship's x_S, aft, over `outcomes.headway_window` s after entry); clearances to the ramp's
end edge and the ship's hull after the last ramp contact; the ramp's largest angle and
upper stop; and the time of rest.

Frames: W for positions, the ship frame S for headway, the module frame M for z_M.
Column names are the constants of the systems and kinematics that declare them.
Theory: docs/outcomes.md.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh

from drake_launch.contact.node_contact import CONTACT_COLUMNS
from drake_launch.contact.ramp_stop import STOP_MOMENT
from drake_launch.forces.records import first_time
from drake_launch.hydro.wetted import wetted_area_column
from drake_launch.model import kinematics

RAMP_NORMAL = CONTACT_COLUMNS[4].name  # ramp_contact_normal_force
#: Largest rate at which clearances are evaluated after the last ramp contact [Hz]: at
#: 10 m/s relative speed a sample every 0.1 s misses at most 0.5 m of a closest approach
#: in passing, and the slow returns that matter (a module pushed back by a wave) are
#: resolved.
CLEARANCE_RATE = 10.0


def _interp_pose(t, X, tq):
    """Poses X (n, 4, 4) at times t linearly interpolated to tq (translation and matrix
    entries; the clearances need millimetres, not an exact rotation)."""
    out = np.empty((len(tq), 4, 4))
    for i in range(4):
        for j in range(4):
            out[:, i, j] = np.interp(tq, t, X[:, i, j])
    return out


def _min_distance_to_mesh(points_B, mesh_B) -> float:
    """Least distance [m] of points (in the mesh's frame) to the mesh (trimesh's exact
    closest point on the triangles)."""
    _, d, _ = trimesh.proximity.closest_point(mesh_B, points_B)
    return float(np.min(d))


def _box_distance(points, lo, hi) -> np.ndarray:
    """Distance of points (n, 3) to the axis-aligned box [lo, hi] (0 inside)."""
    return np.linalg.norm(np.maximum(np.maximum(lo - points, points - hi), 0.0), axis=1)


def clearances(s, layout, t, poses, t_from):
    """(times, ramp end, ship hull): the distances [m] from the module's hull to the ramp's
    end edge and to the ship's hull at times from t_from on, on the output samples (at most
    `CLEARANCE_RATE`); None where nothing is after t_from.

    The exact distance (trimesh's closest points on the triangles) is computed only where
    the distance to the hull's bounding box, a lower bound of it, could be the least so
    far, or lies within `separation` of it: far from the hulls the box distance stands for
    the distance (it is within the box's size of it, and only the least distance once the
    module has separated is reported)."""
    keep = t >= t_from
    if not np.any(keep):
        return None
    tt = t[keep]
    n = max(2, int(math.ceil((tt[-1] - tt[0]) * CLEARANCE_RATE)) + 1)
    tq = np.linspace(tt[0], tt[-1], n) if tt.size > 1 else tt
    X_M = _interp_pose(t, poses["module"], tq)
    X_R = _interp_pose(t, poses["ramp"], tq)
    X_S = _interp_pose(t, poses["ship"], tq)
    module = layout.module_hull.to_trimesh()
    ship = layout.ship_hull.to_trimesh()
    m_lo, m_hi = layout.module_hull.bounds_B
    s_lo, s_hi = layout.ship_hull.bounds_B
    y = np.linspace(-s.ramp.breadth / 2, s.ramp.breadth / 2, 21)
    edge_R = np.column_stack([np.full_like(y, s.ramp.length), y, np.zeros_like(y)])
    v_M = layout.module_hull.vertices_B
    margin = 2.0 * s.outcomes.separation_distance
    ramp_end, ship_gap = np.zeros(tq.size), np.zeros(tq.size)
    for k in range(tq.size):
        X_MW = np.linalg.inv(X_M[k])
        edge_W = edge_R @ X_R[k][:3, :3].T + X_R[k][:3, 3]
        edge_M = edge_W @ X_MW[:3, :3].T + X_MW[:3, 3]
        bound = float(_box_distance(edge_M, m_lo, m_hi).min())
        ramp_end[k] = bound if bound > margin else _min_distance_to_mesh(edge_M, module)
        X_SM = np.linalg.inv(X_S[k]) @ X_M[k]
        v_S = v_M @ X_SM[:3, :3].T + X_SM[:3, 3]
        bound = float(_box_distance(v_S, s_lo, s_hi).min())
        ship_gap[k] = bound if bound > margin else _min_distance_to_mesh(v_S, ship)
    return tq, ramp_end, ship_gap


def _after_separation(t, d, sep):
    """(least d after it first exceeds sep, that time), or (None, None) if it never does."""
    k = np.flatnonzero(d > sep)
    if not k.size:
        return None, None
    j = k[0] + int(np.argmin(d[k[0]:]))
    return float(d[j]), float(t[j])


def launch_outcomes(s, layout, wave_field, steps: dict, step_poses: dict, t_out,
                    out_poses) -> dict:
    """The outcomes (module docstring) from the step columns ``steps`` (name → (n,)) and
    poses (name → (n, 4, 4)), and the output samples' times and poses (clearances)."""
    t = steps["time"]
    out = {}
    t_rel = s.initial.module.release_time
    # Ramp phase ends when the centre of mass passes the ramp's end: x_R of the c.o.m. > L.
    p_com = np.column_stack([steps[n] for n in kinematics.MODULE_POSITION])
    X_R = step_poses["ramp"]
    x_R = np.einsum("nji,nj->ni", X_R[:, :3, :3], p_com - X_R[:, :3, 3])[:, 0]
    after = t >= t_rel
    past_end = first_time(t, after & (x_R > s.ramp.length))
    ramp_normal = steps.get(RAMP_NORMAL)
    last_contact_end = None
    if ramp_normal is not None:
        idx = np.flatnonzero(ramp_normal > 0.0)
        if idx.size and idx[-1] < t.size - 1:
            last_contact_end = float(t[idx[-1] + 1])
    wetted = steps.get(wetted_area_column("module"))
    entry = first_time(t, wetted > 0.0) if wetted is not None else None
    out["phases"] = {
        "reference": "MSC/Circ.616 (1993) annex 3.1.2",
        "ramp_start_time": t_rel,
        "rotation_start_time": past_end,
        "free_fall_start_time": last_contact_end,
        "water_entry_start_time": entry,
        "water_entry_before_leaving_ramp": bool(
            entry is not None and (last_contact_end is None or entry < last_contact_end)),
    }
    # Water entry.
    if entry is not None:
        k = int(np.flatnonzero(t == entry)[0])
        out["water_entry"] = {
            "time": entry,
            "pitch_deg": float(steps[kinematics.MODULE_RPY_DEG[1]][k]),
            "velocity_relative_to_water": [float(steps[n][k])
                                           for n in kinematics.MODULE_RELATIVE_VELOCITY],
            "hull_first": _hull_first(layout, wave_field, step_poses["module"][k], entry),
        }
        # Headway: mean velocity along x_S (aft, away from the transom) over the window.
        window = s.outcomes.headway_window
        t_end = min(entry + window, float(t[-1]))
        x_S = np.einsum("nji,nj->ni", step_poses["ship"][:, :3, :3],
                        p_com - step_poses["ship"][:, :3, 3])[:, 0]
        x0, x1 = np.interp(entry, t, x_S), np.interp(t_end, t, x_S)
        mean_v = (x1 - x0) / (t_end - entry) if t_end > entry else 0.0
        out["headway"] = {"window_s": t_end - entry, "mean_velocity_away_from_ship": mean_v,
                          "distance_gained": x1 - x0, "positive": bool(mean_v > 0.0),
                          "complete_window": bool(t_end - entry >= window - 1e-9)}
    # At rest: from when on the module stops heaving and rocking (it may still drift).
    if last_contact_end is not None:
        vz = np.abs(steps[kinematics.MODULE_VELOCITY[2]])
        w = np.linalg.norm(np.column_stack([steps[n] for n in
                                            kinematics.MODULE_ANGULAR_VELOCITY]), axis=1)
        o = s.outcomes
        moving = np.flatnonzero((t >= last_contact_end) & (
            (vz >= o.rest_heave_speed) | (w >= o.rest_angular_speed)))
        after = np.flatnonzero(t >= last_contact_end)
        if not moving.size:
            rest = float(t[after[0]])
        elif moving[-1] < t.size - 1:
            rest = float(t[moving[-1] + 1])
        else:
            rest = None
        out["rest"] = {"heave_speed_below_m_s": o.rest_heave_speed,
                       "angular_speed_below_rad_s": o.rest_angular_speed, "from_time": rest}
    # Clearances after the last ramp contact.
    if last_contact_end is not None:
        c = clearances(s, layout, t_out, out_poses, last_contact_end)
        if c is not None:
            tc, ramp_end, ship_gap = c
            sep = s.outcomes.separation_distance
            r_min, r_t = _after_separation(tc, ramp_end, sep)
            s_min, s_t = _after_separation(tc, ship_gap, sep)
            out["clearance_after_last_ramp_contact"] = {
                "from_time": last_contact_end, "separation_distance_m": sep,
                "ramp_end_edge_m": r_min, "ramp_end_edge_time": r_t,
                "ship_hull_m": s_min, "ship_hull_time": s_t,
                "ramp_end_edge_at_end_m": float(ramp_end[-1])}
    # Ramp angle and its stop.
    stop = steps.get(STOP_MOMENT.name)
    theta = steps[kinematics.RAMP_ANGLE_DEG]
    hits = stop is not None and bool(np.any((stop != 0.0) & (theta > s.ramp.max_angle_deg - 1)))
    i = int(np.argmax(theta))
    out["ramp"] = {"peak_angle_deg": float(theta[i]), "peak_angle_time": float(t[i]),
                   "hit_upper_stop": hits,
                   "peak_stop_moment": float(np.max(np.abs(stop))) if stop is not None else 0.0}
    return out


def _hull_first(layout, wave_field, X_WM, t) -> bool:
    """The module's deepest point below the local water surface at its first water contact
    lies in the lower half of the hull (z_M < height/2 above the keel plane)."""
    v = layout.module_hull.vertices_B
    p_W = v @ X_WM[:3, :3].T + X_WM[:3, 3]
    depth = wave_field.elevation(p_W, t) - p_W[:, 2] if wave_field is not None else -p_W[:, 2]
    lowest = v[int(np.argmax(depth))]
    z_keel = float(layout.module_hull.bounds_B[0, 2])
    height = float(np.ptp(v[:, 2]))
    return bool(lowest[2] - z_keel < 0.5 * height)
