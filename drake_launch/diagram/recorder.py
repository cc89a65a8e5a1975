"""`LaunchRecorder`: records the plant and every system's declared records
(`forces.records.Record`) at every integrator step.

It records what a Hermite interpolation needs, the state and its time derivative at every
step end, and every record there; the uniform output samples are made afterwards
(`results.py`), so the output rate never shortens the integrator's steps. It records
without an evaluation of its own: the Simulator's monitor announces the step end
(`expect`), and the recorder's one constant continuous state (derivative 0) has its
derivative asked for in the next evaluation of the Diagram at that time and state, where
records and accelerations are cache reads (`DoCalcTimeDerivatives` → `_append`).
`finish` and `record` evaluate fully where no step does. q̇ = N(q) v is the plant's map.
Theory: docs/recorder.md.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialAcceleration
from pydrake.systems.framework import BasicVector, LeafSystem


class _StepEnd(NamedTuple):
    """A step end waiting to be recorded: its time, the plant's [q; v] (what the next
    evaluation is matched by) and the Diagram's whole continuous state (to evaluate it
    afresh if no evaluation comes)."""

    t: float
    x_plant: np.ndarray
    x_continuous: np.ndarray


class LaunchRecorder(LeafSystem):
    """Step records of the plant state, body spatial accelerations and diagnostics.

    Input ports:
        state: the plant's [q; v].
        generalized_acceleration: the plant's v̇.
        body_spatial_accelerations: the plant's A_WB.
        one vector port per diagnostic named in ``diagnostics`` (name → size): for a
            system's record, ``<system>.<port>``.

    Continuous state: one constant (derivative 0), the hook by which Drake calls the
    recorder in every evaluation of the Diagram (module docstring).

    ``records``: (key, system name, Record) of every recorded record, in Diagram order.
    """

    NAME = "recorder"

    def __init__(self, plant, diagnostics: dict[str, int], records=()):
        super().__init__()
        state_size = plant.num_multibody_states()
        self._plant = plant
        self._plant_context = plant.CreateDefaultContext()
        self._nq = plant.num_positions()
        self._state = self.DeclareVectorInputPort("state", BasicVector(state_size))
        self._vdot = self.DeclareVectorInputPort("generalized_acceleration",
                                                 BasicVector(plant.num_velocities()))
        self._acc = self.DeclareAbstractInputPort(
            "body_spatial_accelerations", AbstractValue.Make([SpatialAcceleration()])
        )
        self._diag = {n: self.DeclareVectorInputPort(n, BasicVector(k))
                      for n, k in diagnostics.items()}
        self.DeclareContinuousState(1)
        self.records = tuple(records)
        self.clear()

    def clear(self):
        self.t, self.x, self.xdot, self.acc = [], [], [], []
        self.diag = {n: [] for n in self._diag}
        # The step end to record at its next evaluation (a `_StepEnd`); a scratch Diagram
        # context for a step end never evaluated.
        self._expected = None
        self._scratch = None

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetAtIndex(0, 0.0)
        expected = self._expected
        if expected is not None and context.get_time() == expected.t:
            x = self._state.Eval(context)
            if np.array_equal(x, expected.x_plant):
                self._expected = None
                self._append(context, x)

    def expect(self, root_context):
        """Record the step end at ``root_context`` (its time and state) when the Diagram
        is next evaluated there: the next step's first stage (module docstring). A step
        end still waiting, which an integrator that does not start its steps with that
        evaluation leaves (Drake's velocity-implicit Euler), is recorded first by a full
        evaluation at its saved time and state (`_record_pending`)."""
        if self._expected is not None:
            self._record_pending(root_context)
        context = self.GetMyContextFromRoot(root_context)
        self._expected = _StepEnd(context.get_time(), np.array(self._state.Eval(context)),
                                  root_context.get_continuous_state_vector().CopyToVector())

    def _record_pending(self, root_context):
        """Record the waiting step end by a full evaluation of a scratch copy of the
        Diagram's context set to the step end's time and continuous state (the discrete
        and abstract states, unchanged within a step, are taken from ``root_context``)."""
        pending, self._expected = self._expected, None
        if self._scratch is None:
            self._scratch = root_context.Clone()
        scratch = self._scratch
        scratch.SetTimeStateAndParametersFrom(root_context)
        scratch.SetTime(pending.t)
        scratch.SetContinuousState(pending.x_continuous)
        self.record(scratch)

    def finish(self, root_context):
        """Record the step end still waiting (the last of a simulation) by a full
        evaluation at ``root_context``, which holds it."""
        if self._expected is not None:
            self._expected = None
            self.record(root_context)

    def record(self, root_context):
        """Append the values at the context's time now (a full evaluation if nothing is
        cached)."""
        context = self.GetMyContextFromRoot(root_context)
        self._append(context, self._state.Eval(context))

    def _append(self, context, x):
        """Append the values at the context's time (a repeated time replaces the last)."""
        t = context.get_time()
        if self.t and t <= self.t[-1]:
            self.t.pop()
            self.x.pop()
            self.xdot.pop()
            self.acc.pop()
            for v in self.diag.values():
                v.pop()
        x = np.array(x)
        self.t.append(t)
        self.x.append(x)
        acc = self._acc.Eval(context)
        self.acc.append(np.array([a.get_coeffs() for a in acc]))
        # ẋ of the plant: q̇ = N(q) v by the plant's own map, v̇ its forward dynamics.
        pc = self._plant_context
        self._plant.SetPositionsAndVelocities(pc, x)
        qdot = self._plant.MapVelocityToQDot(pc, x[self._nq:])
        self.xdot.append(np.concatenate([qdot, self._vdot.Eval(context)]))
        for n, port in self._diag.items():
            self.diag[n].append(np.array(port.Eval(context)))

    @staticmethod
    def AddToBuilder(builder, plant, host) -> LaunchRecorder:
        """Add the recorder and connect the plant and every record of the force host
        ``host`` (`diagram.hull_forces.HullForces.record_ports`)."""
        ports, records = {}, []
        for key, name, rec in host.record_ports():
            ports[key] = host.GetOutputPort(key)
            records.append((key, name, rec))
        recorder = builder.AddNamedSystem(LaunchRecorder.NAME, LaunchRecorder(
            plant, {k: p.size() for k, p in ports.items()}, records))
        builder.Connect(plant.get_state_output_port(), recorder.GetInputPort("state"))
        builder.Connect(plant.get_generalized_acceleration_output_port(),
                        recorder.GetInputPort("generalized_acceleration"))
        builder.Connect(plant.get_body_spatial_accelerations_output_port(),
                        recorder.GetInputPort("body_spatial_accelerations"))
        for key, port in ports.items():
            builder.Connect(port, recorder.GetInputPort(key))
        return recorder
