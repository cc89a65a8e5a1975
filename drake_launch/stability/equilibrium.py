"""Static equilibrium of the ramp (and of the module resting on it) in still water.

The stability configuration (`stability_scenario`): still water, a fixed ship, the ramp
free on its hinge, and either no module or the module held on the ramp at a station. The
equilibrium is where the Diagram's accelerations vanish at zero velocity; on the centre
plane the unknowns are the ramp angle θ and the module's station s, normal offset n and
relative pitch φ, the equations the hinge acceleration and the module's ω̇_y, v̇_x, v̇_z.
θ is bracketed by a scan and `brentq`, the module's unknowns solved by `root` at each θ;
the stable equilibrium nearest the initial angle is returned, all are listed.
Theory: docs/stability.md.
"""

from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from scipy.optimize import root

from drake_launch.diagram.launch_diagram import LaunchDiagram, make_launch_diagram
from drake_launch.errors import DrakeLaunchError
from drake_launch.model.layout import X_WS_at_rest


def stability_scenario(s, station: float | None, hinge_height: float | None = None,
                       sea_level: float = 0.0, pontoon_volume: float | None = None):
    """A copy of scenario ``s`` set up for a stability study (module docstring).

    Args:
        station: the module's trailing end along the ramp [m]; None: no module.
        hinge_height: hinge height above the *nominal* still water [m] (default: the
            scenario's).
        sea_level: rise of the mean water level above nominal [m]; it lowers the hinge's
            height above the water by as much.
        pontoon_volume: pontoon volume [m³] (its height changes, length and breadth stay).
    """
    s = copy.deepcopy(s)
    h = s.ship.hinge_height if hinge_height is None else hinge_height
    s.ship.hinge_height = h - sea_level
    s.ship.motion = "fixed"
    s.ship.forward_speed = 0.0
    s.effects.waves = False
    s.effects.wind = False
    s.ramp.lock_angle_deg = None
    if pontoon_volume is not None:
        s.pontoon.height = pontoon_volume / (s.pontoon.length * s.pontoon.breadth)
    if station is None:
        s.module.present = False
    else:
        s.module.present = True
        s.initial.module.placement = "on_ramp"
        s.initial.module.station = station
        s.initial.module.release_time = math.inf  # the hook never lets go
        s.initial.module.velocity = [0.0, 0.0, 0.0]
        s.initial.module.angular_velocity = [0.0, 0.0, 0.0]
    s.initial.ramp_angular_velocity = 0.0
    return s


@dataclasses.dataclass
class Equilibrium:
    """A static equilibrium of a stability configuration."""

    launch: LaunchDiagram
    context: object  # Diagram context at the equilibrium (zero velocity)
    angle: float  # ramp angle θ [rad]
    module: tuple | None  # (s, n, φ) of the module relative to the ramp, or None
    residual: float  # max |acceleration| left [rad/s², m/s²]
    converged: bool
    all_angles: list = dataclasses.field(default_factory=list)  # [(θ, statically stable)]


def _set(ld: LaunchDiagram, context, u):
    pc = ld.plant_context(context)
    ld.plant.SetVelocities(pc, np.zeros(ld.plant.num_velocities()))
    theta = u[0]
    ld.hinge.set_angle(pc, theta)
    if "module" in ld.bodies:
        s, n, phi = u[1:]
        X_WR = X_WS_at_rest(ld.scenario) @ RigidTransform(RotationMatrix.MakeYRotation(theta),
                                                          np.zeros(3))
        X_RM = RigidTransform(RotationMatrix.MakeYRotation(phi), [s, 0.0, n])
        ld.plant.SetFreeBodyPose(pc, ld.bodies["module"], X_WR @ X_RM)


def _residual(ld: LaunchDiagram, context, u):
    _set(ld, context, u)
    xd = ld.diagram.EvalTimeDerivatives(context).CopyToVector()
    plant = ld.plant
    nq = plant.num_positions()
    r = [xd[nq + ld.hinge.velocity_start()]]
    if "module" in ld.bodies:
        v0 = ld.bodies["module"].floating_velocities_start_in_v()
        # [ω̇; v̇] of the free body: ω̇_y, v̇_x, v̇_z.
        r += [xd[nq + v0 + 1], xd[nq + v0 + 3], xd[nq + v0 + 5]]
    return np.array(r)


