"""`LaunchRecorder`: samples the plant and the force diagnostics at a fixed rate."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialAcceleration
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem


class LaunchRecorder(LeafSystem):
    """Records, every 1/rate seconds (t = 0 included), the plant state, the body spatial
    accelerations and the diagnostic vectors of the force systems.

    Input ports:
        state: the plant's [q; v].
        body_spatial_accelerations: the plant's A_WB (this evaluates the forces once more
            at each sample).
        one vector port per diagnostic named in ``diagnostics`` (name → size).
    """

    def __init__(self, state_size: int, rate: float, diagnostics: dict[str, int]):
        super().__init__()
        self._state = self.DeclareVectorInputPort("state", BasicVector(state_size))
        self._acc = self.DeclareAbstractInputPort(
            "body_spatial_accelerations", AbstractValue.Make([SpatialAcceleration()])
        )
        self._diag = {n: self.DeclareVectorInputPort(n, BasicVector(k))
                      for n, k in diagnostics.items()}
        self.DeclarePeriodicPublishEvent(1.0 / rate, 0.0, self._record)
        self.DeclareInitializationPublishEvent(self._record)
        self.clear()

    def clear(self):
        self.t, self.x, self.acc = [], [], []
        self.diag = {n: [] for n in self._diag}

    def _record(self, context):
        t = context.get_time()
        if self.t and t <= self.t[-1]:
            return EventStatus.DidNothing()
        self.t.append(t)
        self.x.append(np.array(self._state.Eval(context)))
        acc = self._acc.Eval(context)
        self.acc.append(np.array([np.concatenate([a.rotational(), a.translational()])
                                  for a in acc]))
        for n, port in self._diag.items():
            self.diag[n].append(np.array(port.Eval(context)))
        return EventStatus.Succeeded()
