"""`NodeContact`: the effect of every node/patch contact pair (paper eqs. 6–9).

The pairs of a launch (`contact_pairs`): the module's bearing nodes on the ramp deck and on
the ship's deck, and the ramp's end edge and the deck's edge at the hinge against the
module's bottom face (so that a module tipping over an edge bears on it).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from pydrake.math import RotationMatrix

from drake_launch.contact.nodes import (
    ContactLaw,
    ContactModel,
    ContactPair,
    ContactResult,
    NodeSet,
    Patch,
)
from drake_launch.forces.effect import Effect
from drake_launch.forces.records import Column, Record, SummaryInput, peak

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
_F = {name: i for i, name in enumerate(SUMMARY_FIELDS)}

#: Timeseries columns of the `contact_summary` record.
CONTACT_COLUMNS = (
    Column("contact_force_x", "N", "net contact force on the module, W (x)", _F["module_fx"]),
    Column("contact_force_y", "N", "net contact force on the module, W (y)", _F["module_fy"]),
    Column("contact_force_z", "N", "net contact force on the module, W (z)", _F["module_fz"]),
    Column("contact_force", "N", "magnitude of the net contact force on the module",
           derive=lambda V: np.linalg.norm(V[:, :3], axis=1)),
    Column("ramp_contact_normal_force", "N", "sum of node normal forces against the ramp",
           _F["ramp_normal_force"]),
    Column("ship_contact_normal_force", "N", "sum of node normal forces against the deck",
           _F["ship_normal_force"]),
    Column("ramp_contact_nodes", "", "number of nodes in contact with the ramp",
           _F["ramp_active_nodes"]),
)


def contact_summary(x: SummaryInput) -> dict:
    """When the module's last contact with the ramp ends (None, with
    ``module_still_on_ramp_at_end``, if it has not), and the peak contact force from the
    release on."""
    on_ramp = x.columns["ramp_contact_normal_force"] > 0.0
    idx = np.flatnonzero(on_ramp)
    if idx.size == 0:
        end, still = None, False
    elif idx[-1] == x.t.size - 1:
        end, still = None, True
    else:
        end, still = float(x.t[idx[-1] + 1]), False
    value, when = peak(x.t[x.window], x.columns["contact_force"][x.window])
    return {"last_ramp_contact_end_time": end, "module_still_on_ramp_at_end": still,
            "peak_contact_force": {"value_N": value, "time": when}}


@dataclasses.dataclass(frozen=True)
class NodeContactSpec:
    """The contact law (eqs. 6-9) and the node/patch pairs."""

    law: ContactLaw
    pairs: tuple[ContactPair, ...]
    module_index: int
    ramp_index: int
    ship_index: int


def contact_pairs(layout, s, module_i: int, ramp_i: int, ship_i: int):
    """The four node/patch pairs: module nodes on ramp and ship decks; ramp end edge and
    ship deck edge (at the hinge) against the module's bottom face."""
    c, r, sh = s.contact, s.ramp, s.ship
    I3 = np.eye(3)
    ramp_deck = Patch("ramp_deck", ramp_i, I3, np.zeros(3), (0.0, r.length),
                      (-r.breadth / 2, r.breadth / 2), c.depth_limit)
    ship_deck = Patch("ship_deck", ship_i, I3, np.zeros(3), (-sh.stern_length, 0.0),
                      (-sh.beam / 2, sh.beam / 2), c.depth_limit)
    # Module bottom face: z_P = -z_M (outward), so P = M rotated by pi about x_M.
    module_bottom = Patch("module_bottom", module_i,
                          RotationMatrix.MakeXRotation(math.pi).matrix(),
                          np.array([0.0, 0.0, layout.module_bottom_z]), layout.module_x_range,
                          (-layout.module_y_half, layout.module_y_half), c.depth_limit)
    nodes = NodeSet("module_bottom_nodes", module_i, layout.module_bottom_nodes_M)
    ramp_edge = NodeSet("ramp_end_edge", ramp_i, layout.ramp_edge_nodes_R)
    deck_edge = NodeSet("deck_edge", ship_i, layout.deck_edge_nodes_S)
    return [
        ContactPair(nodes, ramp_deck),
        ContactPair(nodes, ship_deck),
        ContactPair(ramp_edge, module_bottom),
        ContactPair(deck_edge, module_bottom),
    ]