def find_equilibrium(s, launch: LaunchDiagram | None = None, tol: float = 1e-9) -> Equilibrium:
    """The static equilibrium of stability scenario ``s`` (see `stability_scenario`)."""
    from scipy.optimize import brentq

    ld = launch if launch is not None else make_launch_diagram(s, record=False)
    if ld.hinge is None:
        raise DrakeLaunchError("a stability study needs the ramp free on its hinge "
                               "(ramp.lock_angle_deg: null)")
    context = ld.create_context()
    theta0 = math.radians(s.initial.ramp_angle_deg)
    has_module = "module" in ld.bodies
    guess = np.zeros(0)
    if has_module:
        pc = ld.plant_context(context)
        X_RM = (ld.plant.EvalBodyPoseInWorld(pc, ld.bodies["ramp"]).inverse()
                @ ld.plant.EvalBodyPoseInWorld(pc, ld.bodies["module"]))
        guess = np.array([X_RM.translation()[0], X_RM.translation()[2], 0.0])

    def module_at(theta, m0):
        """(m, residual at [θ, m]): the module's (s, n, φ) in equilibrium on the ramp at θ
        from the guess m0, or (None, None) if not found."""
        if not has_module:
            return np.zeros(0), _residual(ld, context, np.r_[theta])
        sol = root(lambda m: _residual(ld, context, np.r_[theta, m])[1:], m0,
                   method="hybr", options=dict(xtol=1e-13, maxfev=200))
        r = _residual(ld, context, np.r_[theta, sol.x])
        if np.max(np.abs(r[1:])) < 1e-6:
            return sol.x, r
        return None, None

    def hinge(theta, m0):
        m, r = module_at(theta, m0)
        if m is None:
            return math.nan, None
        return r[0], m

    lo = math.radians(s.ramp.min_angle_deg - 3.0)
    hi = math.radians(s.ramp.max_angle_deg + 3.0)
    grid = np.linspace(lo, hi, int(round(math.degrees(hi - lo))) + 1)
    values = np.full(grid.size, math.nan)
    sols = [None] * grid.size
    # Two monotone sweeps outwards from the initial angle, each continuing the module's
    # rest from its neighbour (the module's rest changes smoothly with θ).
    start = int(np.argmin(np.abs(grid - theta0)))
    for sweep in (range(start, grid.size), range(start - 1, -1, -1)):
        # The downward sweep goes on from the start's solution (solved by the first).
        m_prev = guess if sweep.start == start or sols[start] is None else sols[start]
        for i in sweep:
            values[i], m = hinge(grid[i], m_prev)
            if m is not None:
                sols[i] = m
                m_prev = m
    roots = []
    for i in range(grid.size - 1):
        a, b = values[i], values[i + 1]
        if not (np.isfinite(a) and np.isfinite(b)):
            continue  # the module found no rest there
        if a == 0.0 or a * b < 0.0:
            m0 = sols[i]
            try:
                r = grid[i] if a == 0.0 else brentq(
                    lambda th, m0=m0: hinge(th, m0)[0], grid[i], grid[i + 1], xtol=1e-13)
            except ValueError:  # the module's rest jumped inside the bracket: no clean root
                continue
            roots.append((r, a > b, m0))  # stable when the acceleration falls through zero
    candidates = [(r, m0) for r, st, m0 in roots if st] or [(r, m0) for r, _, m0 in roots]
    if not candidates:
        finite = np.where(np.isfinite(values), np.abs(values), np.inf)
        i = int(np.argmin(finite))
        theta, m0 = grid[i], sols[i] if sols[i] is not None else guess
    else:
        theta, m0 = min(candidates, key=lambda c: abs(c[0] - theta0))
    m = module_at(theta, m0)[0] if has_module else np.zeros(0)
    if m is None:
        m = m0
    u = np.r_[theta, m]
    res = _residual(ld, context, u)
    err = float(np.max(np.abs(res)))
    module = tuple(u[1:]) if has_module else None
    eq = Equilibrium(ld, context, float(theta), module, err, bool(roots) and err < max(tol, 1e-7))
    eq.all_angles = [(float(r), bool(st)) for r, st, _ in roots]
    return eq
