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

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_launch.plant.ports import cross3, declare_force_outputs, declare_pose_inputs


class ReleaseHook(LeafSystem):
    """Tension-only hook on the module until the release time.

    Input ports:
        body_poses, body_spatial_velocities: from the plant.

    Output ports:
        spatial_force: the wire tension on the module and its reaction on the carrier.
        wrenches: the same as [m_Bo; f] rows, in W (`plant.ports.declare_force_outputs`).
    """

    def __init__(self, module_index, carrier_index, p_MH_M, p_CA_C, release_time, k, c):
        super().__init__()
        self.module_index, self.carrier_index = int(module_index), int(carrier_index)
        self.p_MH = np.asarray(p_MH_M, float)
        self.p_CA = np.asarray(p_CA_C, float)
        self.release_time = float(release_time)
        self.k, self.c = float(k), float(c)
        self._poses, self._vels = declare_pose_inputs(self)
        declare_force_outputs(
            self, [self.module_index, self.carrier_index], self.calc_wrenches,
            [self.time_ticket(), self.input_port_ticket(self._poses.get_index()),
             self.input_port_ticket(self._vels.get_index())])

    def tension(self, poses, vels):
        """(T [N], f_W on the module [N], hook point p_h, module origin p_Mo, carrier
        origin p_Co), points in W: the reaction −f acts on the carrier at p_h."""
        Xm, Xc = poses[self.module_index], poses[self.carrier_index]
        Vm, Vc = vels[self.module_index], vels[self.carrier_index]
        Rm, pm = Xm.rotation().matrix(), Xm.translation()
        Rc, pc = Xc.rotation().matrix(), Xc.translation()
        p_h = Rm @ self.p_MH + pm
        p_a = Rc @ self.p_CA + pc
        x_c = Rc[:, 0]
        v_h = Vm.translational() + cross3(Vm.rotational(), p_h - pm)
        v_a = Vc.translational() + cross3(Vc.rotational(), p_h - pc)
        delta = (p_h - p_a) @ x_c
        ddelta = (v_h - v_a) @ x_c
        T = max(0.0, self.k * delta + self.c * ddelta)
        return T, -T * x_c, p_h, pm, pc

    def calc_wrenches(self, context) -> np.ndarray:
        """Rows [m_Bo; f] on the module and on the carrier (W); zero once released."""
        W = np.zeros((2, 6))
        if context.get_time() >= self.release_time:
            return W
        T, f, p_h, pm, pc = self.tension(self._poses.Eval(context), self._vels.Eval(context))
        if T > 0.0:
            W[0, :3], W[0, 3:] = cross3(p_h - pm, f), f
            W[1, :3], W[1, 3:] = cross3(p_h - pc, -f), -f
        return W

    @staticmethod
    def AddToBuilder(builder, plant, module, carrier, p_MH_M, p_CA_C, release_time, k, c):
        sys = builder.AddNamedSystem("release_hook", ReleaseHook(
            module.index(), carrier.index(), p_MH_M, p_CA_C, release_time, k, c))
        builder.Connect(plant.get_body_poses_output_port(), sys.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        sys.GetInputPort("body_spatial_velocities"))
        return sys
