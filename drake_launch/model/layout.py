"""The launch system's geometry from a scenario: hulls, contact nodes and patches, poses.

All positions are in the frame of the body they belong to (CONVENTIONS.md): S ship,
R ramp, P pontoon, M module.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_launch.geometry.hull import HullMesh, load_hull_mesh, make_box_hull
from drake_launch.geometry.panels import immersed_volume
from drake_launch.scenario.mass import box_bounds
from drake_launch.scenario.schema import Scenario


@dataclasses.dataclass(frozen=True)
class Layout:
    """Geometry derived from a scenario (no Drake objects inside but poses)."""

    module_hull: HullMesh  # in M
    pontoon_hull: HullMesh  # in P
    ramp_structure: HullMesh  # in R
    ship_hull: HullMesh  # in S (drawing, deck extent)
    X_RP: RigidTransform  # pontoon frame in the ramp frame
    ramp_com_R: np.ndarray  # ramp centre of mass in R
    structure_fraction: float  # displacement fraction of the flooded ramp structure
    module_bottom_nodes_M: np.ndarray  # (n, 3)
    ramp_edge_nodes_R: np.ndarray  # (m, 3)
    deck_edge_nodes_S: np.ndarray  # (m, 3)
    module_bottom_z: float  # z_M of the module's bottom face
    module_x_range: tuple[float, float]
    module_y_half: float


def _hull(path: str, name: str, lo, hi, panel) -> HullMesh:
    if path:
        return load_hull_mesh(path, name)
    return make_box_hull(name, lo, hi, panel)


def make_layout(s: Scenario) -> Layout:
    m, p, r, sh, c = s.module, s.pontoon, s.ramp, s.ship, s.contact
    module_hull = _hull(m.hull_mesh, "module", *box_bounds(s, "module"), m.panel_size)
    pontoon_hull = _hull(p.hull_mesh, "pontoon", *box_bounds(s, "pontoon"), p.panel_size)
    ramp_structure = make_box_hull("ramp_structure", [0, -r.breadth / 2, -r.structure_depth],
                                   [r.length, r.breadth / 2, 0.0], r.panel_size)
    ship_hull = _hull(sh.hull_mesh, "ship", [-sh.stern_length, -sh.beam / 2,
                                             -(sh.hinge_height + sh.draught)],
                      [0.0, sh.beam / 2, 0.0], max(sh.beam, sh.stern_length) / 8)
    # Pontoon under the last ramp segment, its top against the structure's underside.
    x_p = r.length - p.end_offset - p.length / 2
    pb = pontoon_hull.bounds_B
    X_RP = RigidTransform([x_p, 0.0, -r.structure_depth - pb[1, 2]])
    steel_volume = r.mass / r.steel_density
    box_volume = r.length * r.breadth * r.structure_depth
    fraction = min(1.0, steel_volume / box_volume)

    mb = module_hull.bounds_B
    x0, x1 = float(mb[0, 0]), float(mb[1, 0])
    y_half = float(min(-mb[0, 1], mb[1, 1]))
    z_bottom = float(mb[0, 2])
    xs = np.linspace(x0 + c.node_end_inset, x1 - c.node_end_inset, c.nodes_along)
    if c.nodes_across == 1:
        ys = np.zeros(1)
    else:
        ys = np.linspace(-(y_half - c.node_side_inset), y_half - c.node_side_inset,
                         c.nodes_across)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    nodes = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z_bottom)], axis=1)
    ye = np.linspace(-c.edge_half_width, c.edge_half_width, c.edge_nodes)
    ramp_edge = np.stack([np.full_like(ye, r.length), ye, np.zeros_like(ye)], axis=1)
    deck_edge = np.stack([np.zeros_like(ye), ye, np.zeros_like(ye)], axis=1)
    return Layout(
        module_hull=module_hull,
        pontoon_hull=pontoon_hull,
        ramp_structure=ramp_structure,
        ship_hull=ship_hull,
        X_RP=X_RP,
        ramp_com_R=np.array([r.length / 2, 0.0, -r.structure_depth / 2]),
        structure_fraction=fraction,
        module_bottom_nodes_M=nodes,
        ramp_edge_nodes_R=ramp_edge,
        deck_edge_nodes_S=deck_edge,
        module_bottom_z=z_bottom,
        module_x_range=(x0, x1),
        module_y_half=y_half,
    )


def ship_mass_properties(s: Scenario, layout: Layout):
    """(mass [kg], centre of mass in S [m]): the scenario's mass, or the displacement of
    the hull at rest (so that it floats at the hinge height), with the centre of mass at
    the hull's centroid (a box: mid-depth)."""
    com = np.array(layout.ship_hull.to_trimesh().center_mass)
    if s.ship.mass is not None:
        return float(s.ship.mass), com
    rho = s.environment.water_density
    volume = immersed_volume(layout.ship_hull, X_WS_at_rest(s).GetAsMatrix4())
    return max(rho * volume, 1.0), com


def X_WS_at_rest(s: Scenario) -> RigidTransform:
    """The ship frame at rest: on the hinge axis, hinge_height above still water."""
    return RigidTransform([0.0, 0.0, s.ship.hinge_height])


def static_penetration(s: Scenario, layout: Layout, cos_angle: float) -> float:
    """Node penetration Δs with the module's weight shared by all its bearing nodes."""
    n = layout.module_bottom_nodes_M.shape[0]
    load = s.module.mass * s.environment.gravity * cos_angle / n
    return min(load, s.contact.max_force) / s.contact.stiffness


def initial_module_pose(s: Scenario, layout: Layout, X_WS: RigidTransform | None = None):
    """X_WM at t = 0 for the scenario's placement (resting nodes pre-compressed), with the
    ship frame at X_WS (default: at rest)."""
    mi = s.initial.module
    X_WS = X_WS if X_WS is not None else X_WS_at_rest(s)
    if mi.placement == "pose":
        rpy = RollPitchYaw(np.radians(mi.rpy_deg))
        return RigidTransform(rpy, np.asarray(mi.position, float))
    if mi.placement == "on_deck":
        d = static_penetration(s, layout, 1.0)
        return X_WS @ RigidTransform([mi.station, 0.0, -d - layout.module_bottom_z])
    theta = math.radians(
        s.ramp.lock_angle_deg if s.ramp.lock_angle_deg is not None else s.initial.ramp_angle_deg
    )
    d = static_penetration(s, layout, math.cos(theta))
    X_SR = RigidTransform(RotationMatrix.MakeYRotation(theta), np.zeros(3))
    return X_WS @ X_SR @ RigidTransform([mi.station, 0.0, -d - layout.module_bottom_z])
