"""Ports for users' own force LeafSystems, and the force list type of the plant.

`declare_force_outputs` gives a system a `wrenches` vector ([m_Bo; f] per body, W) and a
`spatial_force` list from one calculation: such a system joins a launch's force host
(`make_launch_diagram(extra_forces=...)`), which sums its rows with the effects'.
`ForceList` reuses `ExternallyAppliedSpatialForce` objects for an output port.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector


def declare_force_outputs(system, body_indices, calc, prerequisites):
    """Declare a force system's `spatial_force` and `wrenches` outputs from one calculation.

    Args:
        system: the LeafSystem.
        body_indices: the bodies the system acts on (BodyIndex as int), in row order.
        calc: ``calc(context) -> (nb, 6)`` array, row k = [m_Bo; f] on body k, both in W,
            the moment about that body's origin Bo.
        prerequisites: tickets the calculation depends on.

    Ports:
        spatial_force: one ``ExternallyAppliedSpatialForce`` per body whose row is not
            exactly zero (applied at Bo, expressed in W).
        wrenches: the rows in turn (6 per body) as a vector.

    Returns the ``wrenches`` output port. The system's ``wrench_body_indices`` holds the
    row order.
    """
    body_indices = [int(i) for i in body_indices]
    nb = len(body_indices)
    forces = ForceList(body_indices)
    # The vector port is the cached calculation; the list port reads it (one Python
    # callback each, no separate cache entry). Its prerequisites are the calculation's:
    # an output port has no ticket of its own in pydrake.
    port = system.DeclareVectorOutputPort(
        "wrenches", BasicVector(6 * nb),
        lambda context, output: output.SetFromVector(
            np.asarray(calc(context), float).reshape(6 * nb)),
        prerequisites_of_calc=set(prerequisites))
    declare_spatial_force_output(
        system, lambda context, output: output.set_value(
            forces.from_rows(port.Eval(context).reshape(nb, 6))),
        prerequisites)
    system.wrench_body_indices = body_indices
    return port


def declare_spatial_force_output(system, calc, prerequisites, name: str = "spatial_force"):
    """Declare an output port carrying a list of ExternallyAppliedSpatialForce."""
    return system.DeclareAbstractOutputPort(
        name,
        lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
        calc,
        prerequisites_of_calc=set(prerequisites),
    )


class ForceList:
    """Reusable ExternallyAppliedSpatialForce objects, one per body, for an output port.

    Building a new force object costs a few microseconds through pybind; a force system
    evaluated thousands of times per simulated second reuses its objects and leaves out the
    bodies whose wrench is exactly zero (a dry hull, a node set out of contact).
    """

    def __init__(self, body_indices):
        self._forces = {}
        self._order = [int(i) for i in body_indices]
        for i in self._order:
            F = ExternallyAppliedSpatialForce()
            F.body_index = BodyIndex(int(i))
            F.p_BoBq_B = np.zeros(3)
            F.F_Bq_W = SpatialForce(np.zeros(6))
            self._forces[i] = F

    def from_rows(self, W) -> list:
        """List for the output port from rows [m_Bo; f] (W) in the order the bodies were
        given, leaving out the rows that are exactly zero."""
        out = []
        for i, row, nonzero in zip(self._order, W, W.any(axis=1).tolist(), strict=True):
            if nonzero:
                F = self._forces[i]
                F.F_Bq_W = SpatialForce(row)
                out.append(F)
        return out

    def make(self, wrenches) -> list:
        """List for the output port from [(body_index, f_W, m_Bo_W)] (callers leave out
        the bodies with no force)."""
        out = []
        for i, f, m in wrenches:
            F = self._forces[i]
            F.F_Bq_W = SpatialForce(np.asarray(m, float), np.asarray(f, float))
            out.append(F)
        return out
