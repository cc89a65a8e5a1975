"""One stability point: equilibrium, restoring-moment slope, linearisation and modes."""

from __future__ import annotations

import math

import numpy as np

from drake_launch.errors import ScenarioError
from drake_launch.scenario.load import check_key_value, check_number, field_meta, short_repr
from drake_launch.scenario.schema import Scenario
from drake_launch.stability.equilibrium import _set, find_equilibrium, stability_scenario
from drake_launch.stability.linearize import linearize, modes

#: Names of the arguments in messages (the command line passes its flags' names).
ARG_NAMES = dict(station="station", hinge_height="hinge_height", sea_level="sea_level",
                 pontoon_volume="pontoon_volume")


def check_stability_args(s, station=None, hinge_height=None, sea_level=0.0,
                         pontoon_volume=None, names=None, source="ramp_stability"):
    """The arguments of `ramp_stability` checked with the ranges of the scenario keys they
    stand for; ScenarioError naming the argument (or flag), the key and the range.

    - hinge_height: ship.hinge_height's range; and so is the hinge height above the raised
      water, hinge_height - sea_level;
    - station: initial.module.station's range, and on the ramp: [0, ramp.length];
    - pontoon_volume: the pontoon height it gives, V / (pontoon.length x pontoon.breadth),
      in pontoon.height's range.

    Returns (station, hinge_height, sea_level, pontoon_volume) as floats (or None).
    """
    n = {**ARG_NAMES, **(names or {})}
    if not isinstance(s, Scenario):
        raise ScenarioError(source, "scenario", f"expected a Scenario, got {short_repr(s)}")
    if hinge_height is not None:
        hinge_height = check_key_value("ship.hinge_height", hinge_height, n["hinge_height"])
    sea_level = check_number("float", sea_level, "sea_level", n["sea_level"], {})
    h = s.ship.hinge_height if hinge_height is None else hinge_height
    check_key_value("ship.hinge_height", h - sea_level,
                    f"{n['sea_level']} {sea_level:g} m (hinge height above the raised water)")
    if station is not None:
        if not s.module.present:
            raise ScenarioError(n["station"], "module.present",
                                f"a module station ({short_repr(station)}) with "
                                "module.present false: there is no module to place; give "
                                "no station (the ramp alone) or set module.present true")
        station = check_key_value("initial.module.station", station, n["station"])
        if not 0.0 <= station <= s.ramp.length:
            raise ScenarioError(n["station"], "initial.module.station",
                                f"value {station:g} m is not on the ramp: allowed [0, "
                                f"{s.ramp.length:g}] m (0 to ramp.length)")
    if pontoon_volume is not None:
        base = s.pontoon.length * s.pontoon.breadth
        _, _, meta = field_meta("pontoon.height")
        lo, hi = meta["range"]
        v = check_number("float", pontoon_volume, "pontoon.height", n["pontoon_volume"],
                         {"range": (lo * base, hi * base),
                          "unit": f"m^3 (pontoon.height's range [{lo:g}, {hi:g}] m over the "
                                  f"{s.pontoon.length:g} x {s.pontoon.breadth:g} m pontoon)"})
        if not s.pontoon.hull_mesh:  # the volume makes the pontoon's box: its mass in it
            from drake_launch.scenario.mass import box_vertices, check_mass_properties

            size = np.array([s.pontoon.length, s.pontoon.breadth, v / base])
            check_mass_properties(s, "pontoon", box_vertices(-0.5 * size, size), v,
                                  f"{n['pontoon_volume']} {v:g} m^3")
        pontoon_volume = v
    return station, hinge_height, sea_level, pontoon_volume


def hinge_moment(eq, theta: float) -> float:
    """Moment about the hinge axis (+y_S, positive lowering the free end) [N m] of gravity
    and of every applied force on the ramp, pontoon and module, with the module carried
    rigidly at its equilibrium pose relative to the ramp; contact and hook forces between
    module and ramp cancel."""
    ld, ctx = eq.launch, eq.context
    u = [theta] + (list(eq.module) if eq.module is not None else [])
    _set(ld, ctx, u)
    plant = ld.plant
    pc = ld.plant_context(ctx)
    o = plant.EvalBodyPoseInWorld(pc, ld.bodies["ship"]).translation()
    axis = plant.EvalBodyPoseInWorld(pc, ld.bodies["ship"]).rotation().matrix()[:, 1]
    names = [n for n in ("ramp", "pontoon", "module") if n in ld.bodies]
    idx = {int(ld.bodies[n].index()) for n in names}
    g = np.array([0.0, 0.0, -ld.scenario.environment.gravity])
    m = 0.0
    for n in names:
        b = ld.bodies[n]
        p = plant.EvalBodyPoseInWorld(pc, b).multiply(b.default_com())
        m += np.cross(p - o, b.default_mass() * g) @ axis
    forces = ld.applied_spatial_forces(ctx)
    for F in forces:
        if int(F.body_index) not in idx:
            continue
        X = plant.EvalBodyPoseInWorld(pc, plant.get_body(F.body_index))
        p = X.multiply(F.p_BoBq_B)
        f = F.F_Bq_W.translational()
        m += (F.F_Bq_W.rotational() + np.cross(p - o, f)) @ axis
    return float(m)


