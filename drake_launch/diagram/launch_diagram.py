"""`make_launch_diagram(scenario)`: the one function that builds the launch Diagram.

It assembles and computes nothing itself: the plant (`model.plant.build_plant`), then each
effect of `effects.EFFECTS` that its ``from_scenario`` finds present, the per-body wrench
sum of the force systems (`forces.wrench_sum.WrenchSum`, feeding the plant's
`applied_spatial_force` input only when there is no added-mass solve), the added-mass solve
(`hydro.added_mass.AddedMass`, on the plant's `applied_generalized_force` input: its τ
carries every force, so the plant is not handed the wrenches twice) and the recorder:

    waves ─► wetted_surface ─► hydrostatics, panel_drag, slamming, wind ─┐
    plant ─► node_contact, ramp_stop, release_hook, ship_damping ────────┴─► wrench_sum
    wrench_sum ─► added_mass ─► plant (τ)   (no added mass: wrench_sum ─► plant)
    every system's records ─► recorder
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForceMultiplexer
from pydrake.systems.framework import DiagramBuilder

from drake_launch.diagram.effects import EFFECTS
from drake_launch.diagram.inputs import check_inputs
from drake_launch.diagram.recorder import LaunchRecorder
from drake_launch.forces.wrench_sum import WrenchSum
from drake_launch.hydro.added_mass import AddedMass
from drake_launch.model.kinematics import ramp_angle
from drake_launch.model.layout import X_WS_at_rest, initial_module_pose
from drake_launch.model.plant import PlantModel, build_plant
from drake_launch.scenario.schema import Scenario


@dataclasses.dataclass
class LaunchDiagram:
    """The built Diagram with handles to what a user or a test needs."""

    model: PlantModel  # the plant, its bodies and the scenario's geometry
    diagram: object
    systems: dict  # name -> LeafSystem (waves, wetted_surface, hydrostatics, ...)
    force_ports: tuple = ()  # the `spatial_force` outputs of all forces (wrench sum first)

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
    def ship_motion(self):
        """The ship's prescribed motion (`ship.motion.ShipMotion`), or None."""
        am = self.systems.get("added_mass")
        return am.prescribed[1] if am is not None and am.prescribed is not None else None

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


def _connect_forces(builder, plant, forces, to_plant: bool):
    """Sum the force systems' `wrenches` per body in one `WrenchSum`; forces that come only
    as `spatial_force` lists (a user's own) stay lists. With ``to_plant`` (no added-mass
    solve, which otherwise hands the plant every force through τ) both feed the plant's
    `applied_spatial_force`, through a multiplexer if more than one. Returns (wrench_sum or
    None, the list-only systems, the multiplexer or None, the `spatial_force` ports of
    all forces)."""
    with_rows = [f for f in forces if hasattr(f, "wrench_body_indices")]
    others = [f for f in forces if not hasattr(f, "wrench_body_indices")]
    ports = [f.GetOutputPort("spatial_force") for f in others]
    wrench_sum = WrenchSum.AddToBuilder(builder, with_rows) if with_rows else None
    if wrench_sum is not None:
        ports.insert(0, wrench_sum.GetOutputPort("spatial_force"))
    mux = None
    if not ports or not to_plant:
        return wrench_sum, others, mux, tuple(ports)
    if len(ports) == 1:
        builder.Connect(ports[0], plant.get_applied_spatial_force_input_port())
    else:
        mux = builder.AddNamedSystem(
            "force_multiplexer", ExternallyAppliedSpatialForceMultiplexer(len(ports)))
        for i, port in enumerate(ports):
            builder.Connect(port, mux.get_input_port(i))
        builder.Connect(mux.get_output_port(), plant.get_applied_spatial_force_input_port())
    return wrench_sum, others, mux, tuple(ports)


def make_launch_diagram(s: Scenario, extra_forces=(), effects=EFFECTS,
                        record: bool = True) -> LaunchDiagram:
    """Build the launch Diagram for scenario ``s`` (see the module docstring).

    Args:
        s: the scenario.
        extra_forces: callables ``f(builder, plant, bodies) -> system`` adding a system
            whose `spatial_force` output (or `wrenches`, if it declares its outputs with
            `forces.ports.declare_force_outputs`) joins the others (a test load, a user's
            own force); ``bodies`` maps body names to the plant's bodies.
        effects: the effect classes to add, in order (`forces/effect.py`); a user's own
            effect joins as ``EFFECTS + (MyEffect,)``.
        record: add the recorder (`run_launch` needs it; a linearisation does not want
            its one constant state, `recorder.py`).
    """
    check_inputs(s)  # the files it points at (tables, records, meshes), read and checked
    builder = DiagramBuilder()
    model = build_plant(builder, s)
    plant = model.plant
    systems = {}
    for effect in effects:
        spec = effect.from_scenario(s, model)
        if spec is not None:
            upstream = {name: systems[name] for name in effect.UPSTREAM}
            systems[effect.NAME] = effect.AddToBuilder(builder, plant, spec, **upstream)
    for make in extra_forces:
        extra = make(builder, plant, model.bodies)
        systems[extra.get_name()] = extra
    forces = [f for f in systems.values()
              if hasattr(f, "wrench_body_indices") or f.HasOutputPort("spatial_force")]
    # Outside `if forces`: a prescribed ship must be held on its path with every force off.
    spec = AddedMass.from_scenario(s, model)
    wrench_sum, others, mux, force_ports = _connect_forces(builder, plant, forces,
                                                           to_plant=spec is None)
    for sys_ in (wrench_sum, mux):
        if sys_ is not None:
            systems[sys_.get_name()] = sys_
    if spec is not None:
        systems[AddedMass.NAME] = AddedMass.AddToBuilder(
            builder, plant, spec, wrench_sum, others, systems.get("wetted_surface"),
            systems["waves"])
    if record:
        systems[LaunchRecorder.NAME] = LaunchRecorder.AddToBuilder(builder, plant, systems)
    diagram = builder.Build()
    diagram.set_name("drake_launch")
    return LaunchDiagram(model=model, diagram=diagram, systems=systems,
                         force_ports=force_ports)
