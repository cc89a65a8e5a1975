"""SDFormat model of ship, ramp (with its pontoon welded under it) and module.

`render_sdf(scenario, layout)` gives the model as SDFormat text and `mesh_objs(layout)` the
hull meshes as OBJ text (made with trimesh); `write_model(dir, ...)` puts them in a folder
with a `package.xml` so that Drake's Parser resolves `package://drake_launch_models/...`
URIs. The top-level `models/` folder holds the rendering of the default scenario (a test
keeps it current). `model_directory(scenario, layout)` gives the folder a Diagram loads:
`models/` when it is that rendering, else one rendering per distinct content in the cache
(`drake_launch.cache`, folder `models/<content hash>`), reused by every build of the same
model and pruned to the `KEEP` most recently used.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import stat
import tempfile
import time
from pathlib import Path

import numpy as np

from drake_launch.cache import cache_dir
from drake_launch.errors import DrakeLaunchError
from drake_launch.model.layout import Layout, ship_mass_properties
from drake_launch.scenario.schema import Scenario

PACKAGE = "drake_launch_models"
MODEL_FILE = "launch_system.sdf"

PACKAGE_XML = f"""<?xml version="1.0"?>
<package format="2">
  <name>{PACKAGE}</name>
  <version>0.1.0</version>
  <description>SDFormat model and hull meshes of the drake-launch system
  (ship stern, ramp with pontoon, lifesaving module).</description>
  <maintainer email="drake-launch@example.org">drake-launch</maintainer>
  <license>BSD-3-Clause</license>
</package>
"""

MESHES = {
    "module": "module_hull.obj",
    "pontoon": "pontoon_hull.obj",
    "ramp": "ramp_structure.obj",
    "ship": "ship_stern.obj",
}


def models_dir() -> Path:
    """The `models/` folder: next to the package in a checkout, or the installed data package."""
    here = Path(__file__).resolve().parents[2] / "models"
    if here.is_dir():
        return here
    import importlib.util

    # A data folder without __init__.py is a namespace package: its folder is the first
    # search location (importlib.resources.files would give a MultiplexedPath).
    spec = importlib.util.find_spec(PACKAGE)
    locations = list(spec.submodule_search_locations or []) if spec is not None else []
    if not locations:
        raise DrakeLaunchError(f"the model data package '{PACKAGE}' is not installed with "
                               "drake_launch: reinstall the package")
    return Path(locations[0])


def _f(x: float) -> str:
    return f"{x:.10g}"


def _vec(v) -> str:
    return " ".join(_f(float(x)) for x in v)


def _inertial(mass, com, inertia) -> str:
    ixx, iyy, izz = inertia
    return f"""      <inertial>
        <pose>{_vec(com)} 0 0 0</pose>
        <mass>{_f(mass)}</mass>
        <inertia>
          <ixx>{_f(ixx)}</ixx><iyy>{_f(iyy)}</iyy><izz>{_f(izz)}</izz>
          <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz>
        </inertia>
      </inertial>"""


def _visual(name, mesh_file, rgba) -> str:
    return f"""      <visual name="{name}_visual">
        <geometry><mesh><uri>package://{PACKAGE}/meshes/{mesh_file}</uri></mesh></geometry>
        <material><diffuse>{rgba}</diffuse></material>
      </visual>"""


def render_sdf(s: Scenario, layout: Layout) -> str:
    """SDFormat 1.9 text of the launch system for scenario ``s``."""
    r, p, m, sh = s.ramp, s.pontoon, s.module, s.ship
    h = sh.hinge_height
    lo, hi = math.radians(r.min_angle_deg), math.radians(r.max_angle_deg)
    X_RP = layout.X_RP.translation()
    mass_ship, ship_com = ship_mass_properties(s, layout)
    k = np.asarray(sh.radii_of_gyration, float)
    ship_I = mass_ship * k**2
    module = ""
    if m.present:
        module = f"""    <link name="module">
      <pose>0 0 0 0 0 0</pose>
{_inertial(m.mass, m.center_of_mass, m.inertia)}
{_visual("module", MESHES["module"], "1.0 0.35 0.0 1")}
    </link>
"""
    if r.lock_angle_deg is None:
        hinge = f"""    <joint name="ramp_hinge" type="revolute">
      <parent>ship</parent>
      <child>ramp</child>
      <pose relative_to="ramp">0 0 0 0 0 0</pose>
      <axis>
        <xyz expressed_in="ship">0 1 0</xyz>
        <limit><lower>{_f(lo)}</lower><upper>{_f(hi)}</upper></limit>
        <dynamics><damping>{_f(r.hinge_damping)}</damping></dynamics>
      </axis>
    </joint>"""
        ramp_pose = f"0 0 {_f(h)} 0 0 0"
    else:
        hinge = """    <joint name="ramp_lock" type="fixed">
      <parent>ship</parent>
      <child>ramp</child>
    </joint>"""
        ramp_pose = f"0 0 {_f(h)} 0 {_f(math.radians(r.lock_angle_deg))} 0"
    return f"""<?xml version="1.0"?>
