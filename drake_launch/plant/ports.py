"""Helpers shared by the force LeafSystems: reading Drake pose/velocity lists into numpy
and packing spatial forces into the plant's `applied_spatial_force` list type."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex


def cross3(a, b) -> np.ndarray:
    """a × b of two 3-vectors: for the per-evaluation hot path, where np.cross's generic
    axis handling costs ~30 µs a call."""
    a0, a1, a2 = a[0], a[1], a[2]
    b0, b1, b2 = b[0], b[1], b[2]
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def declare_pose_inputs(system, with_velocities: bool = True):
    """Declare the `body_poses` (and `body_spatial_velocities`) abstract input ports, with
    the same types as the plant's outputs of those names."""
    poses = system.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
    vels = None
    if with_velocities:
        vels = system.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()])
        )
    return poses, vels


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
        for i in map(int, body_indices):
            F = ExternallyAppliedSpatialForce()
            F.body_index = BodyIndex(int(i))
            F.p_BoBq_B = np.zeros(3)
            F.F_Bq_W = SpatialForce(np.zeros(6))
            self._forces[i] = F

    def make(self, wrenches) -> list:
        """List for the output port from [(body_index, f_W, m_Bo_W)] (callers leave out
        the bodies with no force)."""
        out = []
        for i, f, m in wrenches:
            F = self._forces[i]
            F.F_Bq_W = SpatialForce(np.asarray(m, float), np.asarray(f, float))
            out.append(F)
        return out
