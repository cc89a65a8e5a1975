"""The SDFormat model: models/ is the rendering of the default scenario, Drake parses it
through its package.xml, and the plant has the bodies, hinge and limits the paper says."""

from __future__ import annotations

import math
import os
import shutil
import time
from pathlib import Path

import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.model import sdf
from drake_launch.model.layout import make_layout
from drake_launch.scenario.load import load_scenario
from drake_launch.scenario.schema import Scenario
from tests.conftest import SCENARIO1, make_scenario


def test_models_folder_is_the_default_rendering():
    s = Scenario()
    assert sdf.model_is_current(sdf.models_dir(), s, make_layout(s)), (
        "models/ is stale: run `drake-launch model scenarios/scenario1_still_water.yaml "
        "--out models`")
    # Scenario 1 is the default geometry, so it loads models/ itself.
    ld = make_launch_diagram(load_scenario(SCENARIO1))
    assert ld.model_path.parent == sdf.models_dir()


def test_parser_loads_models_through_package_xml():
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(sdf.models_dir() / "package.xml"))
    parser.AddModels(url=f"package://{sdf.PACKAGE}/{sdf.MODEL_FILE}")
    plant.Finalize()
    hinge = plant.GetJointByName("ramp_hinge")
    assert hinge.position_lower_limits()[0] == 0.0
    assert hinge.position_upper_limits()[0] == pytest.approx(math.radians(36.0))
    module = plant.GetBodyByName("module")
    assert module.default_mass() == 43626.0
    assert list(module.default_com()) == pytest.approx([6.30, 0.0, 1.09])
    assert plant.GetBodyByName("pontoon").default_mass() == 8000.0


def test_plant_structure_and_ramp_angle_sign():
    ld = make_launch_diagram(make_scenario())
    plant = ld.plant
    assert plant.is_finalized() and plant.time_step() == 0.0
    assert plant.num_velocities() == 7  # hinge + free module
    ctx = ld.create_context()
    pc = ld.plant_context(ctx)
    X_WR = plant.EvalBodyPoseInWorld(pc, ld.bodies["ramp"])
    end = X_WR.multiply([18.3, 0.0, 0.0])
    # 26 deg, free end down: 7.0 - 18.3 sin 26 = -1.02 m (docs/paper_data.md).
    assert end[2] == pytest.approx(7.0 - 18.3 * math.sin(math.radians(26)), abs=1e-9)
    assert end[0] == pytest.approx(18.3 * math.cos(math.radians(26)), abs=1e-9)


def test_other_geometry_is_rendered_to_a_cached_model():
    ld = make_launch_diagram(make_scenario("module.length=10.0", "contact.node_end_inset=0.2"))
    assert ld.model_path.parent != sdf.models_dir()
    assert ld.layout.module_hull.bounds_B[1, 0] == pytest.approx(10.0)


def test_locked_ramp_is_welded_at_its_angle():
    ld = make_launch_diagram(make_scenario("ramp.lock_angle_deg=30"))
    assert ld.hinge is None and ld.plant.num_velocities() == 6
    pc = ld.plant_context(ld.create_context())
    assert math.degrees(ld.ramp_angle(pc)) == pytest.approx(30.0)
    X_WR = ld.plant.EvalBodyPoseInWorld(pc, ld.bodies["ramp"])
    assert X_WR.multiply([10.0, 0, 0])[2] == pytest.approx(7.0 - 10 * math.sin(math.radians(30)))


def test_one_rendering_per_distinct_model_reused_and_pruned(tmp_path, monkeypatch):
    """A scenario other than the default is rendered once per distinct content into the
    cache and reused; many distinct models (a stability map's points) leave at most
    `sdf.KEEP` renderings, not one folder per point."""
    monkeypatch.setenv("DRAKE_LAUNCH_CACHE", str(tmp_path))
    monkeypatch.setattr(sdf, "GRACE_S", 0.0)
    a = make_launch_diagram(make_scenario("ship.hinge_height=6.5")).model_path.parent
    b = make_launch_diagram(make_scenario("ship.hinge_height=6.5")).model_path.parent
    assert a == b and a.parent == tmp_path / "models"
    for k in range(sdf.KEEP + 8):
        s = make_scenario(f"ship.hinge_height={5.0 + 0.05 * k}")
        sdf.model_directory(s, make_layout(s))
    folders = [p for p in (tmp_path / "models").iterdir()]
    assert len(folders) == sdf.KEEP  # the KEEP most recent; no temporary leftovers
    # A default-geometry scenario still loads models/ itself, writing nothing.
    assert make_launch_diagram(make_scenario()).model_path.parent == sdf.models_dir()


def test_prune_skips_a_rendering_another_process_removes_meanwhile(tmp_path, monkeypatch):
    """Two sweep workers prune the same cache at once: a rendering the other one removes
    between our listing and our look at it is skipped, not a FileNotFoundError that fails
    the launch."""
    root = tmp_path / "models"
    old = time.time() - 3600.0
    folders = []
    for k in range(sdf.KEEP + 3):
        d = root / f"r{k:02d}"
        d.mkdir(parents=True)
        os.utime(d, (old + k, old + k))  # r00 the oldest
        folders.append(d)
    victim = folders[0]
    looks = {"n": 0}
    real_stat = Path.stat

    def stat(self, **kw):
        if self == victim:
            looks["n"] += 1
            if looks["n"] >= 2:  # the other worker removes it after our first look
                shutil.rmtree(victim, ignore_errors=True)
        return real_stat(self, **kw)

    monkeypatch.setattr(Path, "stat", stat)
    sdf._prune(root)
    monkeypatch.undo()
    assert looks["n"] >= 2  # the race was exercised
    assert sorted(p.name for p in root.iterdir()) == [p.name for p in folders[3:]]


def test_a_rendering_pruned_as_it_is_reused_is_rendered_again(tmp_path, monkeypatch):
    """Another process may prune a cached rendering between our finding it and our marking
    it used: it is then written again, and the folder returned holds the model."""
    monkeypatch.setenv("DRAKE_LAUNCH_CACHE", str(tmp_path))
    s = make_scenario("ship.hinge_height=6.5")
    target = sdf.model_directory(s, make_layout(s))
    real_utime = os.utime
    calls = []

    def utime(path, *a, **kw):
        calls.append(path)
        if len(calls) == 1:
            shutil.rmtree(path)
        return real_utime(path, *a, **kw)

    monkeypatch.setattr(sdf.os, "utime", utime)
    again = sdf.model_directory(s, make_layout(s))
    monkeypatch.undo()
    assert calls == [target] and again == target
    assert sdf.model_is_current(again, s, make_layout(s))
