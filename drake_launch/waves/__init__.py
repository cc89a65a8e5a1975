"""Linear waves: the sea as a sum of regular components (paper eqs. 20–30).

`field.py` holds the vectorised Airy kinematics (elevation, velocity, dynamic pressure at
any set of points), `system.py` the Drake LeafSystem that hands the field, bound to the
context time, to the force systems through its `wave_field` output port.
"""

from drake_launch.waves.field import WaveField, WaveSnapshot
from drake_launch.waves.system import Waves

__all__ = ["WaveField", "WaveSnapshot", "Waves"]
