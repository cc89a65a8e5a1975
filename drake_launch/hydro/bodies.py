"""What the panel force systems know about one hull."""

from __future__ import annotations

import dataclasses

from drake_launch.geometry.hull import HullMesh


@dataclasses.dataclass(frozen=True)
class HydroBody:
    """One hull attached to one plant body.

    Attributes:
        name: label used in outputs ("module", "pontoon", "ramp_structure", ...).
        body_index: the plant's BodyIndex (as int) of the body the hull is fixed to.
        hull: closed hull, in the body frame B of that body.
        displacement_fraction: fraction of the enclosed volume that displaces water
            (1 for an air-tight hull; the steel fraction for a flooded frame structure).
        C_F: friction drag coefficient of eq. (4) [-].
        C_P: pressure drag coefficient of eq. (4) [-].
    """

    name: str
    body_index: int
    hull: HullMesh
    displacement_fraction: float = 1.0
    C_F: float = 0.0
    C_P: float = 0.0
