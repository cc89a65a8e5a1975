"""`make_launch_diagram(scenario)`: the one function that builds the launch Diagram.

Plant (continuous, `time_step = 0`): the ship (welded to the world when
`ship.motion = fixed`), the ramp on the revolute `ramp_hinge` about +y_S (or welded at
`ramp.lock_angle_deg`), the pontoon welded under the ramp, and the module as a free body.
Gravity comes from the plant. Each physical effect is one LeafSystem whose `wrenches`
(the numbers of its `spatial_force`) join the others in `WrenchSum`, which feeds the
plant's `applied_spatial_force` input with the net spatial force on each body and the
added-mass solve with the same numbers:

    waves ─► wetted_surface ─► hydrostatics ─┐
                    ├────────► panel_drag ────┤
                    └────────► slamming ──────┤
    plant ─► node_contact ────────────────────┼─► wrench_sum ─► plant
    plant ─► ramp_stop ───────────────────────┘       └──► added_mass ─► plant
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    ExternallyAppliedSpatialForceMultiplexer,
)
from pydrake.systems.framework import DiagramBuilder

from drake_launch.contact.node_contact import NodeContact
from drake_launch.contact.nodes import ContactLaw, ContactPair, NodeSet, Patch
from drake_launch.contact.ramp_stop import RampStop
from drake_launch.contact.release_hook import ReleaseHook
from drake_launch.hydro.added_mass import AddedMass
from drake_launch.hydro.bodies import HydroBody
from drake_launch.hydro.drag import PanelDrag
from drake_launch.hydro.hydrostatics import Hydrostatics
from drake_launch.hydro.linear_damping import LinearDamping
from drake_launch.hydro.reference import added_mass_hulls
from drake_launch.hydro.slamming import Slamming
from drake_launch.hydro.wetted import WettedSurface
from drake_launch.plant import sdf
from drake_launch.plant.layout import Layout, X_WS_at_rest, initial_module_pose, make_layout
from drake_launch.plant.wrench_sum import WrenchSum
from drake_launch.scenario.schema import Scenario
from drake_launch.ship.motion import ShipMotion
from drake_launch.ship.rao import read_rao_table
from drake_launch.sim.recorder import LaunchRecorder
from drake_launch.waves import sea_states
from drake_launch.waves.field import WaveField
from drake_launch.waves.system import Waves
from drake_launch.wind.system import Wind


@dataclasses.dataclass
class LaunchDiagram:
    """The built Diagram with handles to what a user or a test needs."""

    scenario: Scenario
    layout: Layout
    diagram: object
    plant: object
    scene_graph: object
    bodies: dict  # name -> RigidBody (ship, ramp, pontoon, module)
    hinge: object  # RevoluteJoint, or None when the ramp is locked
    systems: dict  # name -> LeafSystem (waves, wetted_surface, hydrostatics, ...)
    model_path: Path
    wave_field: WaveField
    ship_motion: object = None  # ShipMotion when the ship's motion is prescribed

    def body_index(self, name: str) -> int:
        return int(self.bodies[name].index())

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
            X, V, _ = self.ship_motion.state(0.0)
            return X, V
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
            self.hinge.set_angle(pc, math.radians(s.initial.ramp_angle_deg))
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

    def ramp_angle(self, plant_context) -> float:
        """θ [rad] of the ramp relative to the ship (CONVENTIONS.md)."""
        if self.hinge is not None:
            return self.hinge.get_angle(plant_context)
        return math.radians(self.scenario.ramp.lock_angle_deg)


#: Natural frequency of the module held on its hook (critically damped).
HOOK_HZ = 5.0


def wave_field_for(s: Scenario) -> WaveField:
    """The scenario's sea (`waves/sea_states.py`); still water unless `effects.waves`."""
    env = s.environment
    depth = env.water_depth if env.water_depth is not None else math.inf
    kw = dict(depth=depth, rho=env.water_density, g=env.gravity, ramp_time=s.waves.ramp_time)
    if not s.effects.waves:
        return WaveField.still(rho=env.water_density, g=env.gravity, depth=depth)
    w = s.waves
    if w.sea == "regular":
        r = w.regular
        if r.height == 0.0:
            return WaveField.still(rho=env.water_density, g=env.gravity, depth=depth)
        comps = sea_states.regular_components(r.height, r.period, r.phase_shift,
                                              r.direction_deg)
    elif w.sea == "spectrum":
        sp = w.spectrum
        comps = sea_states.spectrum_components(
            sp.kind, sp.hs, sp.tp, sp.gamma, sp.direction_deg, sp.spreading_s, sp.components,
            sp.directions, sp.f_min_factor, sp.f_max_factor, s.seed)
    elif w.sea == "table":
        comps = sea_states.table_components(w.table)
    else:
        comps = sea_states.record_components(w.record, w.record_direction_deg,
                                             w.record_components)
    return WaveField(*comps, **kw)


