"""`Effect`: one physical effect as a plain object that the force host calls.

The host (`diagram/hull_forces.py`) reads the plant once per evaluation and hands every
effect the same `Evaluation` (poses, velocities, the sea, the earlier effects' results).
An effect is a small object made from a frozen spec (Drake's ForceElement shape):

- ``NAME``: its name in the Diagram's outputs (``<NAME>.<output>``) and records;
- ``UPSTREAM``: the effects whose results it reads (added before it, passed by keyword);
- ``from_scenario(s, model) -> spec | None``: whether it is present, with which parameters;
- ``build(spec, model, **upstream) -> Effect``: the object; ``calc(ev) -> result``: one
  evaluation; ``wrenches(result)``: its rows [m_Bo; f] (W) on ``body_indices`` (none for
  a stage such as the wetted surface);
- ``outputs`` (name → size) and ``output(name, result)``: vectors the host puts on ports
  (records read them); ``records``: which of them become timeseries columns;
- ``num_states``, ``derivatives(ev, result)``: continuous states of its own (a memory).
"""

from __future__ import annotations

import numpy as np


class Effect:
    """Base of the package's effects (module docstring). Subclasses set what they have."""

    NAME: str = ""
    UPSTREAM: tuple[str, ...] = ()
    #: BodyIndex (int) of each wrench row, in row order; empty for a stage.
    body_indices: tuple[int, ...] = ()
    #: Vector outputs besides ``wrenches``: name → size.
    outputs: dict = {}
    #: `forces.records.Record` tuple; a record's ``port`` names an output (or "wrenches").
    records: tuple = ()
    #: Continuous states of its own (stacked into the host's state in effect order).
    num_states: int = 0
    #: Whether ``calc`` reads the time beyond what the sea and the state carry.
    uses_time: bool = False

    def calc(self, ev):
        """One evaluation's result (for a force effect, its (nb, 6) wrench rows)."""
        raise NotImplementedError

    def wrenches(self, result) -> np.ndarray:
        """(nb, 6) rows [m_Bo; f] on ``body_indices`` (W), moment about each body origin."""
        return result

    def output(self, name: str, result) -> np.ndarray:
        """The vector of output ``name`` from a result."""
        raise KeyError(name)

    def derivatives(self, ev, result) -> np.ndarray:
        """(num_states,) time derivative of the effect's own states."""
        return np.zeros(0)

    @staticmethod
    def from_scenario(s, model):  # -> spec | None
        return None

    @classmethod
    def build(cls, spec, model, **upstream):  # -> Effect
        raise NotImplementedError