class NodeContact(Effect):
    """Node contact between the module and the ramp and ship decks.

    Reads: the bodies' poses and velocities. Result: the kernel's `ContactResult`.
    Wrenches: [m_Bo; f] per body of ``body_indices`` (W); node-body and patch-body
    reactions are equal and opposite. Output ``contact_summary``: the entries of
    ``SUMMARY_FIELDS``.

    Records: the `CONTACT_COLUMNS` of `contact_summary`; summary: the end of the last ramp
    contact and the peak contact force (`contact_summary`).
    """

    NAME = "node_contact"
    UPSTREAM = ()

    def __init__(self, pairs: list[ContactPair], law: ContactLaw, module_index: int,
                 ramp_index: int, ship_index: int):
        self.model = ContactModel(pairs, law)
        self.pairs = self.model.pairs
        self.law = law
        self.module_index = module_index
        self.ramp_index = ramp_index
        self.ship_index = ship_index
        self.body_indices = tuple(self.model.body_indices)
        self._bodies = np.array(self.body_indices, np.int64)
        self.outputs = {"contact_summary": len(SUMMARY_FIELDS)}
        self.records = (Record("contact_summary", CONTACT_COLUMNS, summary=contact_summary),)
        # What `summary` adds up: the node masks of the pairs that involve the ramp (the
        # ship).
        slot = {b: k for k, b in enumerate(self.body_indices)}
        self._module_slot = slot.get(self.module_index)
        masks = [(self.model.node_pair == k, (p.nodes.body_index, p.patch.body_index))
                 for k, p in enumerate(self.pairs)]
        self._ramp_pairs = [m for m, bodies in masks if self.ramp_index in bodies]
        self._ship_pairs = [m for m, bodies in masks if self.ship_index in bodies]

    def evaluate(self, R, p, w, v) -> ContactResult:
        """Kernel results (`ContactModel.evaluate`) for the poses R_WB, p_WBo and velocities
        ω_WB, v_WBo (nb, 3) of the bodies of ``body_indices``."""
        return self.model.evaluate(R, p, w, v)

    def summary(self, results) -> np.ndarray:
        """The `contact_summary` vector (SUMMARY_FIELDS) of kernel results."""
        active, pen, N, wrench = (results.active, results.penetration,
                                  results.normal_force, results.wrench)
        s = np.zeros(len(SUMMARY_FIELDS))
        if self._module_slot is not None:
            s[0:3] = wrench[self._module_slot, 3:]
        # Per pair in turn, as a pair's sum (masks made once, `__init__`).
        for sel in self._ramp_pairs:
            s[3] += N[sel].sum()
            s[5] += active[sel].sum()
        for sel in self._ship_pairs:
            s[4] += N[sel].sum()
            s[6] += active[sel].sum()
        s[7] = N.max() if N.size else 0.0
        s[8] = pen.max() if pen.size else 0.0
        return s

    def calc(self, ev) -> ContactResult:
        return self.evaluate(*ev.pose(self._bodies), *ev.velocity(self._bodies))

    def wrenches(self, result: ContactResult) -> np.ndarray:
        """(nb, 6) [m_Bo; f] on each body of ``body_indices``, in W."""
        return result.wrench

    def output(self, name: str, result: ContactResult) -> np.ndarray:
        if name == "contact_summary":
            return self.summary(result)
        raise KeyError(name)

    @staticmethod
    def from_scenario(s, model) -> NodeContactSpec | None:
        """Present with `effects.contact` and a module."""
        if not (s.effects.contact and model.has("module")):
            return None
        c = s.contact
        law = ContactLaw(c.stiffness, c.max_force, c.damping, c.friction,
                         c.regularisation_speed)
        ids = (model.index("module"), model.index("ramp"), model.index("ship"))
        return NodeContactSpec(law, tuple(contact_pairs(model.layout, s, *ids)), *ids)

    @classmethod
    def build(cls, spec: NodeContactSpec, model) -> NodeContact:
        return cls(list(spec.pairs), spec.law, spec.module_index, spec.ramp_index,
                   spec.ship_index)
