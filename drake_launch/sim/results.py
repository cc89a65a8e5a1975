"""`LaunchResult`: the sampled launch and the quantities derived from it.

Everything here is computed after the run from the recorded samples (state, body spatial
accelerations, diagnostics), with one plant context for the kinematics. Columns and the
summary are documented in the README ("Outputs").
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.math import RollPitchYaw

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


def build_result(ld, recorder, stats) -> LaunchResult:
    s = ld.scenario
    g = s.environment.gravity
    plant = ld.plant
    t = np.array(recorder.t)
    X = np.array(recorder.x)
    A = np.array(recorder.acc)  # (n, nbodies, 6) [alpha; a] at body origins, W
    n = t.size
    ctx = plant.CreateDefaultContext()
    names = tuple(ld.bodies)
    poses = {k: np.zeros((n, 4, 4)) for k in names}
    module = ld.bodies.get("module")
    mi = int(module.index()) if module is not None else None
    com_M = np.asarray(s.module.center_of_mass, float)
    p_com = np.zeros((n, 3))
    v_com = np.zeros((n, 3))
    w = np.zeros((n, 3))
    rpy = np.zeros((n, 3))
    a_com = np.zeros((n, 3))
    alpha = A[:, mi, :3] if module is not None else np.zeros((n, 3))
    spec_M = np.zeros((n, 3))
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
        Xm = poses["module"][i]
        R = Xm[:3, :3]
        r = R @ com_M
        p_com[i] = Xm[:3, 3] + r
        V = plant.EvalBodySpatialVelocityInWorld(ctx, module)
        w[i] = V.rotational()
        v_com[i] = V.translational() + np.cross(w[i], r)
        a_com[i] = A[i, mi, 3:] + np.cross(alpha[i], r) + np.cross(w[i], np.cross(w[i], r))
        spec_M[i] = R.T @ (a_com[i] + np.array([0.0, 0.0, g])) / g
        rpy[i] = RollPitchYaw(R).vector()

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
    contact = np.array(recorder.diag.get("contact_summary", np.zeros((n, len(SUMMARY_FIELDS)))))
    if contact.size == 0:
        contact = np.zeros((n, len(SUMMARY_FIELDS)))
    f = {name: contact[:, j] for j, name in enumerate(SUMMARY_FIELDS)}
    cols["contact_force_x"] = f["module_fx"]
    cols["contact_force_y"] = f["module_fy"]
    cols["contact_force_z"] = f["module_fz"]
    cols["contact_force"] = np.linalg.norm(contact[:, :3], axis=1)
    cols["ramp_contact_normal_force"] = f["ramp_normal_force"]
    cols["ship_contact_normal_force"] = f["ship_normal_force"]
    cols["ramp_contact_nodes"] = f["ramp_active_nodes"]
    stop = np.array(recorder.diag.get("stop_torque", np.zeros((n, 1)))).reshape(n, -1)
    cols["ramp_stop_moment"] = stop[:, 0] if stop.size else np.zeros(n)
    hull_names = [b.name for b in ld.systems["wetted_surface"].bodies] \
        if "wetted_surface" in ld.systems else []
    wetted = np.array(recorder.diag.get("wetted_area", np.zeros((n, 0)))).reshape(n, -1)
    for name in ("module", "pontoon", "ramp_structure"):
        cols[f"{name}_wetted_area"] = (wetted[:, hull_names.index(name)]
                                       if name in hull_names else np.zeros(n))

    on_ramp = f["ramp_normal_force"] > 0.0
    idx = np.flatnonzero(on_ramp)
    if idx.size == 0:
        last_contact_end = None
        still_on_ramp = False
    elif idx[-1] == n - 1:
        last_contact_end = None
        still_on_ramp = True
    else:
        last_contact_end = float(t[idx[-1] + 1])
        still_on_ramp = False
    a_mag = np.linalg.norm(a_com, axis=1)
    sf_mag = np.linalg.norm(spec_M, axis=1)

    def acc_entry(v, tt):
        return {"value_m_s2": v, "value_g": v / g, "time": tt}

    ax_pk, ax_t = _peak(t, a_com[:, 0])
    az_pk, az_t = _peak(t, a_com[:, 2])
    am_pk, am_t = _peak(t, a_mag)
    ey_pk, ey_t = _peak(t, alpha[:, 1])
    sf_pk, sf_t = _peak(t, sf_mag)
    cf_pk, cf_t = _peak(t, cols["contact_force"])
    ra_i = int(np.argmax(ramp_angle))
    entry = _first_time(t, cols["module_wetted_area"] > 0.0) if module is not None else None
    entry_v = None
    if entry is not None:
        k = int(np.flatnonzero(t == entry)[0])
        entry_v = v_com[k].tolist()
    summary = {
        "scenario": s.name,
        "duration": float(t[-1]) if n else 0.0,
        "last_ramp_contact_end_time": last_contact_end,
        "module_still_on_ramp_at_end": still_on_ramp,
        "water_entry_time": entry,
        "module_velocity_at_water_entry": entry_v,
        "peak_acceleration": {
            "ax": acc_entry(ax_pk, ax_t),
            "az": acc_entry(az_pk, az_t),
            "magnitude": acc_entry(am_pk, am_t),
        },
        "peak_angular_acceleration_y": {"value_rad_s2": ey_pk, "time": ey_t},
        "peak_specific_force_g": {"value_g": sf_pk, "time": sf_t},
        "peak_contact_force": {"value_N": cf_pk, "time": cf_t},
        "peak_ramp_angle": {"value_deg": float(np.degrees(ramp_angle[ra_i])),
                            "time": float(t[ra_i])},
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
    return LaunchResult(scenario=s, columns=cols, summary=summary, poses=poses, stats=stats,
                        layout=ld.layout, wave_field=ld.wave_field)
