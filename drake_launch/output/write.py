"""Writing a run's outputs: a run folder is written whole or not at all.

`write_outputs` renders every file in memory, writes them into a temporary sibling folder
(``.<name>.tmp-XXXX``) and renames it into place: an earlier run's outputs (only names in
`RUN_OUTPUTS`) are replaced whole, anything else is refused, never deleted. `RunFolder`
checks the path before the simulation; the swap runs with SIGINT and SIGTERM held back.
`atomic_write_bytes` writes one file the same way (temporary file, then `os.replace`).
Theory: docs/outputs.md.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import re
import shutil
import signal
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from drake_launch.errors import DrakeLaunchError
from drake_launch.scenario.load import dump_scenario

#: What `drake-launch run` writes; a folder holding only these is an earlier run's.
RUN_OUTPUTS = frozenset({
    "timeseries.csv", "summary.json", "scenario_resolved.yaml", "trajectory.npz",
    "fig6_outlines.png", "fig7_accelerations.png", "fig8_velocities.png", "playback.html",
})
#: What `drake-launch stability` writes (stability.json, or the map: CSV and PNGs).
STABILITY_OUTPUTS = frozenset({"stability.json", "stability_map.csv"})
_STABILITY_PNG = re.compile(r"^stability_map_[A-Za-z0-9_.+-]+\.png$")
#: What `drake-launch model` writes (meshes/ is a folder of OBJ files).
MODEL_OUTPUTS = frozenset({"package.xml", "launch_system.sdf"})
MODEL_FOLDERS = frozenset({"meshes"})

#: Test hook: seconds to pause after each file written into the temporary folder, so a
#: test can interrupt a run reproducibly in the middle of writing. Unset in normal use.
WRITE_DELAY_ENV = "DRAKE_LAUNCH_TEST_WRITE_DELAY"


class OutputError(DrakeLaunchError):
    """An output folder cannot be used (the message names it and says why)."""


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _is_output(entry: os.DirEntry, kind: str) -> bool:
    """Whether a folder entry is one of the outputs a ``kind`` of command writes."""
    name = entry.name
    if entry.is_symlink():
        return False
    if kind == "model" and entry.is_dir():
        return name in MODEL_FOLDERS
    if not entry.is_file():
        return False
    if kind == "stability":
        return name in STABILITY_OUTPUTS or bool(_STABILITY_PNG.match(name))
    if kind == "model":
        return name in MODEL_OUTPUTS
    return name in RUN_OUTPUTS


def check_output_folder(out, flag: str = "--out", kind: str = "run", is_output=None,
                        reason: str = "it would be replaced whole") -> Path:
    """The output folder ``out`` as a Path, or OutputError if it cannot be (re)written
    whole (module docstring). ``kind`` ('run', 'stability', 'model') says whose outputs a
    folder may hold to be replaced; another command's folder (a sweep's) passes
    ``is_output``, a predicate of an `os.DirEntry`, and the ``reason`` a folder holding
    anything else is left alone. Nothing is created."""
    if isinstance(out, bytes) or not isinstance(out, (str, os.PathLike)):
        raise OutputError(f"{flag}: expected a folder path, got {type(out).__name__}")
    text = os.fspath(out)
    if not text.strip():
        raise OutputError(f"{flag}: an empty path; name the output folder")
    if "\x00" in text:
        raise OutputError(f"{flag}: the path contains a NUL character")
    p = Path(text)
    try:
        full = p.resolve()
        cwd = Path.cwd().resolve()
    except (OSError, RuntimeError) as exc:
        raise OutputError(f"{flag} {p}: cannot be resolved ({exc})") from None
    if full == cwd or full in cwd.parents:
        raise OutputError(f"{flag} {p}: is the current folder or one of its parents; the "
                          "output folder is replaced whole, name a folder of its own")
    if full.parent == full:
        raise OutputError(f"{flag} {p}: is a file system root; name a folder of its own")
    try:
        if p.is_symlink():
            raise OutputError(f"{flag} {p}: is a symbolic link; name the folder itself")
        if p.exists() and not p.is_dir():
            raise OutputError(f"{flag} {p}: exists and is not a folder")
        if p.is_dir():
            with os.scandir(p) as entries:
                others = sorted(e.name for e in entries
                                if not (is_output(e) if is_output else _is_output(e, kind)))
            if others:
                shown = ", ".join(others[:3]) + (", ..." if len(others) > 3 else "")
                raise OutputError(f"{flag} {p}: holds files that are not a {kind}'s outputs "
                                  f"({shown}); {reason}, so it is left alone: choose "
                                  "another folder or empty it")
        anc = full.parent
        while not anc.exists():
            anc = anc.parent
        if not anc.is_dir():
            raise OutputError(f"{flag} {p}: {anc} is not a folder")
        if not os.access(anc, os.W_OK | os.X_OK):
            raise OutputError(f"{flag} {p}: {anc} is not writable")
    except OSError as exc:
        raise OutputError(f"{flag} {p}: cannot be used ({exc.strerror or exc})") from None
    return p


def make_folders(folder, created: list[Path]) -> None:
    """Create ``folder`` and its missing parents (mode 0o777 less the umask), appending
    each to ``created`` as it is made, outermost first: after a failure part-way the list
    holds what `remove_folders` should take away. OSError as mkdir raises it."""
    missing = []
    d = Path(folder)
    while not d.exists():
        missing.append(d)
        d = d.parent
    for d in reversed(missing):
        d.mkdir()
        created.append(d)


def remove_folders(created: list[Path]) -> None:
    """Remove the folders `make_folders` created, innermost first, those still empty."""
    for d in reversed(created):
        with contextlib.suppress(OSError):
            d.rmdir()


@contextlib.contextmanager
def signals_held():
    """Hold SIGINT and SIGTERM back (delivered when the block ends), in the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    sigs = {signal.SIGINT, signal.SIGTERM}
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class RunFolder:
    """An output folder written whole or not at all (module docstring).

    Use::

        folder = RunFolder(out).open()   # checks the path, creates the temporary folder
        folder.write("a.csv", text)      # ... into the temporary folder
        folder.commit()                  # renamed into place (an earlier run replaced)

    ``discard()`` (or leaving a ``with`` block by an exception) deletes the temporary folder
    and any parent folder `open` created.
    """

    def __init__(self, out, flag: str = "--out", kind: str = "run"):
        self.out = check_output_folder(out, flag, kind)
        self.flag, self.kind = flag, kind
        self.tmp: Path | None = None
        self.committed = False
        self._created: list[Path] = []
        self._names: list[str] = []

    def open(self) -> RunFolder:
        """Create the parent folders and the temporary sibling (proving the place is
        writable); OutputError if that fails."""
        if self.tmp is not None:
            return self
        parent = self.out.parent
        try:
            make_folders(parent, self._created)
            self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.tmp-", dir=parent))
            os.chmod(self.tmp, 0o777 & ~_umask())
        except OSError as exc:
            self.discard()
            raise OutputError(f"{self.flag} {self.out}: cannot write there "
                              f"({exc.strerror or exc})") from None
        return self

    def write(self, name: str, data: bytes | str) -> Path:
        """Write one file into the temporary folder (mode from the umask)."""
        if self.tmp is None:
            self.open()
        if isinstance(data, str):
            data = data.encode("utf-8")
        try:
            with open(self.tmp / name, "xb") as f:
                f.write(data)
        except OSError as exc:
            raise OutputError(f"{self.flag} {self.out}: cannot write {name} "
                              f"({exc.strerror or exc})") from None
        self._names.append(name)
        delay = os.environ.get(WRITE_DELAY_ENV)
        if delay:
            time.sleep(float(delay))
        return self.out / name

    def commit(self) -> dict[str, Path]:
        """Move the written set into place (replacing an earlier run's folder whole);
        name → final path of each file."""
        if self.tmp is None:
            self.open()
        with signals_held():
            old = None
            try:
                if self.out.is_symlink() or self.out.exists():
                    check_output_folder(self.out, self.flag, self.kind)  # changed meanwhile?
                    old = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.old-",
                                                dir=self.out.parent))
                    os.rename(self.out, old / self.out.name)
                try:
                    os.rename(self.tmp, self.out)
                except OSError:
                    if old is not None:
                        os.rename(old / self.out.name, self.out)
                    raise
            except OSError as exc:
                self.discard()
                if old is not None:
                    shutil.rmtree(old, ignore_errors=True)
                raise OutputError(f"{self.flag} {self.out}: cannot move the outputs into "
                                  f"place ({exc.strerror or exc})") from None
            except BaseException:
                self.discard()
                raise
            self.tmp = None
            self._created = []
            self.committed = True
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        return {n: self.out / n for n in self._names}

    def discard(self) -> None:
        """Delete the temporary folder and the parents `open` created (if empty)."""
        with signals_held():
            if self.tmp is not None:
                shutil.rmtree(self.tmp, ignore_errors=True)
                self.tmp = None
            remove_folders(self._created)
            self._created = []

    def __enter__(self) -> RunFolder:
        return self.open()

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None or self.tmp is not None:
            self.discard()


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write one file atomically (temporary file in the same folder, then os.replace),
    with the mode the umask gives a new file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        with signals_held():
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def check_files_folder(folder, flag: str = "--out") -> Path:
    """``folder`` as a Path if `write_files` can write into it as far as can be told
    without writing (not a file, not under a file); else OutputError naming ``flag``."""
    p = Path(folder)
    try:
        if p.exists() and not p.is_dir():
            raise OutputError(f"{flag} {p}: exists and is not a folder")
        anc = p
        while not anc.exists():
            anc = anc.parent
        if not anc.is_dir():
            raise OutputError(f"{flag} {p}: {anc} is not a folder")
    except OSError as exc:
        raise OutputError(f"{flag} {p}: cannot be used ({exc.strerror or exc})") from None
    return p


