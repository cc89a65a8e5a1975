"""`LaunchResult`: the sampled launch and the quantities derived from it.

Everything here is computed after the run, with one plant context for the kinematics,
from the step records (state and its derivative, body spatial accelerations, diagnostics
at every integrator step). The timeseries is sampled uniformly at `simulation.sample_rate`
(states by cubic Hermite interpolation between steps, diagnostics linearly); the summary's
peaks and events are read off the step records, which are exact solution points. Columns
and the summary are documented in the README ("Outputs").
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.math import RollPitchYaw
from scipy.interpolate import CubicHermiteSpline

from drake_launch.contact.node_contact import SUMMARY_FIELDS


@dataclasses.dataclass
class LaunchResult:
    """A simulated launch.

    Attributes:
        scenario: the scenario that was run.
        columns: ordered mapping column name → (n,) array, the content of timeseries.csv.
        summary: the content of summary.json.
        poses: name → (n, 4, 4) homogeneous X_WB of ship, ramp, pontoon and module.
        stats: integrator statistics and wall time.
    """

    scenario: object
    columns: dict
    summary: dict
    poses: dict
    stats: dict
    layout: object = None
    wave_field: object = None
    steps: dict = None  # the same columns at every integrator step (exact points)

    @property
    def time(self) -> np.ndarray:
        return self.columns["time"]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]


def _first_time(t, mask):
    i = np.flatnonzero(mask)
    return float(t[i[0]]) if i.size else None


def _peak(t, v):
    i = int(np.argmax(np.abs(v)))
    return float(v[i]), float(t[i])


def _columns(ld, t, X, A, diag) -> tuple[dict, dict]:
    """Columns (timeseries names) and extra arrays from states X, body accelerations A
    ((n, nb, 6) [α; a] at body origins, W) and diagnostics at times t."""
    s = ld.scenario
    g = s.environment.gravity
    plant = ld.plant
    n = t.size
    ctx = plant.CreateDefaultContext()
    names = tuple(ld.bodies)
    poses = {k: np.zeros((n, 4, 4)) for k in names}
    module = ld.bodies.get("module")
    mi = int(module.index()) if module is not None else None
    com_M = np.asarray(s.module.center_of_mass, float)
    p_com, v_com, w, rpy, a_com, spec_M = (np.zeros((n, 3)) for _ in range(6))
    alpha = A[:, mi, :3] if module is not None else np.zeros((n, 3))
    ramp_angle = np.zeros(n)
    ramp_rate = np.zeros(n)
    for i in range(n):
        plant.SetPositionsAndVelocities(ctx, X[i])
        for k in names:
            poses[k][i] = plant.EvalBodyPoseInWorld(ctx, ld.bodies[k]).GetAsMatrix4()
        ramp_angle[i] = ld.ramp_angle(ctx)
        if ld.hinge is not None:
            ramp_rate[i] = ld.hinge.get_angular_rate(ctx)
        if module is None:
            continue
        V = plant.EvalBodySpatialVelocityInWorld(ctx, module)
        w[i] = V.rotational()
        v_com[i] = V.translational()
        rpy[i] = RollPitchYaw(poses["module"][i][:3, :3]).vector()
    if module is not None:
        R = poses["module"][:, :3, :3]
        r = R @ com_M
        p_com = poses["module"][:, :3, 3] + r
        v_com = v_com + np.cross(w, r)
        a_com = A[:, mi, 3:] + np.cross(alpha, r) + np.cross(w, np.cross(w, r))
        spec_M = np.einsum("nji,nj->ni", R, a_com + np.array([0.0, 0.0, g])) / g

    cols = {"time": t}
    for j, ax in enumerate("xyz"):
        cols[f"module_{ax}"] = p_com[:, j]
    for j, ang in enumerate(("roll", "pitch", "yaw")):
        cols[f"module_{ang}_deg"] = np.degrees(rpy[:, j])
    for j, ax in enumerate("xyz"):
        cols[f"module_v{ax}"] = v_com[:, j]
    for j, ax in enumerate("xyz"):
        cols[f"module_w{ax}"] = w[:, j]
    for j, ax in enumerate("xyz"):
        cols[f"module_a{ax}"] = a_com[:, j]
    for j, ax in enumerate("xyz"):
        cols[f"module_alpha_{ax}"] = alpha[:, j]
    for j, ax in enumerate("xyz"):
        cols[f"module_specific_force_{ax}_M_g"] = spec_M[:, j]
    cols["ramp_angle_deg"] = np.degrees(ramp_angle)
    cols["ramp_rate"] = ramp_rate
    contact = diag.get("contact_summary")
    if contact is None or contact.size == 0:
        contact = np.zeros((n, len(SUMMARY_FIELDS)))
    f = {name: contact[:, j] for j, name in enumerate(SUMMARY_FIELDS)}
    cols["contact_force_x"] = f["module_fx"]
    cols["contact_force_y"] = f["module_fy"]
    cols["contact_force_z"] = f["module_fz"]
    cols["contact_force"] = np.linalg.norm(contact[:, :3], axis=1)
    cols["ramp_contact_normal_force"] = f["ramp_normal_force"]
    cols["ship_contact_normal_force"] = f["ship_normal_force"]
    cols["ramp_contact_nodes"] = f["ramp_active_nodes"]
    stop = diag.get("stop_torque")
    cols["ramp_stop_moment"] = stop[:, 0] if stop is not None else np.zeros(n)
    hull_names = [b.name for b in ld.systems["wetted_surface"].bodies] \
        if "wetted_surface" in ld.systems else []
    wetted = diag.get("wetted_area")
    for name in ("module", "pontoon", "ramp_structure"):
        cols[f"{name}_wetted_area"] = (wetted[:, hull_names.index(name)]
                                       if name in hull_names else np.zeros(n))
    k = hull_names.index("module") if "module" in hull_names else None

    def module_entry(name, j):
        """Entry j of the module's 6-block of a per-hull diagnostic, zeros if absent."""
        W = diag.get(name)
        if W is None or k is None or W.shape[1] <= 6 * k + j:
            return np.zeros(n)
        return W[:, 6 * k + j]

    for label, idx in (("module_added_mass_x_M", 3), ("module_added_mass_y_M", 4),
                       ("module_added_mass_z_M", 5), ("module_added_inertia_y_M", 1)):
        cols[label] = module_entry("added_mass", idx)
    for key, label in (("hydrostatics_wrenches", "hydrostatic"), ("panel_drag_wrenches", "drag"),
                       ("slamming_wrench", "slamming")):
        for j, ax in enumerate("xyz"):
            cols[f"module_{label}_force_{ax}"] = module_entry(key, 3 + j)
    rate = diag.get("wetted_area_rate")
    cols["module_wetted_area_rate"] = rate[:, k] if (rate is not None and k is not None) \
        else np.zeros(n)
    # Waves: elevation at the ramp's free end (centre of its end edge) and the module's
    # velocity relative to the water at its centre of mass.
    wf = ld.wave_field
    zeta_end = np.zeros(n)
    u_cm = np.zeros((n, 3))
    if not wf.is_still:
        end_R = np.array([s.ramp.length, 0.0, 0.0])
        for i in range(n):
            p_end = poses["ramp"][i][:3, :3] @ end_R + poses["ramp"][i][:3, 3]
            zeta_end[i] = wf.elevation(p_end[None, :], t[i])[0]
            if module is not None:
                u_cm[i] = wf.velocity(p_com[i][None, :], t[i])[0]
    cols["wave_elevation_ramp_end"] = zeta_end
    v_rel = v_com - u_cm
    for j, ax in enumerate("xyz"):
        cols[f"module_relative_v{ax}"] = v_rel[:, j]
    extra = dict(poses=poses, a_com=a_com, alpha=alpha, spec_M=spec_M, v_com=v_com,
                 v_rel=v_rel, ramp_angle=ramp_angle, ramp_normal=f["ramp_normal_force"])
    return cols, extra