def hinge_participation(A: np.ndarray, j_theta: int) -> tuple[np.ndarray, np.ndarray]:
    """(λ, p): the eigenvalues of A and each mode's participation in the hinge angle's
    response to a hinge-angle release, p_k = |(V⁻¹ e_θ)_k V_θk|: the ramp swings as
    θ(t) = Σ_k (V⁻¹ e_θ)_k V_θk e^{λ_k t}. With the radiation memory's states in the model
    (a `bem` pontoon) many modes have a large hinge component in their eigenvector; the
    one the ramp swings in is the one that carries the swing."""
    lam, V = np.linalg.eig(A)
    e = np.zeros(A.shape[0])
    e[j_theta] = 1.0
    c = np.linalg.solve(V, e)
    return lam, np.abs(c * V[j_theta])


def pitch_mode(A: np.ndarray, ms, j_theta: int):
    """The ramp's pitch mode among `modes` ``ms``: the oscillatory (or, failing that, any
    non-neutral) mode of largest `hinge_participation`."""
    lam, p = hinge_participation(A, j_theta)
    live = [m for m in ms if m.damping_ratio is not None]  # not neutral (`modes`)
    if not live:
        return None
    osc = [m for m in live if m.period is not None] or live

    def weight(m):
        return float(p[np.argmin(np.abs(lam - m.eigenvalue))])

    return max(osc, key=weight)


def state_names(ld) -> list[str]:
    """Names of the Diagram's continuous states, in order: the plant's (Drake's names),
    then each other system's as ``<system>.x<i>`` (the force host's as ``<effect>.x<i>``,
    e.g. the radiation memory's ``radiation.x<i>``)."""
    names = []
    for sys_ in ld.diagram.GetSystems():
        n = sys_.num_continuous_states()
        if n == 0:
            continue
        if sys_ is ld.plant:
            names += list(ld.plant.GetStateNames(add_model_instance_prefix=False))
        elif hasattr(sys_, "continuous_state_names"):  # the force host: its effects' names
            names += sys_.continuous_state_names()
        else:
            names += [f"{sys_.get_name()}.x{i}" for i in range(n)]
    return names


def ramp_stability(s, station=None, hinge_height=None, sea_level=0.0, pontoon_volume=None):
    """The stability report of one configuration (see `stability_scenario`): a dict.

    Raises:
        ScenarioError: an argument outside the range of the key it stands for
            (`check_stability_args`), before anything is built.
    """
    station, hinge_height, sea_level, pontoon_volume = check_stability_args(
        s, station, hinge_height, sea_level, pontoon_volume)
    sc = stability_scenario(s, station, hinge_height, sea_level, pontoon_volume)
    eq = find_equilibrium(sc)
    ld, ctx = eq.launch, eq.context
    # Restoring-moment slope: −dM/dθ by a central difference (the moment is smooth).
    d = 1e-5
    slope = -(hinge_moment(eq, eq.angle + d) - hinge_moment(eq, eq.angle - d)) / (2 * d)
    _set(ld, ctx, [eq.angle] + (list(eq.module) if eq.module is not None else []))
    x_eq = ctx.get_continuous_state_vector().CopyToVector()
    names = state_names(ld)
    lin = linearize(ld.diagram, ctx)
    ctx.SetContinuousState(x_eq)
    ms = modes(lin.A, names)
    pitch = pitch_mode(lin.A, ms, ld.hinge.position_start())
    stop = ld.output(ctx, "ramp_stop.stop_torque")[0]
    ws = ld.result(ctx, "wetted_surface")
    names_h = [b.name for b in ws.bodies]
    k = names_h.index("pontoon")
    S_wet = float(ws.wetted_area[k])
    S_all = float(ws.bodies[k].hull.area)
    state = "dry" if S_wet <= 1e-9 else ("fully immersed" if S_wet >= S_all * (1 - 1e-9)
                                          else "partly immersed")
    max_re = max((m.eigenvalue.real for m in ms), default=0.0)
    # Neutral modes (the module's free sliding across the ramp, the quaternion's norm) sit
    # at λ ≈ 0 within the linearisation error; growth beyond that is instability.
    tol = max(1e3 * lin.error, 1e-6)
    return dict(
        scenario=s.name,
        hinge_height=sc.ship.hinge_height + sea_level,
        sea_level=sea_level,
        hinge_height_above_water=sc.ship.hinge_height,
        module_station=station,
        pontoon_volume=sc.pontoon.length * sc.pontoon.breadth * sc.pontoon.height,
        converged=eq.converged,
        residual=eq.residual,
        equilibrium_angle_deg=math.degrees(eq.angle),
        all_equilibria=[dict(angle_deg=math.degrees(a), statically_stable=st)
                        for a, st in eq.all_angles],
        module_pose_on_ramp=(dict(station=eq.module[0], normal_offset=eq.module[1],
                                  pitch_deg=math.degrees(eq.module[2]))
                             if eq.module is not None else None),
        on_stop=bool(abs(stop) > 0.0),
        stop_moment=float(stop),
        pontoon=state,
        pontoon_wetted_area=S_wet,
        restoring_moment_slope=slope,
        pitch_period=pitch.period if pitch is not None else None,
        pitch_damping_ratio=pitch.damping_ratio if pitch is not None else None,
        pitch_eigenvalue=[pitch.eigenvalue.real, pitch.eigenvalue.imag] if pitch else None,
        stable=bool(max_re <= tol),
        max_real_eigenvalue=float(max_re),
        linearisation=dict(method=lin.method, error=lin.error),
        eigenvalues=[[m.eigenvalue.real, m.eigenvalue.imag] for m in ms],
        modes=[dict(eigenvalue=[m.eigenvalue.real, m.eigenvalue.imag], period=m.period,
                    damping_ratio=m.damping_ratio, dominant=m.dominant) for m in ms],
        _equilibrium=eq, _linearization=lin,
    )
