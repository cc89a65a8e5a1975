"""Operability sweeps: hundreds of launches over scenario keys, run on a Dask cluster.

A sweep file names a base scenario, fixed overrides and a grid or a seeded Monte Carlo set,
crossed with wave seeds; each launch runs in a Dask worker and becomes one Parquet row.

- `definition.py`: the sweep file's dataclasses, validation, expansion into `Launch`es,
  launch ids and the sweep hash.
- `table.py`: the row layout (`flatten`), part files, the assembled table, `read_results`.
- `worker.py`: `run_launch_task`, what a worker runs for one launch (never raises).
- `run.py`: `run_sweep`, the driver: local or remote Dask cluster, resume, progress bar.
- `plots.py`: operability map, exceedance curves over seeds, outcome against each
  parameter (PNG bytes), for `drake-launch sweep-plot`.
Theory: docs/sweeps.md.
"""

from drake_launch.sweep.definition import Launch, Sweep, load_sweep
from drake_launch.sweep.run import SweepReport, run_sweep
from drake_launch.sweep.table import read_results

__all__ = ["Launch", "Sweep", "SweepReport", "load_sweep", "read_results", "run_sweep"]
