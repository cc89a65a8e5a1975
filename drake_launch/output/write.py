"""Atomic writing of a run's outputs.

Each file is written to a temporary file in the target folder and moved into place with
`os.replace`, so a reader never sees a half-written file and a failed run leaves no
partial output behind.
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from drake_launch.scenario.load import dump_scenario


def atomic_write_bytes(path: Path, data: bytes) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def timeseries_csv(columns: dict) -> str:
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n], float) for n in names])
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    for row in data:
        w.writerow([f"{v:.9g}" for v in row])
    return buf.getvalue()


#: The columns of `LaunchResult.columns` that trajectory.npz keeps: what playback needs
#: besides the poses (the module's centre of mass and the forces drawn as arrows).
TRAJECTORY_COLUMNS = (
    "module_x", "module_y", "module_z",
    *(f"{q}_{ax}" for q in ("contact_force", "module_hydrostatic_force", "module_drag_force",
                            "module_slamming_force") for ax in "xyz"),
)
TRAJECTORY_FORMAT_VERSION = 1


def trajectory_npz(result) -> bytes:
    """trajectory.npz: the sampled motion, enough to replay a run without re-simulating it
    (`drake-launch play`; the scenario, hence the hulls and the waves, is in
    scenario_resolved.yaml).

    Arrays (compressed numpy .npz): ``format_version`` (scalar int), ``time`` (n,) [s],
    ``X_W_<body>`` (n, 4, 4) homogeneous pose X_WB of each body of ``result.poses``
    (ship, ramp, pontoon, module), and the TRAJECTORY_COLUMNS, (n,) each, as in
    timeseries.csv [m, N].
    """
    arrays = {"format_version": np.array(TRAJECTORY_FORMAT_VERSION),
              "time": np.asarray(result.columns["time"], float)}
    for name, X in result.poses.items():
        arrays[f"X_W_{name}"] = np.asarray(X, float)
    for name in TRAJECTORY_COLUMNS:
        if name in result.columns:
            arrays[name] = np.asarray(result.columns[name], float)
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def jsonable(x):
    """``x`` with numpy scalars turned into Python ones, for json.dumps."""
    if isinstance(x, dict):
        return {k: jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    return x


def write_outputs(result, out_dir, figures: bool | None = None) -> dict:
    """Write timeseries.csv, summary.json, scenario_resolved.yaml, trajectory.npz and
    (optionally) the figures into ``out_dir``. Returns name → path of what was written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = {}
    items = {
        "timeseries.csv": timeseries_csv(result.columns),
        "summary.json": json.dumps(jsonable(result.summary), indent=2) + "\n",
        "scenario_resolved.yaml": dump_scenario(result.scenario),
    }
    want_figs = result.scenario.output.figures if figures is None else figures
    binaries = {"trajectory.npz": trajectory_npz(result)}
    if want_figs:
        from drake_launch.output.figures import render_figures

        binaries.update(render_figures(result))
    # Everything is rendered in memory first; only then are files moved into place.
    for name, text in items.items():
        atomic_write_text(out / name, text)
        written[name] = out / name
    for name, data in binaries.items():
        atomic_write_bytes(out / name, data)
        written[name] = out / name
    return written
