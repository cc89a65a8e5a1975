"""Ramp stability: static equilibria of the ramp with its pontoon (alone or with the module
resting on it), linearisation of the Diagram about them, modal analysis, and stability maps
over hinge height × module position × pontoon volume.

- `equilibrium.py`: `stability_scenario`, `find_equilibrium`.
- `linearize.py`: `linearize` (Drake's `Linearize` when the Diagram supports AutoDiffXd,
  else central differences with the step chosen by an error estimate), `modes`.
- `study.py`: `ramp_stability` (one point, the `drake-launch stability` report).
- `maps.py`: `stability_map` (a Dask sweep), CSV and PNG maps.
"""
