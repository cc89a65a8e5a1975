"""`ReleaseHook`: the hook that holds the module on the ramp (or deck) until it is let go.

The paper's launch: the boats "are hooked in, one by one, and freely slide down the ramp".
Holding the module lets a rough-sea run start with a calm sea that grows over the waves'
start-up ramp, and release the module into the developed sea at `initial.module.release_time`.

The hook is a wire from the module's trailing end (keel, centre plane) to an anchor on the
carrying body (ramp or ship) at the point's initial position, pulling along the carrier's
x axis (up the ramp) only:

    T = max(0, k Δ + c Δ̇),   Δ = (p_hook − p_anchor) · x_C  (positive: pulled down-slope)

while t < release_time, and nothing after. k and c default to a 5 Hz, critically damped
hold of the module's mass. The node contact carries the module's weight as before.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import cross3
from drake_launch.model.layout import X_WS_at_rest, initial_module_pose

#: Natural frequency of the module held on its hook (critically damped) [Hz].
HOOK_HZ = 5.0


@dataclasses.dataclass(frozen=True)
class ReleaseHookSpec:
    """The hook: module and carrier bodies, hook point p_MH_M on the module, anchor p_CA_C
    on the carrier, release time [s], stiffness k [N/m] and damping c [N s/m]."""

    module_index: int
    carrier_index: int
    p_MH_M: np.ndarray
    p_CA_C: np.ndarray
    release_time: float
    stiffness: float
    damping: float


def hook_spec(s, model) -> ReleaseHookSpec:
    """The hook of scenario ``s``: from the module's trailing-end keel point to where it sits
    at t = 0 on its carrier (ramp or deck), k and c a 5 Hz critically damped hold of the
    module's mass, the wire pre-stretched by the along-slope weight so that the module
    starts at rest (friction is regularised to zero at rest)."""
    layout, mi = model.layout, s.initial.module
    carrier = "ramp" if mi.placement == "on_ramp" else "ship"
    p_MH = np.array([layout.module_x_range[0], 0.0, layout.module_bottom_z])
    # The anchor is fixed on the carrier: relative poses at rest are those at t = 0.
    X_WC = X_WS_at_rest(s)
    if mi.placement == "on_ramp":
        theta = s.ramp.lock_angle_deg if s.ramp.lock_angle_deg is not None \
            else s.initial.ramp_angle_deg
        X_WC = X_WC @ RigidTransform(RotationMatrix.MakeYRotation(math.radians(theta)),
                                     np.zeros(3))
    p_CA = X_WC.inverse().multiply(initial_module_pose(s, layout).multiply(p_MH))
    wn = 2 * math.pi * HOOK_HZ
    # Anchor up-slope by M g sin θ / k: the wire carries the along-slope weight at t = 0.
    R = X_WC.rotation().matrix()
    theta = math.atan2(-R[2, 0], R[0, 0])
    p_CA = p_CA - np.array([math.sin(theta) * s.environment.gravity / wn**2, 0.0, 0.0])
    return ReleaseHookSpec(model.index("module"), model.index(carrier), p_MH, p_CA,
                           mi.release_time, s.module.mass * wn * wn, 2 * s.module.mass * wn)


class HookTension(NamedTuple):
    """The hook at one instant (points in W)."""

    tension: float  # T [N]
    f_W: np.ndarray  # force on the module [N]; −f_W acts on the carrier at p_WH
    p_WH: np.ndarray  # hook point
    p_WMo: np.ndarray  # module origin
    p_WCo: np.ndarray  # carrier origin


class ReleaseHook(Effect):
    """Tension-only hook on the module until the release time (module docstring).

    Reads: the time, the module's and the carrier's poses and velocities. Wrenches: the
    wire tension on the module and its reaction on the carrier, [m_Bo; f] rows in W.
    """

    NAME = "release_hook"
    UPSTREAM = ()
    uses_time = True

    def __init__(self, module_index, carrier_index, p_MH_M, p_CA_C, release_time, k, c):
        self.module_index, self.carrier_index = int(module_index), int(carrier_index)
        self.body_indices = (self.module_index, self.carrier_index)
        self.p_MH = np.asarray(p_MH_M, float)
        self.p_CA = np.asarray(p_CA_C, float)
        self.release_time = float(release_time)
        self.k, self.c = float(k), float(c)

    def tension(self, ev) -> HookTension:
        """The wire's tension and force (`HookTension`) at the evaluation's poses and
        velocities."""
        m, c = self.module_index, self.carrier_index
        # Column-major, as Drake's RotationMatrix.matrix() gives them: numpy's product then
        # sums in the same order as it always did (the last bits of the force).
        Rm, pm = np.asfortranarray(ev.R_WB[m]), ev.p_WBo[m]
        Rc, pc = np.asfortranarray(ev.R_WB[c]), ev.p_WBo[c]
        p_h = Rm @ self.p_MH + pm
        p_a = Rc @ self.p_CA + pc
        x_c = Rc[:, 0]
        v_h = ev.v_WBo[m] + cross3(ev.w_WB[m], p_h - pm)
        v_a = ev.v_WBo[c] + cross3(ev.w_WB[c], p_h - pc)
        delta = (p_h - p_a) @ x_c
        ddelta = (v_h - v_a) @ x_c
        T = max(0.0, self.k * delta + self.c * ddelta)
        return HookTension(T, -T * x_c, p_h, pm, pc)

    def calc(self, ev) -> np.ndarray:
        """Rows [m_Bo; f] on the module and on the carrier (W); zero once released."""
        W = np.zeros((2, 6))
        if ev.t >= self.release_time:
            return W
        T, f, p_h, pm, pc = self.tension(ev)
        if T > 0.0:
            W[0, :3], W[0, 3:] = cross3(p_h - pm, f), f
            W[1, :3], W[1, 3:] = cross3(p_h - pc, -f), -f
        return W

    @staticmethod
    def from_scenario(s, model) -> ReleaseHookSpec | None:
        """Present when a module resting on the ramp or deck is released after t = 0."""
        mi = s.initial.module
        if not (model.has("module") and mi.release_time > 0.0 and mi.placement != "pose"):
            return None
        return hook_spec(s, model)

    @classmethod
    def build(cls, spec: ReleaseHookSpec, model) -> ReleaseHook:
        return cls(spec.module_index, spec.carrier_index, spec.p_MH_M, spec.p_CA_C,
                   spec.release_time, spec.stiffness, spec.damping)
