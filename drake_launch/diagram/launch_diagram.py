"""`make_launch_diagram(scenario)`: the one function that builds the launch Diagram.

It assembles and computes nothing itself: the plant (`model.plant.build_plant`), the sea
(`waves.system.Waves`), one force host (`diagram.hull_forces.HullForces`) holding every
effect of `effects.EFFECTS` that its ``from_scenario`` finds present and the inertia
solve (`hydro.added_mass.AddedMass`, when there is added mass or a prescribed ship), and
the recorder:

    plant.state, waves ─► hull_forces (every effect, the per-body sum, the solve) ─► plant
        (its τ on `applied_generalized_force` with a solve; else its `spatial_force`)
    hull_forces' records, plant ─► recorder

Users' own LeafSystems (``extra_forces``) feed the host (their `wrenches` or lists).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForceMultiplexer
from pydrake.systems.framework import DiagramBuilder

from drake_launch.diagram.effects import EFFECTS
from drake_launch.diagram.hull_forces import HullForces
from drake_launch.diagram.inputs import check_inputs
from drake_launch.diagram.recorder import LaunchRecorder
from drake_launch.hydro.added_mass import AddedMass
from drake_launch.model.kinematics import ramp_angle
from drake_launch.model.layout import X_WS_at_rest, initial_module_pose
from drake_launch.model.plant import PlantModel, build_plant
from drake_launch.scenario.schema import Scenario
from drake_launch.waves.system import Waves


@dataclasses.dataclass
class LaunchDiagram:
    """The built Diagram with handles to what a user or a test needs."""

    model: PlantModel  # the plant, its bodies and the scenario's geometry
    diagram: object
    systems: dict  # name -> LeafSystem (waves, hull_forces, recorder, users' own)
    effects: dict = dataclasses.field(default_factory=dict)  # name -> Effect (and the solve)
    force_ports: tuple = ()  # the `spatial_force` outputs of all forces (the host's first)

    scenario = property(lambda self: self.model.scenario)
    layout = property(lambda self: self.model.layout)
    plant = property(lambda self: self.model.plant)
    scene_graph = property(lambda self: self.model.scene_graph)
    bodies = property(lambda self: self.model.bodies)  # name -> RigidBody
    hinge = property(lambda self: self.model.hinge)  # RevoluteJoint, or None (locked)
    model_path = property(lambda self: self.model.model_path)

    @property
    def wave_field(self):
        return self.systems["waves"].field

    @property
    def forces(self) -> HullForces:
        """The force host (`diagram.hull_forces.HullForces`)."""
        return self.systems[HullForces.NAME]

    @property
    def ship_motion(self):
        """The ship's prescribed motion (`ship.motion.ShipMotion`), or None."""
        am = self.effects.get("added_mass")
        return am.prescribed[1] if am is not None and am.prescribed is not None else None

    def output(self, root_context, name: str):
        """The value of the force host's output ``name`` (e.g. ``"wetted_surface.wetted_area"``,
        ``"node_contact.wrenches"``, ``"spatial_force"``) at ``root_context``."""
        host = self.forces
        return host.GetOutputPort(name).Eval(host.GetMyContextFromRoot(root_context))

    def result(self, root_context, effect: str):
        """Effect ``effect``'s result (e.g. the ``WettedState`` of ``"wetted_surface"``,
        the `ContactResult` of ``"node_contact"``) at ``root_context``."""
        host = self.forces
        return host.evaluate(host.GetMyContextFromRoot(root_context)).ev.results[effect]

    def body_index(self, name: str) -> int:
        return self.model.index(name)

    def plant_context(self, root_context):
        return self.plant.GetMyContextFromRoot(root_context)

    def create_context(self):
        """A Diagram context holding the scenario's initial state."""
        context = self.diagram.CreateDefaultContext()
        self.set_initial_state(context)
        return context

    def initial_ship(self):
        """(X_WS, V_WS [ω; v]) of the ship at t = 0: on its prescribed path, or at rest."""
        if self.ship_motion is not None:
            state = self.ship_motion.state(0.0)
            return state.X_WS, state.V_WS
        return X_WS_at_rest(self.scenario), np.zeros(6)

    def set_initial_state(self, root_context):
        s = self.scenario
        pc = self.plant.GetMyMutableContextFromRoot(root_context)
        ship = self.bodies["ship"]
        X_WS, V_WS = self.initial_ship()
        if ship.is_floating_base_body():
            self.plant.SetFreeBodyPose(pc, ship, X_WS)
            self.plant.SetFreeBodySpatialVelocity(pc, ship, SpatialVelocity(V_WS))
        if self.hinge is not None:
            self.hinge.set_angle(pc, np.radians(s.initial.ramp_angle_deg))
            self.hinge.set_angular_rate(pc, s.initial.ramp_angular_velocity)
        if "module" not in self.bodies:
            return
        module = self.bodies["module"]
        X_WM = initial_module_pose(s, self.layout, X_WS)
        self.plant.SetFreeBodyPose(pc, module, X_WM)
        mi = s.initial.module
        # Resting on the ship or the ramp, the module starts with their motion: the
        # velocity of the carrying body's point at the module's origin.
        carrier = self.bodies["ramp"] if mi.placement == "on_ramp" else ship
        V_c = self.plant.EvalBodySpatialVelocityInWorld(pc, carrier)
        X_c = self.plant.EvalBodyPoseInWorld(pc, carrier)
        w_c = V_c.rotational()
        v_carry = V_c.translational() + np.cross(w_c, X_WM.translation() - X_c.translation())
        if mi.placement == "pose":
            w_c, v_carry = np.zeros(3), np.zeros(3)
        self.plant.SetFreeBodySpatialVelocity(
            pc, module, SpatialVelocity(w_c + np.asarray(mi.angular_velocity, float),
                                        v_carry + np.asarray(mi.velocity, float)))

    def applied_spatial_forces(self, root_context) -> list:
        """Every ExternallyAppliedSpatialForce of the force systems at ``root_context``
        (what the plant's `applied_spatial_force` would receive; with an added-mass solve
        the plant gets them through its τ instead)."""
        return [F for port in self.force_ports
                for F in port.Eval(port.get_system().GetMyContextFromRoot(root_context))]

    def ramp_angle(self, plant_context) -> float:
        """θ [rad] of the ramp relative to the ship (CONVENTIONS.md)."""
        return ramp_angle(self.model, plant_context)


