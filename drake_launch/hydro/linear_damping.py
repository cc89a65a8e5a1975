"""`LinearDamping`: a linear damper on one body's motion, per degree of freedom.

    f = −diag(c_surge, c_sway, c_heave) v_Bcm,   m_Bcm = −diag(c_roll, c_pitch, c_yaw) ω

in world-frame axes, about the body's centre of mass Bcm (applied there, so that a pure
rotation about Bcm gets no force). It stands for what the panel model leaves out (wave
radiation damping of a floating ship) and, in tests, brings a floating body to
rest without shifting where it rests: the damper vanishes at zero velocity.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import cross3


class LinearDamping(Effect):
    """Linear damping of one body about its centre of mass.

    Reads: the body's pose and velocity. Wrenches: the damping force and moment on the
    body, [m_Bo; f] in W.
    """

    NAME = "linear_damping"

    def __init__(self, body_index: int, p_BoBcm_B, translational, rotational):
        """Args:
            body_index: the body.
            p_BoBcm_B: its centre of mass in its frame [m].
            translational: (c_x, c_y, c_z) [N s/m] along x_W, y_W, z_W.
            rotational: (c_rx, c_ry, c_rz) [N m s/rad] about x_W, y_W, z_W.
        """
        self.body_index = int(body_index)
        self.body_indices = (self.body_index,)
        self.p_com = np.asarray(p_BoBcm_B, float)
        self.c_t = np.asarray(translational, float)
        self.c_r = np.asarray(rotational, float)

    def wrench(self, R_WB, w_WB, v_WBo) -> np.ndarray:
        """[m_Bo; f] of the damper on the body (W), for its pose and velocity."""
        r = np.asfortranarray(R_WB) @ self.p_com  # column-major, as Drake gives it
        v_cm = v_WBo + cross3(w_WB, r)
        f = -self.c_t * v_cm
        m = -self.c_r * w_WB + cross3(r, f)
        return np.concatenate([m, f])

    def calc(self, ev) -> np.ndarray:
        """(1, 6) [m_Bo; f] of the damper on the body, in W."""
        i = self.body_index
        return self.wrench(ev.R_WB[i], ev.w_WB[i], ev.v_WBo[i])[None, :]

    @classmethod
    def on_body(cls, body, translational, rotational) -> LinearDamping:
        """A damper on a plant body (its default centre of mass)."""
        return cls(int(body.index()), body.default_com(), translational, rotational)


@dataclasses.dataclass(frozen=True)
class ShipDampingSpec:
    """`ship.linear_damping`: (c_surge, c_sway, c_heave) [N s/m], (c_roll, c_pitch, c_yaw)
    [N m s/rad]."""

    translational: tuple[float, float, float]
    rotational: tuple[float, float, float]


class ShipDamping(LinearDamping):
    """The free-floating ship's linear damping (`ship.motion = free`): the wave radiation
    the panel model of the ship leaves out."""

    NAME = "ship_damping"
    UPSTREAM = ()

    @staticmethod
    def from_scenario(s, model) -> ShipDampingSpec | None:
        if s.ship.motion != "free":
            return None
        d = s.ship.linear_damping
        return ShipDampingSpec((d[0], d[1], d[2]), (d[3], d[4], d[5]))

    @classmethod
    def build(cls, spec: ShipDampingSpec, model) -> ShipDamping:
        return cls.on_body(model.bodies["ship"], spec.translational, spec.rotational)
