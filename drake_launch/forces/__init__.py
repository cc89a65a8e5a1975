"""The base of every effect: the `Effect` shape, compiled vector helpers, the per-body sum
of wrench rows, declared records, and ports for users' own force systems.

- `effect.py`: `Effect`, what the force host asks of each physical effect.
- `kernels.py`: compiled cross product, point velocity and wrench accumulation, inlined
  into the panel, drag, contact, wind, slamming and added-mass kernels.
- `wrench_sum.py`: `sum_rows`, wrench rows summed per body in row order.
- `records.py`: `Record` / `Column`, what an effect writes into the timeseries and summary.
- `ports.py`: `declare_force_outputs` and `ForceList` for users' own LeafSystems.

Nothing here knows any physics; the effects (`hydro/`, `contact/`, `wind/`, ...) build on it.
"""