def _uniform_samples(ld, recorder, steps_diag, T):
    """States, body accelerations and diagnostics on the uniform output grid.

    States are the cubic Hermite interpolant (scipy) through the step ends with their
    recorded time derivatives, generalized accelerations its derivative (exact at the step
    ends), body accelerations from those by `CalcSpatialAccelerationsFromVdot`, and
    diagnostics are interpolated linearly between the step records.
    """
    s = ld.scenario
    plant = ld.plant
    ts = np.array(recorder.t)
    rate = s.simulation.sample_rate
    t = np.arange(0.0, T + 0.5 / rate, 1.0 / rate)
    t = t[t <= ts[-1] + 1e-12]
    t[-1] = min(t[-1], ts[-1])
    spline = CubicHermiteSpline(ts, np.array(recorder.x), np.array(recorder.xdot), axis=0)
    X = spline(t)
    Xd = spline(t, 1)
    nq, nv = plant.num_positions(), plant.num_velocities()
    if "module" in ld.bodies:
        qs = ld.bodies["module"].floating_positions_start()
        X[:, qs:qs + 4] /= np.linalg.norm(X[:, qs:qs + 4], axis=1, keepdims=True)
    ctx = plant.CreateDefaultContext()
    A = np.zeros((t.size, plant.num_bodies(), 6))
    for i in range(t.size):
        plant.SetPositionsAndVelocities(ctx, X[i])
        acc = plant.CalcSpatialAccelerationsFromVdot(ctx, Xd[i, nq:nq + nv])
        A[i] = np.array([a.get_coeffs() for a in acc])
    diag = {}
    for name, V in steps_diag.items():
        diag[name] = np.column_stack([np.interp(t, ts, V[:, j]) for j in range(V.shape[1])]) \
            if V.shape[1] else np.zeros((t.size, 0))
    return t, X, A, diag


