"""The results table of a sweep: row layout, part files, the assembled Parquet table.

A sweep folder holds ``sweep.json`` (the manifest) and ``sweep.lock``, ``parts/<launch_id>
.parquet`` (one single-row file per finished launch, written atomically), optionally
``timeseries/<launch_id>.parquet``, and ``results.parquet``, assembled from the parts when
every launch has one (schema metadata ``drake_launch.sweep``: the manifest as JSON).

Columns: ``launch_id``, ``launch_index``, ``status``, ``reason``, ``seed``; the swept
parameters, named by their keys; the run summary flattened to scalars (``a.b``, ``a[i]``);
``launch_wall_time_s``, ``launch_cpu_time_s``, ``worker``, ``finished_at``,
``timeseries_file``. Types are unified over the parts with permissive promotion.
Theory: docs/sweeps.md.
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from drake_launch.errors import DrakeLaunchError
from drake_launch.output.write import atomic_write_bytes, atomic_write_text

STATUSES = ("ok", "diverged", "bad input", "failed")
FRONT = ("launch_id", "launch_index", "status", "reason", "seed")
BACK = ("launch_wall_time_s", "launch_cpu_time_s", "worker", "finished_at", "timeseries_file")
RESERVED = frozenset(FRONT + BACK)
METADATA_KEY = b"drake_launch.sweep"
TABLE = "results.parquet"
PARTS = "parts"
TIMESERIES = "timeseries"
MANIFEST = "sweep.json"


def _scalar(v):
    if isinstance(v, np.generic):
        return v.item()
    return v


def flatten(x, prefix: str = "") -> dict:
    """``x`` as a flat mapping name -> scalar: nested dicts joined with '.', lists (and
    tuples, numpy arrays) split into ``name[i]``."""
    out: dict = {}
    if isinstance(x, np.ndarray):
        x = x.tolist()
    if isinstance(x, dict):
        for k, v in x.items():
            out.update(flatten(v, f"{prefix}.{k}" if prefix else str(k)))
    elif isinstance(x, (list, tuple)):
        for i, v in enumerate(x):
            out.update(flatten(v, f"{prefix}[{i}]"))
    else:
        out[prefix] = _scalar(x)
    return out


def outcome_columns(summary: dict, taken) -> dict:
    """The flattened summary, with a name that collides with ``taken`` (the launch's
    other columns) stored as ``summary.<name>``."""
    return {(f"summary.{k}" if k in taken else k): v for k, v in flatten(summary).items()}


def make_row(launch, params_flat: dict, status: str, reason: str, outcomes: dict,
             wall_time: float | None, worker: str | None, finished_at: float | None,
             timeseries_file: str | None, cpu_time: float | None = None) -> dict:
    """One row of the table (see the module docstring for the columns)."""
    assert status in STATUSES, status
    row = {"launch_id": launch.launch_id, "launch_index": launch.index, "status": status,
           "reason": reason, "seed": launch.seed}
    row.update(params_flat)
    taken = RESERVED | set(params_flat)
    row.update(outcome_columns(outcomes, taken) if outcomes else {})
    row.update({"launch_wall_time_s": wall_time, "launch_cpu_time_s": cpu_time,
                "worker": worker, "finished_at": finished_at,
                "timeseries_file": timeseries_file})
    return row


def params_flat(launch) -> dict:
    """The launch's swept values, one column each (a list value split into key[i])."""
    out = {}
    for k, v in launch.params.items():
        if k == "seed":
            continue
        out.update(flatten(v, k))
    return out


def read_parquet(path: Path, what: str = "table", **kw) -> pa.Table:
    """`pyarrow.parquet.read_table`, a truncated or foreign file a DrakeLaunchError
    naming it."""
    try:
        return pq.read_table(path, **kw)
    except (pa.ArrowException, OSError) as exc:
        text = " ".join(str(exc).split())[:200]
        raise DrakeLaunchError(f"{path}: not a readable sweep {what} ({text})") from None


def _parquet_bytes(table: pa.Table) -> bytes:
    buf = io.BytesIO()
    pq.write_table(table, buf)
    return buf.getvalue()


def part_path(out: Path, launch_id: str) -> Path:
    return Path(out) / PARTS / f"{launch_id}.parquet"


def write_part(out: Path, row: dict) -> Path:
    """Write one row as ``parts/<launch_id>.parquet`` (atomic)."""
    path = part_path(out, row["launch_id"])
    atomic_write_bytes(path, _parquet_bytes(pa.Table.from_pylist([row])))
    return path


def timeseries_bytes(columns: dict, launch_id: str) -> bytes:
    """A launch's timeseries columns as Parquet (float64 columns, launch id in the
    schema metadata)."""
    t = pa.table({k: np.asarray(v, dtype=np.float64) for k, v in columns.items()})
    t = t.replace_schema_metadata({b"drake_launch.launch_id": launch_id.encode()})
    return _parquet_bytes(t)