def _model_directory(s: Scenario, layout: Layout) -> Path:
    """models/ when it is this scenario's rendering, else a fresh temporary folder."""
    d = sdf.models_dir()
    if sdf.model_is_current(d, s, layout):
        return d
    tmp = Path(tempfile.mkdtemp(prefix="drake_launch_model_"))
    sdf.write_model(tmp, s, layout)
    return tmp


def contact_pairs(layout: Layout, s: Scenario, module_i: int, ramp_i: int, ship_i: int):
    """The four node/patch pairs: module nodes on ramp and ship decks; ramp end edge and
    ship deck edge (at the hinge) against the module's bottom face."""
    c, r, sh = s.contact, s.ramp, s.ship
    I3 = np.eye(3)
    ramp_deck = Patch("ramp_deck", ramp_i, I3, np.zeros(3), (0.0, r.length),
                      (-r.breadth / 2, r.breadth / 2), c.depth_limit)
    ship_deck = Patch("ship_deck", ship_i, I3, np.zeros(3), (-sh.stern_length, 0.0),
                      (-sh.beam / 2, sh.beam / 2), c.depth_limit)
    # Module bottom face: z_P = -z_M (outward), so P = M rotated by pi about x_M.
    module_bottom = Patch("module_bottom", module_i,
                          RotationMatrix.MakeXRotation(math.pi).matrix(),
                          np.array([0.0, 0.0, layout.module_bottom_z]), layout.module_x_range,
                          (-layout.module_y_half, layout.module_y_half), c.depth_limit)
    nodes = NodeSet("module_bottom_nodes", module_i, layout.module_bottom_nodes_M)
    ramp_edge = NodeSet("ramp_end_edge", ramp_i, layout.ramp_edge_nodes_R)
    deck_edge = NodeSet("deck_edge", ship_i, layout.deck_edge_nodes_S)
    return [
        ContactPair(nodes, ramp_deck),
        ContactPair(nodes, ship_deck),
        ContactPair(ramp_edge, module_bottom),
        ContactPair(deck_edge, module_bottom),
    ]


