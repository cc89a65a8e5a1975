"""Hydrodynamics of the hulls: the wetted surface, panel pressure and drag, added mass and
slamming (paper eqs. 3–5, 10–19), and the BEM model beside the paper's (radiation memory,
diffraction).

Each hull (module, pontoon) has a `hydrodynamic_model`: `paper` (strip theory, the
added mass scaled with the wetted area, eq. 18, no radiation damping) or `bem` (the
default: Capytaine's A_inf as inertia, the Cummins radiation memory as states, BEM
diffraction in waves).

- `bodies.py`: `HydroBody` (one hull on one plant body) and `hydro_bodies`, the hull table
  of a scenario;
- `wetted.py`: `WettedSurface`, the system that clips every hull at the water surface once
  per evaluation and shares the wetted panels with the force systems;
- `hydrostatics.py`: `Hydrostatics`, hydrostatic and Froude–Krylov pressure (eq. 3);
- `drag.py`: `PanelDrag`, friction and pressure drag (eqs. 4–5);
- `strip_theory.py`: added mass from Lewis sections;
- `reference.py`: the hydrostatic reference states of eq. (18) and `AddedMassHull`;
- `added_mass.py`: `AddedMass`, the added mass as inertia through an exact acceleration
  solve (and the prescribed ship held on its path);
- `slamming.py`: `Slamming`, the force of the growth of the added mass (eqs. 14–19);
- `linear_damping.py`: `LinearDamping` / `ShipDamping`;
- `assembly.py`: `HullModels`, which hulls use which model in a build, with their BEM
  coefficients (port-starboard symmetrised), added mass and radiation fits;
- `bem/`: the BEM coefficients and the radiation memory: the request and mesh, the
  Capytaine solve at the hull's reference floating state (A(w), B(w), A_inf,
  diffraction), the NetCDF store and cache keyed by hull, draught, density and mesh (the
  default hulls' files ship in `models/bem/`; `drake-launch bem` computes a user's), the
  coefficients in the project's convention, and the passive state-space fit of the
  memory (vector fitting of K(w) = B(w) + i w (A(w) - A_inf));
- `radiation.py`: `Radiation`, the Cummins memory force of that fit, wetted with the hull;
- `diffraction.py`: `Diffraction`, the BEM diffraction force of each component in waves.

The panel clipping and integration kernels themselves are geometry
(`drake_launch.geometry.panels`).
"""
