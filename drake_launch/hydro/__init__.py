"""Panel hydrodynamics: exact clipping at the water surface, hydrostatic and Froude–Krylov
pressure (paper eq. 3), panel drag (eqs. 4–5), and (issue 3) added mass and slamming.

- `panels.py`: pure numpy clipping and exact integration of linear pressure over panels.
- `bodies.py`: `HydroBody`, what a force system needs to know about one hull.
- `wetted.py`: `WettedSurface`, the LeafSystem that clips every hull once per evaluation and
  shares the wetted panels with the force systems.
- `hydrostatics.py`: `Hydrostatics`, pressure forces on the wetted panels.
- `drag.py`: `PanelDrag`, friction and pressure drag on the wetted panels.
"""
