"""The sweep folder (`sweep.run.check_sweep_folder`, `run_sweep`) without a simulation:
a folder holding anything but a sweep's files, a run's folder, a file, or a path under a
file is refused with exit 2 naming --out, and left as it was; a scheduler that cannot be
reached leaves nothing behind (no sweep.json, no sweep.lock, no folder); a finished
sweep's folder is still resumed (the table assembled again, no cluster needed)."""

from __future__ import annotations

import pytest

from drake_launch.cli import main
from drake_launch.sweep import read_results
from tests.sweep.conftest import refused_sweep, write_sweep

BODY = "set:\n  simulation.duration: 0.5\ngrid:\n  contact.friction: [0.03, 0.06]\n"
#: A scheduler address Dask refuses at once (no port): the connection fails in the
#: driver, after the folder is checked and locked.
NOWHERE = "no-such-scheduler"


def _tree(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.mark.parametrize("setup,words", [
    ({"keep.txt": "mine"}, "holds files that are not a sweep's outputs (keep.txt)"),
    ({"keep.txt": "mine", "sweep.json": "{}", "results.parquet": "x"}, "(keep.txt)"),
    ({"summary.json": "{}", "timeseries.csv": "t\n"},
     "holds files that are not a sweep's outputs (summary.json, timeseries.csv)"),
    ("a file", "exists and is not a folder"),
])
def test_a_folder_that_is_not_a_sweeps_is_refused(tmp_path, capsys, setup, words):
    path = write_sweep(tmp_path, BODY)
    out = tmp_path / "out"
    if isinstance(setup, dict):
        out.mkdir()
        for name, text in setup.items():
            (out / name).write_text(text)
    else:
        out.write_text(setup)
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert main(["sweep", str(path), "--out", str(out), "--no-progress",
                 "--scheduler", NOWHERE]) == 2
    cap = capsys.readouterr()
    err = cap.err.strip()
    assert len(err.splitlines()) == 1 and f"--out {out}: " in err and words in err, err
    assert "launches (" not in cap.out  # refused before the sweep's first line
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before


def test_a_path_under_a_file_is_refused(tmp_path, capsys):
    path = write_sweep(tmp_path, BODY)
    (tmp_path / "afile").write_text("x")
    assert main(["sweep", str(path), "--out", str(tmp_path / "afile" / "sub"),
                 "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert f"--out {tmp_path / 'afile' / 'sub'}: {tmp_path / 'afile'} is not a folder" in err


@pytest.mark.parametrize("existing", [False, True])
def test_an_unreachable_scheduler_leaves_nothing_behind(tmp_path, capsys, existing):
    path = write_sweep(tmp_path, BODY)
    out = tmp_path / "new" / "out"
    if existing:
        out.mkdir(parents=True)
    assert main(["sweep", str(path), "--out", str(out), "--no-progress",
                 "--scheduler", NOWHERE]) == 2
    err = capsys.readouterr().err.strip()
    assert f"--scheduler {NOWHERE}: cannot connect" in err, err
    assert _tree(tmp_path) == (["new", "new/out", "sweep.yaml"] if existing
                               else ["sweep.yaml"])


def test_a_finished_sweeps_folder_is_resumed(tmp_path, capsys):
    """Every launch kept: --resume needs no cluster (an unreachable scheduler is not
    reached) and assembles the table again; a killed writer's temporary file of the table
    does not make the folder foreign, nor do the figures sweep-plot wrote into it."""
    path, _, out = refused_sweep(tmp_path, BODY)
    (out / ".results.parquet.k2j4x_").write_bytes(b"half")
    (out / "sweep.lock").write_text("")
    for png in ("operability_map_occupants.governing.ratio.png",
                "exceedance_occupants.governing.ratio.png",
                "parameters_occupants.governing.ratio.png"):
        (out / png).write_bytes(b"\x89PNG")
    assert main(["sweep", str(path), "--out", str(out), "--no-progress", "--resume",
                 "--scheduler", NOWHERE]) == 0, capsys.readouterr().err
    df, manifest = read_results(out)
    assert manifest["complete"] and len(df) == 2 and set(df.status) == {"bad input"}