def write_files(folder, files: dict[str, bytes], flag: str = "--out") -> list[Path]:
    """Write ``files`` (name -> bytes) into ``folder`` beside whatever it holds (created
    with its parents if absent), each atomically; the paths written. OutputError naming
    ``flag`` for a folder that is a file, lies under a file or cannot be written; then the
    files this call wrote and the folders it created are removed."""
    p = check_files_folder(folder, flag)
    created: list[Path] = []
    written: list[Path] = []
    try:
        make_folders(p, created)
        for name, data in files.items():
            atomic_write_bytes(p / name, data)
            written.append(p / name)
    except OSError as exc:
        with signals_held():
            for w in written:
                with contextlib.suppress(OSError):
                    w.unlink()
            remove_folders(created)
        raise OutputError(f"{flag} {p}: cannot write there ({exc.strerror or exc})") from None
    return written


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
    """``x`` with numpy scalars turned into Python ones and non-finite floats into None,
    for json.dumps(allow_nan=False): JSON has no NaN or Infinity (Python writes them as
    tokens strict parsers refuse), so a value that is not a number (a fixed-step run's
    smallest error-controlled step) or never happens (a release at t = inf) is null."""
    if isinstance(x, dict):
        return {k: jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def render_outputs(result, figures: bool | None = None) -> dict[str, bytes | str]:
    """Every file of a run, rendered in memory: name → content."""
    items: dict[str, bytes | str] = {
        "timeseries.csv": timeseries_csv(result.columns),
        "summary.json": json.dumps(jsonable(result.summary), indent=2, allow_nan=False) + "\n",
        "scenario_resolved.yaml": dump_scenario(result.scenario),
        "trajectory.npz": trajectory_npz(result),
    }
    want_figs = result.scenario.output.figures if figures is None else figures
    if want_figs:
        from drake_launch.output.figures import render_figures

        items.update(render_figures(result))
    return items


def write_outputs(result, out_dir=None, figures: bool | None = None, extra=None,
                  folder: RunFolder | None = None) -> dict:
    """Write timeseries.csv, summary.json, scenario_resolved.yaml, trajectory.npz,
    (optionally) the figures and the ``extra`` files (name → bytes or text, e.g.
    playback.html) into ``out_dir`` as one set (module docstring: whole or not at all; a
    folder of an earlier run is replaced whole). ``folder``: a `RunFolder` opened before
    the simulation (the command line does, so that a bad path fails first). Returns
    name → path of what was written."""
    if folder is None:
        folder = RunFolder(out_dir, flag="out_dir")
    items = render_outputs(result, figures)  # everything rendered before anything written
    items.update(extra or {})
    try:
        folder.open()
        for name, data in items.items():
            folder.write(name, data)
        return folder.commit()
    except BaseException:
        folder.discard()
        raise
