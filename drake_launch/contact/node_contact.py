"""`NodeContact`: the LeafSystem of every node/patch contact pair (paper eqs. 6–9)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from drake_launch.hydro.panels import cross
from drake_launch.contact.nodes import ContactLaw, ContactPair, pair_forces
from drake_launch.plant.ports import (
    declare_pose_inputs,
    declare_spatial_force_output,
    make_force,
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
        contact_summary: vector with the entries of ``SUMMARY_FIELDS``.
    """

    def __init__(self, pairs: list[ContactPair], law: ContactLaw, module_index: int,
                 ramp_index: int, ship_index: int):
        super().__init__()
        self.pairs = list(pairs)
        self.law = law
        self.module_index = module_index
        self.ramp_index = ramp_index
        self.ship_index = ship_index
        self._poses, self._vels = declare_pose_inputs(self)
        self.body_indices = sorted(
            {p.nodes.body_index for p in pairs} | {p.patch.body_index for p in pairs}
        )
        prereq = {self.input_port_ticket(self._poses.get_index()),
                  self.input_port_ticket(self._vels.get_index())}
        self._cache = self.DeclareCacheEntry(
            "contact", ValueProducer(lambda: AbstractValue.Make(()), self._calc_cache),
            prerequisites_of_calc=prereq,
        )
        declare_spatial_force_output(self, self._calc_forces, [self._cache.ticket()])
        self.DeclareVectorOutputPort(
            "contact_summary", BasicVector(len(SUMMARY_FIELDS)), self._calc_summary,
            prerequisites_of_calc={self._cache.ticket()},
        )

    def evaluate(self, poses, vels):
        """(forces {body_index: (f_W, m_Bo_W)}, per-pair results, summary vector)."""
        kin = {}
        for i in self.body_indices:
            R, p = pose_arrays(poses[i])
            w, v = velocity_arrays(vels[i])
            kin[i] = (R, p, w, v)
        total = {i: [np.zeros(3), np.zeros(3)] for i in self.body_indices}
        results = []
        s = np.zeros(len(SUMMARY_FIELDS))
        for pair in self.pairs:
            a, b = pair.nodes.body_index, pair.patch.body_index
            r = pair_forces(pair, self.law, *kin[a], *kin[b])
            results.append(r)
            if not r.active.any():
                continue
            f = r.f_W[r.active]
            pts = r.p_WN[r.active]
            fsum = f.sum(axis=0)
            total[a][0] += fsum
            total[a][1] += cross(pts - kin[a][1], f).sum(axis=0)
            total[b][0] -= fsum
            total[b][1] -= cross(pts - kin[b][1], f).sum(axis=0)
            nsum = r.normal.sum()
            nact = float(r.active.sum())
            if self.ramp_index in (a, b):
                s[3] += nsum
                s[5] += nact
            if self.ship_index in (a, b):
                s[4] += nsum
                s[6] += nact
            s[7] = max(s[7], r.normal.max())
            s[8] = max(s[8], r.penetration.max())
        s[0:3] = total[self.module_index][0] if self.module_index in total else 0.0
        return total, results, s

    def _calc_cache(self, context, value):
        value.set_value(self.evaluate(self._poses.Eval(context), self._vels.Eval(context)))

    def _calc_forces(self, context, output):
        total, _, _ = self._cache.Eval(context)
        output.set_value([make_force(i, fm[0], fm[1]) for i, fm in total.items()])

    def _calc_summary(self, context, output):
        output.SetFromVector(self._cache.Eval(context)[2])

    @staticmethod
    def AddToBuilder(builder, plant, pairs, law, module_index, ramp_index, ship_index):
        sys = builder.AddNamedSystem(
            "node_contact", NodeContact(pairs, law, module_index, ramp_index, ship_index)
        )
        builder.Connect(plant.get_body_poses_output_port(), sys.GetInputPort("body_poses"))
        builder.Connect(plant.get_body_spatial_velocities_output_port(),
                        sys.GetInputPort("body_spatial_velocities"))
        return sys
