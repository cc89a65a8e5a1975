"""Reference (hydrostatic equilibrium) states for the added mass of eq. (18).

m(S_wet) = m0 S_wet / S0: m0 and S0 are the added mass and wetted area "in the state of
hydrostatic equilibrium". For each hull that state is found here with our own exact
hydrostatics (still water, z = 0), without Drake:

- the module: floating level at the draught where its buoyancy carries its weight;
- the ramp's hulls (pontoon and structure): the ramp alone at the angle where the hinge
  moment of gravity and buoyancy vanishes, within the stops (at the nearer stop if the
  moment does not change sign between them).

A hull that is dry in that state (a pontoon hung above the water) takes its added mass per
wetted area at a fallback state instead: level, immersed to half its height.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.optimize import brentq

from drake_launch.geometry.hull import HullMesh
from drake_launch.geometry.panels import clip_triangles, integrate_linear_pressure
from drake_launch.hydro.strip_theory import strip_added_mass
from drake_launch.model.layout import ship_mass_properties


def still_water_wrench(hull: HullMesh, X_WB: np.ndarray, rho: float, g: float):
    """(f_W, m_W about the world origin, wetted area) of the hydrostatic pressure on
    ``hull`` at pose X_WB (4×4) in still water."""
    p_WV = hull.vertices_B @ X_WB[:3, :3].T + X_WB[:3, 3]
    tri = p_WV[hull.faces]
    wp = clip_triangles(tri, -tri[..., 2])
    if wp.is_dry:
        return np.zeros(3), np.zeros(3), 0.0
    f, m = integrate_linear_pressure(wp.sub_vertices, wp.sub_area_vectors,
                                     rho * g * wp.sub_depths, np.zeros(3))
    return f, m, wp.total_wetted_area


def wetted_area(hull: HullMesh, X_WB: np.ndarray) -> float:
    return still_water_wrench(hull, X_WB, 1.0, 1.0)[2]


def wetted_centroid_B(hull: HullMesh, X_WB: np.ndarray) -> np.ndarray:
    """Centroid of the wetted area of ``hull`` at pose X_WB in still water, in the body
    frame B (p_BoC_B) [m]; the body origin if the hull is dry."""
    p_WV = hull.vertices_B @ X_WB[:3, :3].T + X_WB[:3, 3]
    tri = p_WV[hull.faces]
    wp = clip_triangles(tri, -tri[..., 2])
    if wp.is_dry:
        return np.zeros(3)
    c_W = (wp.wetted_area[:, None] * wp.wetted_centroid).sum(axis=0) / wp.total_wetted_area
    return X_WB[:3, :3].T @ (c_W - X_WB[:3, 3])


def shift_added_mass(A_Q: np.ndarray, p_PQ_B: np.ndarray) -> np.ndarray:
    """The 6×6 added mass about a body point P from the one about point Q (both in body
    axes, Drake's [rotation; translation] order), p_PQ_B the position of Q from P.

    The velocity of Q is V_Q = Φ V_P with Φ = [[I, 0], [−[r]×, I]] (v_Q = v_P + ω × r),
    so the kinetic energy ½ V_Qᵀ A_Q V_Q = ½ V_Pᵀ (Φᵀ A_Q Φ) V_P: A_P = Φᵀ A_Q Φ.
    """
    r = np.asarray(p_PQ_B, float)
    rx = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    Phi = np.eye(6)
    Phi[3:, :3] = -rx
    return Phi.T @ A_Q @ Phi


def level_pose(z_keel_offset: float, hull: HullMesh, immersion: float) -> np.ndarray:
    """Pose putting the hull level (body axes = world axes) with its lowest point
    ``immersion`` below the surface."""
    X = np.eye(4)
    X[2, 3] = -hull.bounds_B[0, 2] - immersion + z_keel_offset
    return X


def floating_draught(hull: HullMesh, mass: float, rho: float) -> float:
    """Draught [m] (below the hull's lowest point) at which the level hull displaces
    ``mass``; the hull's height if it cannot."""
    height = float(np.ptp(hull.vertices_B[:, 2]))

    def excess(T):
        f, _, _ = still_water_wrench(hull, level_pose(0.0, hull, T), rho, 1.0)
        return f[2] - mass

    if excess(height) <= 0:
        return height
    return brentq(excess, 1e-9, height, xtol=1e-10)


@dataclasses.dataclass(frozen=True)
class AddedMassHull:
    """Added mass of one hull at its reference state.

    Attributes:
        name, body_index: the hull and its plant body.
        p_BoBcm_B: the body's centre of mass Bcm [m].
        A0: the added mass about Bcm (6×6, body axes, Drake's [rot; trans] order).
        S0: the wetted area [m²] (eq. 18).
        area_index: the hull's entry in `WettedSurface`'s `wetted_area`.
        p_BoC0_B: the centroid C0 of the wetted area [m].
        A_C0: A0 about C0: the added mass carried by the wetted part, which moves with it
            while the hull enters or leaves the water (`added_mass.py`).
        water_acceleration: the added mass acts on the acceleration relative to the water
            (the paper model's long-wave diffraction); False for a `bem` hull, whose
            diffraction comes from BEM (`diffraction.py`).
    """

    name: str
    body_index: int
    p_BoBcm_B: np.ndarray
    A0: np.ndarray
    S0: float
    area_index: int
    p_BoC0_B: np.ndarray = None
    A_C0: np.ndarray = None
    water_acceleration: bool = True

    def __post_init__(self):
        if self.p_BoC0_B is None:
            object.__setattr__(self, "p_BoC0_B", np.asarray(self.p_BoBcm_B, float))
        if self.A_C0 is None:
            # A0 about Bcm = Φ(r0)ᵀ A_C0 Φ(r0), r0 = p_BcmC0: so A_C0 = Φ(−r0)ᵀ A0 Φ(−r0).
            r0 = np.asarray(self.p_BoC0_B, float) - np.asarray(self.p_BoBcm_B, float)
            object.__setattr__(self, "A_C0", shift_added_mass(np.asarray(self.A0), -r0))


@dataclasses.dataclass(frozen=True)
class ReferenceState:
    """The equilibrium state of one hull: its pose X_WB (4×4) and wetted area S0 [m²]."""

    X_WB: np.ndarray
    wetted_area: float
    fallback: bool


def hull_reference(hull: HullMesh, X_WB: np.ndarray) -> ReferenceState:
    S0 = wetted_area(hull, X_WB)
    if S0 > 0.0:
        return ReferenceState(X_WB, S0, False)
    X = level_pose(0.0, hull, 0.5 * float(np.ptp(hull.vertices_B[:, 2])))
    return ReferenceState(X, wetted_area(hull, X), True)


def ramp_equilibrium_angle(s, layout) -> float:
    """Angle [rad] at which the ramp alone (structure and pontoon) is in hydrostatic
    equilibrium about its hinge, clamped to the stops."""
    rho, g = s.environment.water_density, s.environment.gravity
    h = s.ship.hinge_height
    X_RP = layout.X_RP.GetAsMatrix4()

    def moment(theta):
        c, sn = math.cos(theta), math.sin(theta)
        X_WR = np.eye(4)
        X_WR[:3, :3] = [[c, 0, sn], [0, 1, 0], [-sn, 0, c]]
        X_WR[2, 3] = h
        o = X_WR[:3, 3]
        my = 0.0
        for hull, X, frac in ((layout.ramp_structure, X_WR, layout.structure_fraction),
                              (layout.pontoon_hull, X_WR @ X_RP, 1.0)):
            f, m, _ = still_water_wrench(hull, X, rho, g)
            my += frac * (m[1] - (np.cross(o, f))[1])
        for mass, p in ((s.ramp.mass, X_WR[:3, :3] @ layout.ramp_com_R + o),
                        (s.pontoon.mass, (X_WR @ X_RP)[:3, 3])):
            my += -(p[0] - o[0]) * (-mass * g)
        return my

    lo, hi = math.radians(s.ramp.min_angle_deg), math.radians(s.ramp.max_angle_deg)
    m_lo, m_hi = moment(lo), moment(hi)
    if m_lo * m_hi > 0:
        return hi if abs(m_hi) < abs(m_lo) else lo
    return brentq(moment, lo, hi, xtol=1e-10)


#: Scenario order of added-mass overrides (surge, sway, heave, roll, pitch, yaw) to Drake's
#: spatial order (rotations first): drake[i] = naval[NAVAL_TO_DRAKE[i]].
NAVAL_TO_DRAKE = np.array([3, 4, 5, 0, 1, 2])


def override_matrix(values) -> np.ndarray:
    """6×6 in Drake order from 6 (diagonal) or 36 (row-major) values in naval order."""
    v = np.asarray(values, float)
    A = np.diag(v) if v.size == 6 else v.reshape(6, 6)
    A = 0.5 * (A + A.T)
    return A[np.ix_(NAVAL_TO_DRAKE, NAVAL_TO_DRAKE)]


def reference_poses(s, layout) -> dict:
    """Name → X_WB (4×4) of each hull's body in the hydrostatic equilibrium of the module
    afloat alone and of the ramp alone (module docstring)."""
    rho = s.environment.water_density
    out = {}
    if s.module.present:
        T = floating_draught(layout.module_hull, s.module.mass, rho)
        out["module"] = level_pose(0.0, layout.module_hull, T)
    theta = ramp_equilibrium_angle(s, layout)
    c, sn = math.cos(theta), math.sin(theta)
    X_WR = np.eye(4)
    X_WR[:3, :3] = [[c, 0, sn], [0, 1, 0], [-sn, 0, c]]
    X_WR[2, 3] = s.ship.hinge_height
    out["ramp_structure"] = X_WR
    out["pontoon"] = X_WR @ layout.X_RP.GetAsMatrix4()
    X_WS = np.eye(4)
    X_WS[2, 3] = s.ship.hinge_height
    out["ship"] = X_WS  # floating at rest (its default mass is this displacement)
    return out


def added_mass_hulls(s, layout, hydro_bodies, bem_coefficients=None):
    """The `AddedMassHull` of every hull in ``hydro_bodies`` (the WettedSurface order):
    A0 from strip theory (or the scenario's override) for a `paper` hull, A∞ for a hull
    with BEM coefficients (``bem_coefficients``: name → `bem.coefficients.BemCoefficients`;
    a build's are `assembly.HullModels.added_mass_hulls`)."""
    bem = bem_coefficients or {}
    rho = s.environment.water_density
    poses = reference_poses(s, layout)
    com = {"module": np.asarray(s.module.center_of_mass, float), "pontoon": np.zeros(3),
           "ramp_structure": np.asarray(layout.ramp_com_R, float),
           "ship": ship_mass_properties(s, layout)[1]}
    override = {"module": s.module.added_mass, "pontoon": s.pontoon.added_mass,
                "ramp_structure": s.ramp.added_mass, "ship": []}
    hulls = []
    for k, hb in enumerate(hydro_bodies):
        ref = hull_reference(hb.hull, poses[hb.name])
        if hb.name in bem:
            A0 = 0.5 * (bem[hb.name].A_inf + bem[hb.name].A_inf.T)
        elif override[hb.name]:
            A0 = override_matrix(override[hb.name])
        else:
            A0 = strip_added_mass(hb.hull, ref.X_WB, com[hb.name], rho)
        hulls.append(AddedMassHull(hb.name, hb.body_index, com[hb.name], A0,
                                   ref.wetted_area, k, wetted_centroid_B(hb.hull, ref.X_WB),
                                   water_acceleration=hb.name not in bem))
    return hulls
