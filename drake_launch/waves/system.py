"""The `Waves` LeafSystem: publishes the wave field at the context time."""

from __future__ import annotations

import dataclasses

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_launch.waves.field import WaveField, WaveSnapshot


@dataclasses.dataclass(frozen=True)
class WavesSpec:
    """The sea of a scenario (`waves.sea.wave_field_for`)."""

    field: WaveField


class Waves(LeafSystem):
    """Source of the sea surface and water kinematics (an effect: `forces/effect.py`).

    Output ports:
        wave_field: ``WaveSnapshot`` (the :class:`WaveField` with the context time), which
            the force systems evaluate at their own points (elevation, water velocity,
            dynamic pressure), vectorised over points × components. Depends on time only (on
            nothing in still water).
    """

    NAME = "waves"
    UPSTREAM = ()

    def __init__(self, field: WaveField):
        super().__init__()
        self.field = field
        self.records = ()
        # Still water does not change with time: declaring no time dependence keeps the
        # force systems' caches valid when the Simulator only touches the time.
        self.DeclareAbstractOutputPort(
            "wave_field",
            lambda: AbstractValue.Make(WaveSnapshot(field, 0.0)),
            self._calc,
            prerequisites_of_calc={self.nothing_ticket() if field.is_still
                                   else self.time_ticket()},
        )

    def _calc(self, context, output):
        output.set_value(WaveSnapshot(self.field, context.get_time()))

    @staticmethod
    def from_scenario(s, model) -> WavesSpec:
        """Always present (still water is a sea too). The field is built once per Diagram
        build (`PlantModel.wave_field`): a prescribed ship moves in the same sea."""
        return WavesSpec(model.wave_field)

    @staticmethod
    def AddToBuilder(builder, plant, spec: WavesSpec) -> Waves:
        return builder.AddNamedSystem(Waves.NAME, Waves(spec.field))