def build_result(ld, recorder, stats, T) -> LaunchResult:
    s = ld.scenario
    g = s.environment.gravity
    ts = np.array(recorder.t)
    steps_diag = {k: np.asarray(v).reshape(len(ts), -1) for k, v in recorder.diag.items()}
    t, X, A, diag = _uniform_samples(ld, recorder, steps_diag, T)
    cols, ex = _columns(ld, t, X, A, diag)
    # Peaks and events are read off the step records: exact solution points.
    scols, sx = _columns(ld, ts, np.array(recorder.x), np.array(recorder.acc), steps_diag)
    module = ld.bodies.get("module")

    on_ramp = sx["ramp_normal"] > 0.0
    idx = np.flatnonzero(on_ramp)
    if idx.size == 0:
        last_contact_end, still_on_ramp = None, False
    elif idx[-1] == ts.size - 1:
        last_contact_end, still_on_ramp = None, True
    else:
        last_contact_end, still_on_ramp = float(ts[idx[-1] + 1]), False
    # Peaks of the launch: from the module's release on (a held module's start-up and the
    # growing sea before it are not the launch).
    t_rel = s.initial.module.release_time if module is not None else 0.0
    w = ts >= min(t_rel, ts[-1])
    tw = ts[w]
    a_com = sx["a_com"][w]

    def acc_entry(v, tt):
        return {"value_m_s2": v, "value_g": v / g, "time": tt}

    ax_pk, ax_t = _peak(tw, a_com[:, 0])
    az_pk, az_t = _peak(tw, a_com[:, 2])
    am_pk, am_t = _peak(tw, np.linalg.norm(a_com, axis=1))
    ey_pk, ey_t = _peak(tw, sx["alpha"][w][:, 1])
    sf_pk, sf_t = _peak(tw, np.linalg.norm(sx["spec_M"][w], axis=1))
    cf_pk, cf_t = _peak(tw, scols["contact_force"][w])
    ra_i = int(np.argmax(sx["ramp_angle"]))
    entry = _first_time(ts, scols["module_wetted_area"] > 0.0) if module is not None else None
    entry_v = entry_rel = None
    if entry is not None:
        k_e = int(np.flatnonzero(ts == entry)[0])
        entry_v = sx["v_com"][k_e].tolist()
        entry_rel = sx["v_rel"][k_e].tolist()
    summary = {
        "scenario": s.name,
        "duration": float(ts[-1]),
        "last_ramp_contact_end_time": last_contact_end,
        "module_still_on_ramp_at_end": still_on_ramp,
        "release_time": t_rel,
        "peaks_from_time": float(tw[0]),
        "water_entry_time": entry,
        "module_velocity_at_water_entry": entry_v,
        "module_velocity_relative_to_water_at_entry": entry_rel,
        "peak_acceleration": {
            "ax": acc_entry(ax_pk, ax_t),
            "az": acc_entry(az_pk, az_t),
            "magnitude": acc_entry(am_pk, am_t),
        },
        "peak_angular_acceleration_y": {"value_rad_s2": ey_pk, "time": ey_t},
        "peak_specific_force_g": {"value_g": sf_pk, "time": sf_t},
        "peak_contact_force": {"value_N": cf_pk, "time": cf_t},
        "peak_ramp_angle": {"value_deg": float(np.degrees(sx["ramp_angle"][ra_i])),
                            "time": float(ts[ra_i])},
        "wall_time_s": stats["wall_time"],
        "simulated_to_wall_time_ratio": stats["simulated_time"] / max(stats["wall_time"], 1e-12),
        "integrator": {
            "scheme": s.simulation.integrator,
            "accuracy": s.simulation.accuracy,
            "max_step": s.simulation.max_step,
            "num_steps": stats["num_steps"],
            "num_derivative_evaluations": stats["num_derivative_evaluations"],
            "largest_step": stats["largest_step"],
            "smallest_step": stats["smallest_step"],
        },
    }
    return LaunchResult(scenario=s, columns=cols, summary=summary, poses=ex["poses"],
                        stats=stats, layout=ld.layout, wave_field=ld.wave_field,
                        steps=scols)
