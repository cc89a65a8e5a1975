"""Occupant criteria at seat points: what the people inside the module feel.

From the module's sampled rigid-body motion to the free-fall lifeboat occupant criteria of
MSC/Circ.616 (1993), annex section 6 (the SRSS and the dynamic response criteria):

- `kinematics.py`: a_P = a_G + α × r + ω × (ω × r) and the specific force at seat points,
  in the seat axes (x out of the chest, y left, z up the spine);
- `filters.py`: the low-pass (Butterworth, 20 Hz after Circ.616 5.4.1), resampling;
- `criteria.py`: the combined acceleration ratio and the dynamic response per axis;
- `assess.py`: `OccupantCriteria`, `validate_occupants`, `evaluate_occupants`.

Pure functions of arrays: no Drake here.
Theory: docs/occupants.md.
"""

from drake_launch.occupants.assess import (
    CRITERIA,
    Governing,
    OccupantCriteria,
    OccupantResults,
    SeatCriteria,
    evaluate_occupants,
    seats_from_list,
    validate_occupants,
)
from drake_launch.occupants.criteria import (
    combined_acceleration_ratio,
    dynamic_response,
    response_ratio,
    spring_mass_discrete,
)
from drake_launch.occupants.filters import ButterworthLowPass, resample_uniform
from drake_launch.occupants.kinematics import seat_accelerations, seat_rotation, seat_specific_force

__all__ = [
    "CRITERIA", "ButterworthLowPass", "Governing", "OccupantCriteria", "OccupantResults",
    "SeatCriteria", "combined_acceleration_ratio", "dynamic_response", "evaluate_occupants",
    "resample_uniform", "response_ratio", "seat_accelerations", "seat_rotation",
    "seat_specific_force", "seats_from_list", "spring_mass_discrete", "validate_occupants",
]
