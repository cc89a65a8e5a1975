"""The BEM model's coefficients and radiation memory: linear potential flow from Capytaine
about each hull's reference floating state, and the state-space fit of its memory.

- `request.py`: `BemRequest` and the scenario's requests; `mesh.py`: the refined hull and
  the waterplane lid; `solve.py`: the Capytaine solve (the ``bem`` extra);
- `store.py`: the NetCDF files, shipped and cached, named by the request's key;
- `coefficients.py`: `BemCoefficients` (body axes, Drake order, about the centre of mass),
  the port–starboard symmetrising, one dof's natural frequency;
- `rational.py`, `passivity.py`: vector fitting, the passivity check and its correction;
- `memory.py`: the retardation kernel and `RadiationFit`, `fit_radiation`, `cached_fit`.

Which hull uses them is `hydro.assembly`'s; the effects are `hydro.radiation` and
`hydro.diffraction`.
Theory: docs/bem.md, docs/radiation.md.
"""