<!-- drake-launch model (ship stern, ramp + pontoon, module). Rendered by drake_launch/model/sdf.py;
     frames as in CONVENTIONS.md. Do not edit: change the scenario instead. -->
<sdf version="1.9">
  <model name="launch_system">
    <link name="ship">
      <pose>0 0 {_f(h)} 0 0 0</pose>
{_inertial(mass_ship, ship_com, ship_I)}
{_visual("ship", MESHES["ship"], "0.55 0.55 0.6 1")}
    </link>
    <link name="ramp">
      <pose>{ramp_pose}</pose>
{_inertial(r.mass, layout.ramp_com_R, r.inertia)}
{_visual("ramp", MESHES["ramp"], "0.8 0.45 0.1 1")}
    </link>
    <link name="pontoon">
      <pose relative_to="ramp">{_vec(X_RP)} 0 0 0</pose>
{_inertial(p.mass, [0, 0, 0], p.inertia)}
{_visual("pontoon", MESHES["pontoon"], "0.9 0.8 0.1 1")}
    </link>
{module}{hinge}
    <joint name="pontoon_weld" type="fixed">
      <parent>ramp</parent>
      <child>pontoon</child>
    </joint>
  </model>
</sdf>
"""


def mesh_objs(layout: Layout) -> dict[str, str]:
    """OBJ text of each hull, exported with trimesh."""
    hulls = {
        "module": layout.module_hull,
        "pontoon": layout.pontoon_hull,
        "ramp": layout.ramp_structure,
        "ship": layout.ship_hull,
    }
    out = {}
    for key, hull in hulls.items():
        out[MESHES[key]] = hull.to_trimesh().export(file_type="obj", include_normals=False)
    return out


def rendering(s: Scenario, layout: Layout) -> dict[str, str]:
    """Relative path → text of every file of the model folder of ``s``."""
    files = {"package.xml": PACKAGE_XML, MODEL_FILE: render_sdf(s, layout)}
    files.update({f"meshes/{name}": text for name, text in mesh_objs(layout).items()})
    return files


def _write_files(directory: Path, files: dict[str, str]) -> None:
    d = Path(directory)
    (d / "meshes").mkdir(parents=True, exist_ok=True)
    for rel, text in files.items():
        (d / rel).write_text(text)


def write_model(directory: Path, s: Scenario, layout: Layout) -> Path:
    """Write package.xml, the SDF and the OBJ meshes into ``directory``; return the SDF path."""
    _write_files(directory, rendering(s, layout))
    return Path(directory) / MODEL_FILE


def _is_rendering(directory: Path, files: dict[str, str]) -> bool:
    d = Path(directory)
    try:
        return all((d / rel).read_text() == text for rel, text in files.items())
    except OSError:
        return False


def model_is_current(directory: Path, s: Scenario, layout: Layout) -> bool:
    """True when ``directory`` holds exactly what `write_model` would write."""
    return _is_rendering(directory, rendering(s, layout))


#: Renderings kept in the cache (the most recently used); older ones are removed.
KEEP = 16
#: A rendering used within this many seconds is never removed: another process may have
#: just been handed it and be parsing it (which takes milliseconds).
GRACE_S = 5.0


def _mtime(p: Path) -> float | None:
    """``p``'s modification time, or None when it is not a folder (or is gone)."""
    try:
        st = p.stat()
    except FileNotFoundError:
        return None
    return st.st_mtime if stat.S_ISDIR(st.st_mode) else None


def _prune(root: Path, keep: int = KEEP) -> None:
    """Remove all but the ``keep`` most recently used renderings of ``root``, sparing any
    used within `GRACE_S`. Other processes (a sweep's workers) prune the same folder at
    the same time: an entry that vanishes between the listing and a look at it is
    skipped, and its time is read again just before it is removed (it may just have been
    handed out)."""
    stamped = [(t, p) for p in root.iterdir() if not p.name.startswith(".")
               if (t := _mtime(p)) is not None]
    stamped.sort(reverse=True)
    now = time.time()
    for _, p in stamped[keep:]:
        t = _mtime(p)
        if t is not None and now - t > GRACE_S:
            shutil.rmtree(p, ignore_errors=True)


def model_directory(s: Scenario, layout: Layout) -> Path:
    """The folder holding the model of ``s``: `models/` when it is this scenario's
    rendering, else the cached rendering of the same content (written once, atomically:
    into a temporary sibling, then renamed)."""
    files = rendering(s, layout)
    here = models_dir()
    if _is_rendering(here, files):
        return here
    digest = hashlib.sha256()
    for rel in sorted(files):
        digest.update(rel.encode() + b"\0" + files[rel].encode() + b"\0")
    root = cache_dir("models")
    target = root / digest.hexdigest()[:20]
    if (target / MODEL_FILE).is_file():
        try:
            os.utime(target)  # most recently used
            return target
        except FileNotFoundError:  # pruned by another process just now: render it again
            pass
    tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=root))
    try:
        _write_files(tmp, files)
        try:
            os.rename(tmp, target)
        except OSError:  # another process rendered the same model meanwhile
            if not (target / MODEL_FILE).is_file():
                raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    _prune(root)
    return target