def make_launch_diagram(s: Scenario, extra_forces=()) -> LaunchDiagram:
    """Build the launch Diagram for scenario ``s`` (see the module docstring).

    Args:
        s: the scenario.
        extra_forces: callables ``f(builder, plant, bodies) -> system`` adding a system
            whose `spatial_force` output (or `wrenches`, if it declares its outputs with
            `ports.declare_force_outputs`) joins the others (a test load, a user's own
            force); ``bodies`` maps body names to the plant's bodies.
    """
    layout = make_layout(s)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -s.environment.gravity])
    model_dir = _model_directory(s, layout)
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

    idx = {n: int(b.index()) for n, b in bodies.items()}
    field = wave_field_for(s)
    ship_motion = None
    if not ship_held and s.ship.motion in ("fixed", "rao"):
        rao = read_rao_table(s.ship.rao_table) if s.ship.motion == "rao" else None
        ship_motion = ShipMotion(field, rao, s.ship.rao_origin, X_WS_at_rest(s),
                                 s.ship.forward_speed)
    systems = {}
    forces = []
    systems["waves"] = Waves.AddToBuilder(builder, field)
    env = s.environment
    if s.effects.hydrostatics or s.effects.drag:
        hydro_bodies = [
            HydroBody("module", idx["module"], layout.module_hull, 1.0,
                      s.module.friction_drag_coefficient, s.module.pressure_drag_coefficient),
        ] if s.module.present else []
        if s.ship.motion == "free":
            # Same drag coefficients as the module's: a blunt hull of the same make.
            hydro_bodies.append(HydroBody("ship", idx["ship"], layout.ship_hull, 1.0,
                                          s.module.friction_drag_coefficient,
                                          s.module.pressure_drag_coefficient))
        hydro_bodies += [
            HydroBody("pontoon", idx["pontoon"], layout.pontoon_hull, 1.0,
                      s.pontoon.friction_drag_coefficient,
                      s.pontoon.pressure_drag_coefficient),
            HydroBody("ramp_structure", idx["ramp"], layout.ramp_structure,
                      layout.structure_fraction, s.ramp.friction_drag_coefficient,
                      s.ramp.pressure_drag_coefficient),
        ]
        wetted = WettedSurface.AddToBuilder(builder, plant, systems["waves"], hydro_bodies)
        systems["wetted_surface"] = wetted
        if s.effects.hydrostatics:
            systems["hydrostatics"] = Hydrostatics.AddToBuilder(
                builder, wetted, systems["waves"], env.water_density, env.gravity)
            forces.append(systems["hydrostatics"])
        if s.effects.drag:
            systems["panel_drag"] = PanelDrag.AddToBuilder(
                builder, plant, wetted, systems["waves"], env.water_density)
            forces.append(systems["panel_drag"])
    if s.effects.contact and s.module.present:
        c = s.contact
        law = ContactLaw(c.stiffness, c.max_force, c.damping, c.friction,
                         c.regularisation_speed)
        pairs = contact_pairs(layout, s, idx["module"], idx["ramp"], idx["ship"])
        systems["node_contact"] = NodeContact.AddToBuilder(
            builder, plant, pairs, law, idx["module"], idx["ramp"], idx["ship"])
        forces.append(systems["node_contact"])
    if hinge is not None:
        systems["ramp_stop"] = RampStop.AddToBuilder(
            builder, plant, hinge, idx["ramp"], idx["ship"],
            math.radians(s.ramp.min_angle_deg), math.radians(s.ramp.max_angle_deg),
            s.ramp.stop_stiffness, s.ramp.stop_damping)
        forces.append(systems["ramp_stop"])
    am_hulls = []
    if (s.effects.added_mass or s.effects.slamming) and "wetted_surface" in systems:
        am_hulls = added_mass_hulls(s, layout, systems["wetted_surface"].bodies)
    if s.effects.slamming and am_hulls:
        systems["slamming"] = Slamming.AddToBuilder(
            builder, plant, systems["waves"], systems["wetted_surface"], am_hulls)
        forces.append(systems["slamming"])
    if s.effects.wind and s.module.present and "wetted_surface" in systems:
        systems["wind"] = Wind.AddToBuilder(builder, plant, systems["wetted_surface"], "module",
                                            s.wind)
        forces.append(systems["wind"])
    mi = s.initial.module
    if s.module.present and mi.release_time > 0.0 and mi.placement != "pose":
        # Hook from the module's trailing-end keel point to where it sits at t = 0 on its
        # carrier; 5 Hz, critically damped hold of the module's mass.
        carrier = bodies["ramp"] if mi.placement == "on_ramp" else bodies["ship"]
        p_MH = np.array([layout.module_x_range[0], 0.0, layout.module_bottom_z])
        # The anchor is fixed on the carrier: relative poses at rest are those at t = 0.
        X_WC = X_WS_at_rest(s)
        if mi.placement == "on_ramp":
            theta = s.ramp.lock_angle_deg if s.ramp.lock_angle_deg is not None \
                else s.initial.ramp_angle_deg
            X_WC = X_WC @ RigidTransform(RotationMatrix.MakeYRotation(math.radians(theta)),
                                         np.zeros(3))
        p_CA = X_WC.inverse().multiply(initial_module_pose(s, layout).multiply(p_MH))
        wn = 2 * math.pi * HOOK_HZ
        # Pre-stretch the wire by the along-slope weight so that the module starts at rest
        # (friction is regularised to zero at rest): anchor up-slope by M g sin θ / k.
        theta = math.atan2(-X_WC.rotation().matrix()[2, 0], X_WC.rotation().matrix()[0, 0])
        p_CA = p_CA - np.array([math.sin(theta) * s.environment.gravity / wn**2, 0.0, 0.0])
        systems["release_hook"] = ReleaseHook.AddToBuilder(
            builder, plant, bodies["module"], carrier, p_MH, p_CA, mi.release_time,
            s.module.mass * wn * wn, 2 * s.module.mass * wn)
        forces.append(systems["release_hook"])
    if s.ship.motion == "free":
        d = s.ship.linear_damping
        systems["ship_damping"] = LinearDamping.AddToBuilder(
            builder, plant, bodies["ship"], (d[0], d[1], d[2]), (d[3], d[4], d[5]),
            name="ship_damping")
        forces.append(systems["ship_damping"])
    for make in extra_forces:
        extra = make(builder, plant, bodies)
        systems[extra.get_name()] = extra
        forces.append(extra)
    # The package's force systems reach the plant through one per-body sum of their
    # `wrenches`; forces that come only as lists (a user's own) join it in a multiplexer.
    with_rows = [f for f in forces if hasattr(f, "wrench_body_indices")]
    others = [f for f in forces if not hasattr(f, "wrench_body_indices")]
    wrench_sum = None
    if forces:
        to_plant = [f.GetOutputPort("spatial_force") for f in others]
        if with_rows:
            wrench_sum = WrenchSum.AddToBuilder(builder, with_rows)
            systems["wrench_sum"] = wrench_sum
            to_plant.insert(0, wrench_sum.GetOutputPort("spatial_force"))
        if len(to_plant) == 1:
            builder.Connect(to_plant[0], plant.get_applied_spatial_force_input_port())
        else:
            mux = builder.AddNamedSystem(
                "force_multiplexer", ExternallyAppliedSpatialForceMultiplexer(len(to_plant)))
            for i, port in enumerate(to_plant):
                builder.Connect(port, mux.get_input_port(i))
            builder.Connect(mux.get_output_port(), plant.get_applied_spatial_force_input_port())
            systems["force_multiplexer"] = mux
    # Outside `if forces`: a prescribed ship must be held on its path even with every
    # force switched off.
    prescribed = None
    if ship_motion is not None:
        prescribed = (bodies["ship"], ship_motion, s.ship.tracking_frequency)
    hulls = am_hulls if s.effects.added_mass else []
    if hulls or prescribed is not None:
        systems["added_mass"] = AddedMass.AddToBuilder(
            builder, plant, wrench_sum, others, systems.get("wetted_surface"), hulls,
            prescribed, systems["waves"])
    diagnostics = {}
    if "node_contact" in systems:
        diagnostics["contact_summary"] = systems["node_contact"].GetOutputPort("contact_summary")
    if "ramp_stop" in systems:
        diagnostics["stop_torque"] = systems["ramp_stop"].GetOutputPort("stop_torque")
    if "wetted_surface" in systems:
        diagnostics["wetted_area"] = systems["wetted_surface"].GetOutputPort("wetted_area")
    for name in ("hydrostatics", "panel_drag"):
        if name in systems:
            diagnostics[f"{name}_wrenches"] = systems[name].GetOutputPort("wrenches")
    if "added_mass" in systems:
        diagnostics["added_mass"] = systems["added_mass"].GetOutputPort("added_mass")
    if "slamming" in systems:
        diagnostics["wetted_area_rate"] = systems["slamming"].GetOutputPort("wetted_area_rate")
        diagnostics["slamming_wrench"] = systems["slamming"].GetOutputPort("wrenches")
    recorder = builder.AddNamedSystem("recorder", LaunchRecorder(
        plant.num_multibody_states(), {k: p.size() for k, p in diagnostics.items()}))
    builder.Connect(plant.get_state_output_port(), recorder.GetInputPort("state"))
    builder.Connect(plant.get_body_spatial_accelerations_output_port(),
                    recorder.GetInputPort("body_spatial_accelerations"))
    for k, port in diagnostics.items():
        builder.Connect(port, recorder.GetInputPort(k))
    systems["recorder"] = recorder
    diagram = builder.Build()
    diagram.set_name("drake_launch")
    recorder.bind(diagram, plant)
    return LaunchDiagram(
        scenario=s, layout=layout, diagram=diagram, plant=plant, scene_graph=scene_graph,
        bodies=bodies, hinge=hinge, systems=systems, model_path=model_dir / sdf.MODEL_FILE,
        wave_field=field, ship_motion=ship_motion,
    )
