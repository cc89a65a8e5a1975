"""`build_plant(builder, scenario)`: the continuous MultibodyPlant of a scenario.

Bodies (SDFormat rendered by `sdf.py`, loaded through its `package.xml`): the ship
(welded to the world while it is held: `ship.motion = fixed` at zero speed, else a free
body), the ramp on the revolute `ramp_hinge` about +y_S (or welded at
`ramp.lock_angle_deg`), the pontoon welded under the ramp, and the module as a free body
(when `module.present`). Gravity (0, 0, −g) from the plant. Frames: CONVENTIONS.md.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path
from typing import TypeVar

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph

from drake_launch.model import sdf
from drake_launch.model.layout import Layout, X_WS_at_rest, initial_module_pose, make_layout
from drake_launch.scenario.schema import Scenario
from drake_launch.waves.field import WaveField
from drake_launch.waves.sea import wave_field_for

T = TypeVar("T")


@dataclasses.dataclass
class PlantModel:
    """The plant of a scenario and what the effects need to know about it.

    Attributes:
        scenario: the scenario.
        layout: its geometry (`layout.Layout`).
        plant, scene_graph: the finalized continuous MultibodyPlant and its SceneGraph.
        bodies: name → RigidBody ("ship", "ramp", "pontoon", and "module" when present).
        hinge: the RevoluteJoint `ramp_hinge`, or None when the ramp is locked.
        ship_held: the ship is welded to the world.
        model_path: the SDFormat file that was loaded.
        wave_field: the scenario's sea, made once per build (`wave_field`).

    What the layers above derive once per build and share between effects (the hulls'
    hydrodynamic models, `hydro.assembly.HullModels`) is kept with it by type
    (`derived`).
    """

    scenario: Scenario
    layout: Layout
    plant: object
    scene_graph: object
    bodies: dict
    hinge: object
    ship_held: bool
    model_path: Path
    _derived: dict = dataclasses.field(default_factory=dict, init=False, repr=False)

    def index(self, name: str) -> int:
        """BodyIndex (as int) of body ``name``."""
        return int(self.bodies[name].index())

    def has(self, name: str) -> bool:
        return name in self.bodies

    @functools.cached_property
    def wave_field(self) -> WaveField:
        """The scenario's sea (`waves.sea.wave_field_for`), made once per build: the waves'
        source, the prescribed ship and the diffraction force read the same field."""
        return wave_field_for(self.scenario)

    def derived(self, cls: type[T]) -> T:
        """The one ``cls(self)`` of this build, made at the first ask (e.g.
        `hydro.assembly.HullModels`): a higher layer's per-build object, kept here without
        the model knowing its type."""
        if cls not in self._derived:
            self._derived[cls] = cls(self)
        return self._derived[cls]


def build_plant(builder, s: Scenario) -> PlantModel:
    """Add the scenario's plant (and SceneGraph) to ``builder`` and finalize it."""
    layout = make_layout(s)
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -s.environment.gravity])
    model_dir = sdf.model_directory(s, layout)
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(model_dir / "package.xml"))
    (instance,) = parser.AddModels(str(model_dir / sdf.MODEL_FILE))
    names = ("ship", "ramp", "pontoon") + (("module",) if s.module.present else ())
    bodies = {n: plant.GetBodyByName(n, instance) for n in names}
    ship_held = s.ship.motion == "fixed" and s.ship.forward_speed == 0.0
    if ship_held:
        plant.WeldFrames(plant.world_frame(), bodies["ship"].body_frame(), X_WS_at_rest(s))
    hinge = None
    if s.ramp.lock_angle_deg is None:
        hinge = plant.GetJointByName("ramp_hinge", instance)
        hinge.set_default_angle(math.radians(s.initial.ramp_angle_deg))
    plant.Finalize()
    if s.module.present:
        plant.SetDefaultFloatingBaseBodyPose(bodies["module"], initial_module_pose(s, layout))
    return PlantModel(s, layout, plant, scene_graph, bodies, hinge, ship_held,
                      model_dir / sdf.MODEL_FILE)
