"""`RampStop`: the ramp's angle limits as a one-sided spring-damper at the hinge.

A continuous MultibodyPlant ignores joint limits (Drake's multibody_plant.h), so the stop at
θ_max = 36° (and the horizontal stop at 0°) is a moment about the hinge axis:

    τ = −k (θ − θ_max) − c θ̇,  clipped to τ ≤ 0,   for θ > θ_max
    τ = +k (θ_min − θ) − c θ̇,  clipped to τ ≥ 0,   for θ < θ_min

(zero in between). The clipping means the stop pushes, never pulls: the damper is active
only while the stop is compressed. The moment acts on the ramp about +y_S (the hinge axis)
and its reaction on the ship.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_launch.forces.effect import Effect
from drake_launch.forces.records import Column, Record


@dataclasses.dataclass(frozen=True)
class RampStopSpec:
    """The stops' angles θ_min, θ_max [rad] and law (k [N m/rad], c [N m s/rad])."""

    lower: float
    upper: float
    stiffness: float
    damping: float


#: The timeseries column of the stops' moment.
STOP_MOMENT = Column("ramp_stop_moment", "N m", "moment of the 0/36 deg stop about the hinge "
                     "axis (+y_S, positive lowers the free end)", 0)


def stop_torque(theta, theta_dot, lower, upper, k, c):
    """Moment about the hinge axis [N m] of the one-sided stops (module docstring)."""
    if theta > upper:
        return min(0.0, -k * (theta - upper) - c * theta_dot)
    if theta < lower:
        return max(0.0, k * (lower - theta) - c * theta_dot)
    return 0.0


class RampStop(Effect):
    """One-sided spring-damper stops at the ramp hinge's angle limits.

    Reads: the plant's state (θ, θ̇) and the ship's pose (the hinge axis in W).
    Result: τ about the hinge axis [N m] (positive lowers the free end). Wrenches: the
    stop moment on the ramp and its reaction on the ship, [m; f] in W. Output
    ``stop_torque``: [τ].

    Records: ``ramp_stop_moment`` [N m] (`stop_torque`).
    """

    NAME = "ramp_stop"
    UPSTREAM = ()
    outputs = {"stop_torque": 1}

    def __init__(self, q_index, v_index, ramp_index, ship_index, lower, upper, k, c):
        """Args:
            q_index, v_index: the hinge's position and velocity entries in [q; v].
            ramp_index, ship_index: BodyIndex (int) of ramp and ship.
            lower, upper: θ_min, θ_max [rad]; k [N m/rad], c [N m s/rad]: stop law.
        """
        self.q_index, self.v_index = q_index, v_index
        self.ramp_index, self.ship_index = ramp_index, ship_index
        self.body_indices = (ramp_index, ship_index)
        self.lower, self.upper, self.k, self.c = lower, upper, k, c
        self.records = (Record("stop_torque", (STOP_MOMENT,)),)

    def calc(self, ev) -> float:
        x = ev.x
        return stop_torque(x[self.q_index], x[self.v_index], self.lower, self.upper,
                           self.k, self.c), ev.R_WB[self.ship_index][:, 1]

    def wrenches(self, result) -> np.ndarray:
        """Rows [m; f] on the ramp and on the ship (W): ±τ along the hinge axis y_S."""
        tau, axis_W = result
        W = np.zeros((2, 6))
        if tau != 0.0:
            W[0, :3] = tau * axis_W
            W[1, :3] = -W[0, :3]
        return W

    def output(self, name: str, result) -> np.ndarray:
        if name == "stop_torque":
            return np.array([result[0]])
        raise KeyError(name)

    @staticmethod
    def from_scenario(s, model) -> RampStopSpec | None:
        """Present while the ramp is free on its hinge."""
        if model.hinge is None:
            return None
        r = s.ramp
        return RampStopSpec(math.radians(r.min_angle_deg), math.radians(r.max_angle_deg),
                            r.stop_stiffness, r.stop_damping)

    @classmethod
    def build(cls, spec: RampStopSpec, model) -> RampStop:
        """A stop on the plant's revolute joint `ramp_hinge` between `ramp` and `ship`."""
        plant = model.plant
        hinge = plant.GetJointByName("ramp_hinge")
        return cls(hinge.position_start(), plant.num_positions() + hinge.velocity_start(),
                   int(hinge.child_body().index()), int(hinge.parent_body().index()),
                   spec.lower, spec.upper, spec.stiffness, spec.damping)
