"""The effects of a launch, in the order the force host evaluates them (`forces/effect.py`).

The order matters twice: an effect comes after the effects whose results it reads (its
``UPSTREAM``), and the wrenches are summed per body in this order (so a reordering changes
the last bits of the forces). Adding an effect is one module with its ``from_scenario``,
``build``, ``calc`` and records, and one line here.
"""

from __future__ import annotations

from drake_launch.contact.node_contact import NodeContact
from drake_launch.contact.ramp_stop import RampStop
from drake_launch.contact.release_hook import ReleaseHook
from drake_launch.hydro.diffraction import Diffraction
from drake_launch.hydro.drag import PanelDrag
from drake_launch.hydro.hydrostatics import Hydrostatics
from drake_launch.hydro.linear_damping import ShipDamping
from drake_launch.hydro.radiation import Radiation
from drake_launch.hydro.slamming import Slamming
from drake_launch.hydro.wetted import WettedSurface
from drake_launch.wind.system import Wind

EFFECTS = (
    WettedSurface,  # every hull clipped at the surface, shared by the panel forces
    Hydrostatics,  # eq. 3 + Froude-Krylov pressure
    PanelDrag,  # eqs. 4-5
    NodeContact,  # eqs. 6-9
    RampStop,  # the 0/36 deg stops
    Slamming,  # eqs. 14-19
    Wind,  # on the module's dry faces
    Radiation,  # the memory of the radiated waves (bem hulls)
    Diffraction,  # the scattered waves' force (bem hulls, in waves)
    ReleaseHook,  # holds the module until release_time
    ShipDamping,  # the free ship's linear damping
)
