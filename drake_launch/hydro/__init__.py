"""Hydrodynamics of the hulls: the wetted surface, panel pressure and drag, added mass and
slamming (paper eqs. 3–5, 10–19), and the BEM model beside the paper's.

Each hull's `hydrodynamic_model`: `paper` (strip theory, eq. 18) or `bem` (the default).

- `bodies.py` (`HydroBody`), `wetted.py` (`WettedSurface`, the clipping shared per
  evaluation), `hydrostatics.py` (eq. 3), `drag.py` (eqs. 4–5);
- `strip_theory.py`, `reference.py` (eq. 18's reference states), `added_mass.py`
  (`AddedMass`, the acceleration solve), `slamming.py` (eqs. 14–19);
- `linear_damping.py`, `assembly.py` (`HullModels`: which hull uses which model);
- `bem/` (coefficients and the memory fit), `radiation.py`, `diffraction.py`.

Vectors in W unless named otherwise; added masses in body axes about Bcm.
Theory: docs/hydro.md.
"""