def finished_ids(out: Path) -> set[str]:
    """Ids of the launches that have a part file; stray temporary files (a writer killed
    mid-write) are removed."""
    d = Path(out) / PARTS
    if not d.is_dir():
        return set()
    ids = set()
    for f in d.iterdir():
        if f.name.startswith("."):
            f.unlink(missing_ok=True)
        elif f.suffix == ".parquet":
            ids.add(f.stem)
    tdir = Path(out) / TIMESERIES
    if tdir.is_dir():
        for f in tdir.iterdir():
            if f.name.startswith("."):
                f.unlink(missing_ok=True)
    return ids


def _column_order(names: list[str], params: list[str]) -> list[str]:
    front = [c for c in FRONT if c in names]
    back = [c for c in BACK if c in names]
    p = [c for c in names if c in params or any(c.startswith(f"{k}[") for k in params)]
    p.sort(key=lambda c: next(i for i, k in enumerate(params)
                              if c == k or c.startswith(f"{k}[")))
    rest = [c for c in names if c not in front and c not in back and c not in p]
    return front + p + rest + back


def _tidy_nulls(t: pa.Table) -> pa.Table:
    """A column null in every row: dropped when it only stands for a structured value
    other rows split into ``name[i]`` / ``name.key`` columns (a None in place of a list or
    a dict), else stored as float64 (a None is mostly a time that did not occur)."""
    names = t.column_names
    for c in names:
        if not pa.types.is_null(t.schema.field(c).type):
            continue
        if any(o.startswith(f"{c}[") or o.startswith(f"{c}.") for o in names):
            t = t.drop_columns([c])
        else:
            t = t.set_column(t.column_names.index(c), pa.field(c, pa.float64()),
                             pa.nulls(t.num_rows, pa.float64()))
    return t


def assemble(out: Path, manifest: dict, ids: list[str] | None = None) -> pa.Table:
    """The table from the part files (all of them, or those of ``ids``), rows in launch
    order, columns as documented, the manifest in the schema metadata."""
    d = Path(out) / PARTS
    files = sorted(d.glob("*.parquet")) if ids is None else [part_path(out, i) for i in ids]
    tables = [read_parquet(f, "part file") for f in files]
    if not tables:
        raise DrakeLaunchError(f"{out}: no finished launches (no part files in {d})")
    t = pa.concat_tables(tables, promote_options="permissive")
    t = _tidy_nulls(t)
    order = np.argsort(np.asarray(t.column("launch_index").to_pylist()), kind="stable")
    t = t.take(pa.array(order))
    t = t.select(_column_order(t.column_names, manifest.get("parameters", [])))
    return t.replace_schema_metadata({METADATA_KEY: json.dumps(manifest).encode()})


def write_table(out: Path, table: pa.Table) -> Path:
    path = Path(out) / TABLE
    atomic_write_bytes(path, _parquet_bytes(table))
    return path


def _manifest(text, where) -> dict:
    try:
        m = json.loads(text)
    except (ValueError, UnicodeDecodeError) as exc:
        raise DrakeLaunchError(f"{where}: not a sweep manifest (not JSON: {exc})") from None
    if not isinstance(m, dict):
        raise DrakeLaunchError(f"{where}: not a sweep manifest (a JSON object)")
    return m


def read_manifest(out: Path) -> dict | None:
    """``sweep.json`` of ``out``; None if there is none, DrakeLaunchError if it is not
    one (a truncated file)."""
    p = Path(out) / MANIFEST
    if not p.is_file():
        return None
    try:
        text = p.read_bytes()
    except OSError as exc:
        raise DrakeLaunchError(f"{p}: cannot read ({exc.strerror or exc})") from None
    return _manifest(text, p)


def read_results(out: str | Path):
    """The sweep's table as a pandas DataFrame and its manifest: ``results.parquet``,
    or, for an unfinished sweep, the part files so far (``manifest["complete"]`` says
    which).

    Raises:
        DrakeLaunchError: ``out`` holds no sweep.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise DrakeLaunchError(f"{out}: is a file, not a sweep folder (the folder "
                               "'drake-launch sweep' writes)")
    path = out / TABLE
    if path.is_file():
        t = read_parquet(path)
        meta = (t.schema.metadata or {}).get(METADATA_KEY)
        manifest = (_manifest(meta, f"{path} (its metadata)") if meta
                    else (read_manifest(out) or {}))
        if "status" not in t.column_names:
            raise DrakeLaunchError(f"{path}: not a sweep table (no status column)")
        manifest["complete"] = True
        return t.to_pandas(), manifest
    manifest = read_manifest(out)
    if manifest is None:
        raise DrakeLaunchError(f"{out}: not a sweep folder (no {TABLE} or {MANIFEST})")
    t = assemble(out, manifest)
    manifest["complete"] = t.num_rows == manifest.get("num_launches", math.inf)
    return t.to_pandas(), manifest


def write_manifest(out: Path, manifest: dict) -> None:
    atomic_write_text(Path(out) / MANIFEST, json.dumps(manifest, indent=2) + "\n")
