"""A non-editable install: the wheel holds every package and model file, and a first run
from it (into a read-only site-packages) announces and caches its kernel compilation in
the user's cache folder, finds the shipped models and BEM coefficients, and a second run
compiles nothing.

The wheel is built by pip from this checkout (pip fetches setuptools from PyPI for the
isolated build) and installed with ``--target`` into a temporary folder that is then made
read-only; the other dependencies come from this interpreter's environment. The runs are
subprocesses started outside the checkout, with PYTHONPATH pointing at the installed copy
only, so nothing is imported from the checkout.
"""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
MAIN = "import sys; from drake_launch.cli import main; raise SystemExit(main())"


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out),
                    str(REPO)], check=True, capture_output=True, text=True, timeout=600)
    (path,) = out.glob("drake_launch-*.whl")
    return path


@pytest.mark.slow
def test_wheel_holds_every_package_and_model_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for init in (REPO / "drake_launch").rglob("__init__.py"):
        rel = init.relative_to(REPO).as_posix()
        assert rel in names, f"package {init.parent.name} missing from the wheel"
    models = [p for p in (REPO / "models").rglob("*")
              if p.is_file() and p.suffix in (".sdf", ".xml", ".obj", ".nc")]
    assert len(models) >= 8  # sdf, package.xml, 4 hulls, 2 BEM files
    for p in models:
        rel = "drake_launch_models/" + p.relative_to(REPO / "models").as_posix()
        assert rel in names, f"{rel} missing from the wheel"


def _read_only(root: Path) -> None:
    for p in [root, *root.rglob("*")]:
        mode = p.stat().st_mode
        p.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))


def _run(site: Path, cache: Path, cwd: Path, *args):
    env = dict(os.environ, PYTHONPATH=str(site), DRAKE_LAUNCH_CACHE=str(cache))
    env.pop("NUMBA_CACHE_DIR", None)
    return subprocess.run([sys.executable, "-c", MAIN, *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=900)


@pytest.mark.slow
def test_first_run_from_a_read_only_install(wheel, tmp_path):
    site = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target",
                    str(site), str(wheel)], check=True, capture_output=True, timeout=300)
    _read_only(site)
    cache = tmp_path / "cache"
    work = tmp_path / "work"
    work.mkdir()
    where = subprocess.run(
        [sys.executable, "-c", "import drake_launch, drake_launch.model.sdf as m; "
         "print(drake_launch.__file__); print(m.models_dir())"], cwd=work, capture_output=True,
        text=True, env=dict(os.environ, PYTHONPATH=str(site), DRAKE_LAUNCH_CACHE=str(cache)))
    package, models = where.stdout.split()
    assert Path(package).is_relative_to(site) and Path(models).is_relative_to(site), where
    scenario = REPO / "scenarios" / "scenario1_bem.yaml"
    args = ("run", str(scenario), "--set", "simulation.duration=0.3", "--no-figures")

    first = _run(site, cache, work, *args, "--out", "first")
    assert first.returncode == 0, first.stderr
    assert first.stderr.count("compiling kernels, once") == 1, first.stderr
    assert str(cache / "kernels") in first.stderr
    summary = json.loads((work / "first" / "summary.json").read_text())
    # The BEM coefficients came from the shipped files: nothing was solved into the cache.
    assert not list(cache.rglob("*.nc"))
    # Start-up (Diagram build and the compilation) is reported apart from the simulation,
    # and the ratio is the simulation's alone.
    assert summary["startup_time_s"] > summary["wall_time_s"]
    assert summary["simulated_to_wall_time_ratio"] == pytest.approx(
        0.3 / summary["wall_time_s"], rel=1e-9)
    kernels = list((cache / "kernels").rglob("*.nbi"))
    assert len(kernels) > 20, "compiled kernels were not cached in the user's cache folder"
    assert not list(site.rglob("*.nbi")), "kernels were written into site-packages"

    second = _run(site, cache, work, *args, "--out", "second")
    assert second.returncode == 0, second.stderr
    assert "compiling kernels" not in second.stderr
    again = json.loads((work / "second" / "summary.json").read_text())
    assert again["startup_time_s"] < summary["startup_time_s"]
    assert again["water_entry_time"] == summary["water_entry_time"]
