"""A recorded run read back from its output folder, for playback without re-simulating.

`drake_launch.output.write.write_outputs` leaves in the folder ``trajectory.npz`` (times,
body poses X_WB, the module's centre of mass and the forces on it) and
``scenario_resolved.yaml``; the hulls are rebuilt from the scenario with `make_layout` and
the sea with `wave_field_for`, exactly as the run built them.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np

from drake_launch.diagram.inputs import check_inputs
from drake_launch.model.layout import make_layout
from drake_launch.output.write import TRAJECTORY_COLUMNS, TRAJECTORY_FORMAT_VERSION
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.results import LaunchResult
from drake_launch.viz.playback import PlaybackError
from drake_launch.waves.sea import wave_field_for

#: Largest unpacked trajectory.npz [bytes]: run_launch's output budget (5e7 values of 8
#: bytes) is 0.4 GB.
MAX_TRAJECTORY_BYTES = 1_000_000_000
#: Orthonormality of a recorded rotation (|R R^T - I|) and exactness of the last row: the
#: file stores float64 poses straight from Drake, good to ~1e-15.
POSE_TOLERANCE = 1e-6


def load_trajectory(path) -> tuple[dict, dict]:
    """(columns, poses) from a trajectory.npz: columns name → (n,) including ``time``,
    poses body name → (n, 4, 4) X_WB. Raises PlaybackError naming the file if it is
    missing, unreadable or of another format."""
    path = Path(path)
    if not path.is_file():
        raise PlaybackError(f"{path}: not found (a run folder written by "
                            "'drake-launch run' holds trajectory.npz)")
    try:
        with zipfile.ZipFile(path) as z:  # bound the unpacked size before unpacking
            unpacked = sum(i.file_size for i in z.infolist())
        if unpacked > MAX_TRAJECTORY_BYTES:
            raise PlaybackError(f"{path}: unpacks to {unpacked} bytes, more than the "
                                f"{MAX_TRAJECTORY_BYTES} a run's trajectory may have")
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: np.array(data[k]) for k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError, KeyError) as exc:
        text = " ".join(str(exc).split())[:200]
        raise PlaybackError(f"{path}: unreadable trajectory file ({text})") from None
    version = arrays.pop("format_version", None)
    ok = (version is not None and version.shape == () and version.dtype.kind in "iu"
          and int(version) == TRAJECTORY_FORMAT_VERSION)
    if not ok:
        shown = version if version is None or version.size < 4 else f"array {version.shape}"
        raise PlaybackError(f"{path}: trajectory format version {shown}, expected "
                            f"{TRAJECTORY_FORMAT_VERSION}")
    for name, v in arrays.items():
        if v.dtype.kind not in "fiu":
            raise PlaybackError(f"{path}: '{name}' holds {v.dtype} values, not numbers")
    t = arrays.get("time")
    if t is None or t.ndim != 1 or t.size == 0:
        raise PlaybackError(f"{path}: no 'time' array")
    poses = {k[len("X_W_"):]: v for k, v in arrays.items() if k.startswith("X_W_")}
    columns = {k: v for k, v in arrays.items() if not k.startswith("X_W_")}
    for name, X in poses.items():
        if X.shape != (t.size, 4, 4):
            raise PlaybackError(f"{path}: 'X_W_{name}' has shape {X.shape}, expected "
                                f"({t.size}, 4, 4)")
    for name, v in columns.items():
        if v.shape != t.shape:
            raise PlaybackError(f"{path}: '{name}' has shape {v.shape}, expected {t.shape}")
    if not poses:
        raise PlaybackError(f"{path}: no body poses (X_W_<body>)")
    for name, v in arrays.items():
        bad = np.flatnonzero(~np.isfinite(v.reshape(v.shape[0], -1)).all(axis=1)) \
            if v.size else []
        if len(bad):
            raise PlaybackError(f"{path}: '{name}' holds a non-finite value at sample "
                                f"{int(bad[0])} (t = {float(t[min(int(bad[0]), t.size - 1)]):g} s)")
    if np.any(np.diff(t) < 0):
        i = int(np.flatnonzero(np.diff(t) < 0)[0]) + 1
        raise PlaybackError(f"{path}: 'time' decreases at sample {i}")
    for name, X in poses.items():
        R = X[:, :3, :3]
        err = np.abs(np.einsum("nij,nkj->nik", R, R) - np.eye(3)).max(axis=(1, 2))
        last = np.abs(X[:, 3, :] - [0.0, 0.0, 0.0, 1.0]).max(axis=1)
        bad = np.flatnonzero((err > POSE_TOLERANCE) | (last > POSE_TOLERANCE))
        if bad.size:
            raise PlaybackError(f"{path}: 'X_W_{name}' at sample {int(bad[0])} is not a rigid "
                                f"transform (rotation not orthonormal within {POSE_TOLERANCE:g} "
                                "or last row not [0, 0, 0, 1])")
    return columns, poses


def load_recorded_run(run_dir) -> LaunchResult:
    """A `LaunchResult` for playback from a run folder: columns (time, module centre of
    mass, force components), poses, layout, wave field, scenario and summary (no
    integrator statistics or step records)."""
    d = Path(run_dir)
    if not d.is_dir():
        what = ("is a file, not a run folder (the folder 'drake-launch run' writes)"
                if d.exists() else "no such run folder")
        raise PlaybackError(f"{d}: {what}")
    columns, poses = load_trajectory(d / "trajectory.npz")
    scenario_path = d / "scenario_resolved.yaml"
    if not scenario_path.is_file():
        raise PlaybackError(f"{scenario_path}: not found (written by 'drake-launch run' "
                            "beside trajectory.npz)")
    scenario = load_scenario(scenario_path)
    check_inputs(scenario, str(scenario_path))  # the hull meshes and tables it needs
    summary_path = d / "summary.json"
    try:
        summary = json.loads(summary_path.read_text()) if summary_path.is_file() else {}
    except (OSError, ValueError) as exc:
        raise PlaybackError(f"{summary_path}: unreadable ({' '.join(str(exc).split())[:200]})") \
            from None
    if not isinstance(summary, dict):
        raise PlaybackError(f"{summary_path}: expected a JSON object")
    n = columns["time"].size
    for name in TRAJECTORY_COLUMNS:  # absent from a file written without them
        columns.setdefault(name, np.zeros(n))
    return LaunchResult(scenario=scenario, columns=columns, summary=summary, poses=poses,
                        stats={}, layout=make_layout(scenario),
                        wave_field=wave_field_for(scenario))
