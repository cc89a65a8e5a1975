"""SDFormat model of ship, ramp (with its pontoon welded under it) and module.

`render_model(scenario, layout)` writes the model as SDFormat text plus the hull meshes as
OBJ files (made with trimesh); `write_model(dir, ...)` puts them in a folder with a
`package.xml` so that Drake's Parser resolves `package://drake_launch_models/...` URIs.
The top-level `models/` folder holds the rendering of the default scenario (a test keeps
it current); a scenario with other geometry is rendered to a temporary folder.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from drake_launch.plant.layout import Layout, ship_mass_properties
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
    import importlib.resources

    return Path(str(importlib.resources.files(PACKAGE)))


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
<!-- drake-launch model (ship stern, ramp + pontoon, module). Rendered by drake_launch/plant/sdf.py;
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


def write_model(directory: Path, s: Scenario, layout: Layout) -> Path:
    """Write package.xml, the SDF and the OBJ meshes into ``directory``; return the SDF path."""
    d = Path(directory)
    (d / "meshes").mkdir(parents=True, exist_ok=True)
    (d / "package.xml").write_text(PACKAGE_XML)
    for name, text in mesh_objs(layout).items():
        (d / "meshes" / name).write_text(text)
    path = d / MODEL_FILE
    path.write_text(render_sdf(s, layout))
    return path


def model_is_current(directory: Path, s: Scenario, layout: Layout) -> bool:
    """True when ``directory`` holds exactly what `write_model` would write."""
    d = Path(directory)
    try:
        if (d / "package.xml").read_text() != PACKAGE_XML:
            return False
        if (d / MODEL_FILE).read_text() != render_sdf(s, layout):
            return False
        return all((d / "meshes" / n).read_text() == t for n, t in mesh_objs(layout).items())
    except OSError:
        return False
