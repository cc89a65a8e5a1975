"""`NodeContact`: the LeafSystem of every node/patch contact pair (paper eqs. 6–9)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from drake_launch.contact.nodes import ContactLaw, ContactModel, ContactPair
from drake_launch.plant.ports import (
    declare_force_outputs,
    declare_pose_inputs,
    pose_arrays,
    velocity_arrays,
)

#: Entries of the `contact_summary` output port, in order.
SUMMARY_FIELDS = (
    "module_fx", "module_fy", "module_fz",  # net contact force on the module [N], W
    "ramp_normal_force",  # sum of N over the pairs that involve the ramp [N]
    "ship_normal_force",  # sum of N over the pairs that involve the ship [N]
    "ramp_active_nodes",  # number of nodes in contact with/on the ramp
    "ship_active_nodes",
    "max_node_force",  # largest single-node normal force [N]
    "max_penetration",  # largest Δs [m]
)


class NodeContact(LeafSystem):
    """Node contact between the module and the ramp and ship decks.

    Input ports:
        body_poses: the plant's X_WB.
        body_spatial_velocities: the plant's V_WB.

    Output ports:
        spatial_force: one ``ExternallyAppliedSpatialForce`` per body involved (at Bo,
            moment about Bo, in W); node-body and patch-body reactions are equal and
            opposite.
        wrenches: the same, [m_Bo; f] per body of ``body_indices`` in turn (W).
        contact_summary: vector with the entries of ``SUMMARY_FIELDS``.
    """

    def __init__(self, pairs: list[ContactPair], law: ContactLaw, module_index: int,
                 ramp_index: int, ship_index: int):
        super().__init__()
        self.model = ContactModel(pairs, law)
        self.pairs = self.model.pairs
        self.law = law
        self.module_index = module_index
        self.ramp_index = ramp_index
        self.ship_index = ship_index
        self.body_indices = self.model.body_indices
        self._poses, self._vels = declare_pose_inputs(self)
        prereq = [self.input_port_ticket(self._poses.get_index()),
                  self.input_port_ticket(self._vels.get_index())]
        # Both outputs read one cached evaluation of the kernel.
        self._cache = self.DeclareCacheEntry(
            "contact", ValueProducer(lambda: AbstractValue.Make(()), self._calc_cache),
            prerequisites_of_calc=set(prereq))
        declare_force_outputs(self, self.body_indices, self.calc_wrenches,
                              [self._cache.ticket()])
        self.DeclareVectorOutputPort(
            "contact_summary", BasicVector(len(SUMMARY_FIELDS)), self._calc_summary,
            prerequisites_of_calc={self._cache.ticket()},
        )
        nb = len(self.body_indices)
        self._R = np.zeros((nb, 3, 3))
        self._p = np.zeros((nb, 3))
        self._w = np.zeros((nb, 3))
        self._v = np.zeros((nb, 3))

    def evaluate(self, poses, vels):
        """Kernel results (`ContactModel.evaluate`) for the plant's poses and velocities."""
        pose_arrays(poses, self.body_indices, self._R, self._p)
        velocity_arrays(vels, self.body_indices, self._w, self._v)
        return self.model.evaluate(self._R, self._p, self._w, self._v)

    def summary(self, results) -> np.ndarray:
        """The `contact_summary` vector (SUMMARY_FIELDS) of kernel results."""
        _, active, pen, N, _, wrench = results
        s = np.zeros(len(SUMMARY_FIELDS))
        slot = {b: k for k, b in enumerate(self.body_indices)}
        if self.module_index in slot:
            s[0:3] = wrench[slot[self.module_index], 3:]
        for k, pair in enumerate(self.pairs):
            sel = self.model.node_pair == k
            bodies = (pair.nodes.body_index, pair.patch.body_index)
            if self.ramp_index in bodies:
                s[3] += N[sel].sum()
                s[5] += active[sel].sum()
            if self.ship_index in bodies:
                s[4] += N[sel].sum()
                s[6] += active[sel].sum()
        s[7] = N.max() if N.size else 0.0
        s[8] = pen.max() if pen.size else 0.0
        return s

    def _calc_cache(self, context, value):
        value.set_value(self.evaluate(self._poses.Eval(context), self._vels.Eval(context)))

    def calc_wrenches(self, context) -> np.ndarray:
        """(nb, 6) [m_Bo; f] on each body of ``body_indices``, in W."""
        return self._cache.Eval(context)[5]

    def _calc_summary(self, context, output):
        output.SetFromVector(self.summary(self._cache.Eval(context)))

    @staticmethod
    def AddToBuilder(builder, plant, pairs, law, module_index, ramp_index, ship_index):
        sys = builder.AddNamedSystem(
            "node_contact", NodeContact(pairs, law, module_index, ramp_index, ship_index)
        )
        builder.Connect(plant.get_body_poses_output_port(), sys.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        sys.GetInputPort("body_spatial_velocities"))
        return sys