def make_launch_diagram(s: Scenario, extra_forces=(), effects=EFFECTS,
                        record: bool = True) -> LaunchDiagram:
    """Build the launch Diagram for scenario ``s`` (see the module docstring).

    Args:
        s: the scenario.
        extra_forces: callables ``f(builder, plant, bodies) -> system`` adding a system
            whose `spatial_force` output (or `wrenches`, if it declares its outputs with
            `forces.ports.declare_force_outputs`) joins the others (a test load, a user's
            own force); ``bodies`` maps body names to the plant's bodies.
        effects: the effect classes to evaluate, in order (`forces/effect.py`); a user's
            own effect joins as ``EFFECTS + (MyEffect,)``.
        record: add the recorder (`run_launch` needs it; a linearisation does not want
            its one constant state, `recorder.py`).
    """
    check_inputs(s)  # the files it points at (tables, records, meshes), read and checked
    builder = DiagramBuilder()
    model = build_plant(builder, s)
    plant = model.plant
    waves = Waves.AddToBuilder(builder, plant, Waves.from_scenario(s, model))
    objects = {}
    for effect in effects:
        spec = effect.from_scenario(s, model)
        if spec is not None:
            upstream = {name: objects[name] for name in effect.UPSTREAM}
            objects[effect.NAME] = effect.build(spec, model, **upstream)
    # Outside any effect: a prescribed ship must be held on its path with every force off.
    spec = AddedMass.from_scenario(s, model)
    solve = AddedMass.build(spec, model) if spec is not None else None
    extras = [make(builder, plant, model.bodies) for make in extra_forces]
    host = HullForces.AddToBuilder(builder, plant, list(objects.values()), waves, solve,
                                   extras)
    systems = {Waves.NAME: waves, HullForces.NAME: host}
    systems.update({f.get_name(): f for f in extras})
    lists = [f.GetOutputPort("spatial_force") for f in extras
             if not hasattr(f, "wrench_body_indices")]
    force_ports = (host.get_spatial_force_output_port(), *lists)
    if solve is not None:
        objects[AddedMass.NAME] = solve
        builder.Connect(host.get_generalized_force_output_port(),
                        plant.get_applied_generalized_force_input_port())
    elif len(force_ports) == 1:
        builder.Connect(force_ports[0], plant.get_applied_spatial_force_input_port())
    else:
        mux = builder.AddNamedSystem(
            "force_multiplexer", ExternallyAppliedSpatialForceMultiplexer(len(force_ports)))
        for i, port in enumerate(force_ports):
            builder.Connect(port, mux.get_input_port(i))
        builder.Connect(mux.get_output_port(), plant.get_applied_spatial_force_input_port())
        systems["force_multiplexer"] = mux
    if record:
        systems[LaunchRecorder.NAME] = LaunchRecorder.AddToBuilder(builder, plant, host)
    diagram = builder.Build()
    diagram.set_name("drake_launch")
    return LaunchDiagram(model=model, diagram=diagram, systems=systems, effects=objects,
                         force_ports=force_ports)
