"""The plant's own columns: body poses and the module's motion at its centre of mass, from
states and accelerations (no force system involved).

Column names are the constants below (README, "Outputs"); effects that summarise
something at an instant (the velocity at water entry, say) read these constants, not
string copies of them. Frames and signs: CONVENTIONS.md.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RollPitchYaw

MODULE_POSITION = ("module_x", "module_y", "module_z")  # centre of mass in W [m]
MODULE_RPY_DEG = ("module_roll_deg", "module_pitch_deg", "module_yaw_deg")
MODULE_VELOCITY = ("module_vx", "module_vy", "module_vz")  # of the centre of mass, W [m/s]
MODULE_ANGULAR_VELOCITY = ("module_wx", "module_wy", "module_wz")  # W [rad/s]
MODULE_ACCELERATION = ("module_ax", "module_ay", "module_az")  # centre of mass, W [m/s²]
MODULE_ANGULAR_ACCELERATION = ("module_alpha_x", "module_alpha_y", "module_alpha_z")
MODULE_SPECIFIC_FORCE_G = ("module_specific_force_x_M_g", "module_specific_force_y_M_g",
                           "module_specific_force_z_M_g")  # (a − g)/g in module axes
RAMP_ANGLE_DEG = "ramp_angle_deg"  # relative to the ship, free end down positive
RAMP_RATE = "ramp_rate"  # [rad/s]
WAVE_ELEVATION_RAMP_END = "wave_elevation_ramp_end"  # [m]
MODULE_RELATIVE_VELOCITY = ("module_relative_vx", "module_relative_vy",
                            "module_relative_vz")  # relative to the water at the c.o.m.


def ramp_angle(model, plant_context) -> float:
    """θ [rad] of the ramp relative to the ship (CONVENTIONS.md)."""
    if model.hinge is not None:
        return model.hinge.get_angle(plant_context)
    return float(np.radians(model.scenario.ramp.lock_angle_deg))


def kinematic_columns(model, wave_field, t, X, A):
    """(columns, extra) at times t (n,) from plant states X (n, nx) and body spatial
    accelerations A ((n, nb, 6) [α; a] of the body origins, W).

    ``extra`` holds what the summaries need besides the columns: ``poses`` (name → (n, 4,
    4) X_WB), ``a_com``, ``alpha``, ``spec_M``, ``v_com``, ``v_rel`` ((n, 3) each),
    ``ramp_angle`` (n,) [rad] and ``slip_speed`` (n,): the speed of the module's centre of
    mass relative to the ramp's material point there [m/s].
    """
    s = model.scenario
    g = s.environment.gravity
    plant = model.plant
    n = t.size
    ctx = plant.CreateDefaultContext()
    names = tuple(model.bodies)
    poses = {k: np.zeros((n, 4, 4)) for k in names}
    module = model.bodies.get("module")
    mi = int(module.index()) if module is not None else None
    com_M = np.asarray(s.module.center_of_mass, float)
    p_com, rpy, a_com, spec_M = (np.zeros((n, 3)) for _ in range(4))
    alpha = A[:, mi, :3] if module is not None else np.zeros((n, 3))
    # The hinge's angle and rate are its q and v (`ramp_angle` without a hinge).
    if model.hinge is not None:
        theta = np.array(X[:, model.hinge.position_start()], float)
        theta_dot = np.array(X[:, plant.num_positions() + model.hinge.velocity_start()], float)
    else:
        theta = np.full(n, ramp_angle(model, ctx))
        theta_dot = np.zeros(n)
    ramp = model.bodies["ramp"]
    V_WM = np.zeros((n, 6))  # the module's and the ramp's [ω; v_Bo], W
    V_WR = np.zeros((n, 6))
    bodies = [(poses[k], model.bodies[k]) for k in names]
    # One plant evaluation per sample (Drake's kinematics); the arithmetic on the results
    # is vectorised below.
    for i in range(n):
        plant.SetPositionsAndVelocities(ctx, X[i])
        for out, body in bodies:
            out[i] = plant.EvalBodyPoseInWorld(ctx, body).GetAsMatrix4()
        if module is None:
            continue
        V_WM[i] = plant.EvalBodySpatialVelocityInWorld(ctx, module).get_coeffs()
        V_WR[i] = plant.EvalBodySpatialVelocityInWorld(ctx, ramp).get_coeffs()
        rpy[i] = RollPitchYaw(poses["module"][i][:3, :3]).vector()
    w = V_WM[:, :3]
    v_com = V_WM[:, 3:]
    v_ramp = np.zeros((n, 3))  # velocity of the ramp's material point at the c.o.m.
    if module is not None:
        R = poses["module"][:, :3, :3]
        r = R @ com_M
        p_com = poses["module"][:, :3, 3] + r
        v_com = v_com + np.cross(w, r)
        r_R = p_com - poses["ramp"][:, :3, 3]
        v_ramp = V_WR[:, 3:] + np.cross(V_WR[:, :3], r_R)
        a_com = A[:, mi, 3:] + np.cross(alpha, r) + np.cross(w, np.cross(w, r))
        spec_M = np.einsum("nji,nj->ni", R, a_com + np.array([0.0, 0.0, g])) / g

    cols = {"time": t}
    # The module's columns only with a module (no columns of zeros for a body not there).
    module_cols = ((MODULE_POSITION, p_com), (MODULE_RPY_DEG, np.degrees(rpy)),
                   (MODULE_VELOCITY, v_com), (MODULE_ANGULAR_VELOCITY, w),
                   (MODULE_ACCELERATION, a_com), (MODULE_ANGULAR_ACCELERATION, alpha),
                   (MODULE_SPECIFIC_FORCE_G, spec_M))
    for names3, V3 in module_cols if module is not None else ():
        for j, name in enumerate(names3):
            cols[name] = V3[:, j]
    cols[RAMP_ANGLE_DEG] = np.degrees(theta)
    cols[RAMP_RATE] = theta_dot
    # Waves: elevation at the ramp's free end (centre of its end edge) and the module's
    # velocity relative to the water at its centre of mass.
    zeta_end = np.zeros(n)
    u_cm = np.zeros((n, 3))
    if wave_field is not None and not wave_field.is_still:
        end_R = np.array([s.ramp.length, 0.0, 0.0])
        for i in range(n):
            p_end = poses["ramp"][i][:3, :3] @ end_R + poses["ramp"][i][:3, 3]
            zeta_end[i] = wave_field.elevation(p_end[None, :], t[i])[0]
            if module is not None:
                u_cm[i] = wave_field.velocity(p_com[i][None, :], t[i])[0]
    cols[WAVE_ELEVATION_RAMP_END] = zeta_end
    v_rel = v_com - u_cm
    for j, name in enumerate(MODULE_RELATIVE_VELOCITY if module is not None else ()):
        cols[name] = v_rel[:, j]
    extra = dict(poses=poses, a_com=a_com, alpha=alpha, spec_M=spec_M, v_com=v_com,
                 v_rel=v_rel, ramp_angle=theta,
                 slip_speed=np.linalg.norm(v_com - v_ramp, axis=1))
    return cols, extra
