"""`AddedMass`: the added mass of eqs. (10)–(13), (18) acting as true inertia.

Each hull k has a 6×6 added mass A0_k (strip theory, BEM's A∞ or the scenario's override)
about its body's centre of mass Bcm, in body axes, at its reference state (wetted area S0_k,
centroid C0_k); it is carried to the current wetted-area centroid C and scaled (eq. 18):

    A_k = (S_k / S0_k) Φ(r)ᵀ A_C0 Φ(r),   r = p_BcmC (body axes),

and v̇ comes from an exact solve (J_k: Jacobian of Bcm in W, T_k = diag(R_WB, R_WB), β_k the
velocity terms, eqs. 11, 13), applied to the plant as τ = M v̇ − (τ_g − C v − D v):

    (M + Σ_k J_kᵀ T_k A_k T_kᵀ J_k) v̇ = τ_g + τ_F − C v − Σ_k J_kᵀ T_k β_k.
The prescribed ship (RAO or constant speed) is held on its path by the same solve.
Theory: docs/added_mass.md.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np
from numba import njit
from pydrake.multibody.tree import BodyIndex, JacobianWrtVariable, JointIndex

from drake_launch.forces.kernels import cross, cross3
from drake_launch.forces.records import Column, Record
from drake_launch.hydro.assembly import HullModels
from drake_launch.hydro.reference import AddedMassHull
from drake_launch.model.layout import X_WS_at_rest
from drake_launch.ship.motion import ShipMotion
from drake_launch.ship.rao import read_rao_table


@dataclasses.dataclass(frozen=True)
class AddedMassSpec:
    """The hulls' added mass (none when `effects.added_mass` is off) and the prescribed
    body, if any: (body, motion with ``state(t) -> (X_WB, V, A)``, ω_n [rad/s])."""

    hulls: tuple
    prescribed: tuple | None = None
    kirchhoff: bool = False


class AddedMassSolution(NamedTuple):
    """What one added-mass solve gives (`AddedMass.solve`).

    Attributes:
        vdot: (nv,) the plant's generalized accelerations.
        tau: (nv,) the generalized force that yields them on a plant applying gravity and
            its joints' damping itself and no other force.
        diag: (nh, 6) the diagonal of each hull's current A_k, about Bcm in body axes
            ([rot; trans]; zero when dry).
    """

    vdot: np.ndarray
    tau: np.ndarray
    diag: np.ndarray


@njit(cache=True)
def _shift_jacobian(J_Bo, R, p_BoQ_B):
    """Jacobian of point Q of a body from the one of its origin: v_Q = v_Bo + ω × p_BoQ."""
    r = R @ p_BoQ_B
    J = J_Bo.copy()
    for c in range(J.shape[1]):
        wr = cross(J_Bo[:3, c], r)
        J[3, c] += wr[0]
        J[4, c] += wr[1]
        J[5, c] += wr[2]
    return J


@njit(cache=True)
def _shifted(A_C, r, scale):
    """scale · Φ(r)ᵀ A_C Φ(r): the added mass about Bcm of A_C held at r = p_BcmC."""
    Phi = np.eye(6)
    Phi[3, 1], Phi[3, 2] = r[2], -r[1]  # −[r]× in the lower-left block
    Phi[4, 0], Phi[4, 2] = -r[2], r[0]
    Phi[5, 0], Phi[5, 1] = r[1], -r[0]
    return scale * (Phi.T @ A_C @ Phi)


@njit(cache=True)
def _added_mass_system(M, rhs, v, J_Bo, R, p_BoBcm_B, bias_acc, A_C, r_C, scale, kirchhoff):
    """(M + M_a, rhs − β, diag A_k): the generalized inertia and right-hand side with added
    mass (module docstring) and the diagonal of each hull's A_k (zero when dry); A_C
    (nh, 6, 6) about the wetted part, r_C (nh, 3) = p_BcmC."""
    Ma = np.zeros_like(M)
    rhs = rhs.copy()
    diag = np.zeros((A_C.shape[0], 6))
    for k in range(A_C.shape[0]):
        if scale[k] <= 0.0:
            continue
        Ak = _shifted(A_C[k], r_C[k], scale[k])
        for j in range(6):
            diag[k, j] = Ak[j, j]
        J = _shift_jacobian(J_Bo[k], R[k], p_BoBcm_B[k])
        T = np.zeros((6, 6))
        T[:3, :3] = R[k]
        T[3:, 3:] = R[k]
        JB = T.T @ J
        V = JB @ v
        w = V[:3]
        vv = V[3:]
        Vdot_bias = T.T @ bias_acc[k]
        if kirchhoff:
            Vdot_bias[3:] -= cross3(w, vv)
            h = Ak @ V
            beta = Ak @ Vdot_bias
            beta[:3] += cross3(w, h[:3]) + cross3(vv, h[3:])
            beta[3:] += cross3(w, h[3:])
        else:
            beta = Ak @ Vdot_bias
            beta[:3] += cross3(w, np.ascontiguousarray(Ak[:3, :3]) @ w)
        Ma += JB.T @ Ak @ JB
        rhs -= JB.T @ beta
    return M + Ma, rhs, diag


@njit(cache=True)
def _solve_kernel(M, tau_rigid, tau_plant, v, J_all, wrenches, wrench_rows, w_slot, hull_slot,
                  X_WB, areas, centroids, area_index, S0, p_BoBcm_B, bias_acc, A_C, kirchhoff,
                  s0, vdot_s):
    """Compiled core of `AddedMass.solve` (module docstring): (v̇, τ = M v̇ − τ_plant,
    diag A_k (nh, 6)).

    τ_rigid (nv,): gravity − bias − joint damping and any forces given as lists, to which
    Σ_r J_rᵀ W_r of the net wrench rows W_r = wrenches[wrench_rows[r]] ([m_Bo; f], W) is
    added, J_r = J_all[w_slot[r]]; τ_plant (nv,): what the plant adds itself (gravity −
    bias − joint damping). J_all (nb, 6, nv): the spatial-velocity Jacobians at the origins
    Bo of the bodies involved, in W. Hull k sits on body hull_slot[k] at pose X_WB[k]
    ([R_WB | p_WBo], 3 × 4) with wetted area areas[area_index[k]] and its centroid
    centroids[3 area_index[k]:] (W), so that scale = S/S0[k] and
    r_C = R_WBᵀ (c − p_WBo) − p_BoBcm_B; bias_acc (nh, 6): J̇v at Bcm in W; A_C
    (nh, 6, 6): A0 about the wetted part, body axes (a hull with S = 0 is dry: nothing of
    it is read). s0 >= 0: v̇[s0 : s0 + 6] = vdot_s imposed (the prescribed body).
    """
    tau = tau_rigid.copy()
    nv = tau.shape[0]
    for r in range(wrench_rows.shape[0]):
        J = J_all[w_slot[r]]
        row = wrenches[wrench_rows[r]]
        for c in range(nv):
            s = 0.0
            for j in range(6):
                s += J[j, c] * row[j]
            tau[c] += s
    nh = area_index.shape[0]
    J_h = np.zeros((nh, 6, nv))
    r_C = np.zeros((nh, 3))
    R = np.zeros((nh, 3, 3))
    scale = np.zeros(nh)
    for k in range(nh):
        i = area_index[k]
        scale[k] = areas[i] / S0[k]
        if scale[k] > 0.0:
            J_h[k] = J_all[hull_slot[k]]
            R[k] = X_WB[k, :, :3]
            r_C[k] = R[k].T @ (centroids[3 * i:3 * i + 3] - X_WB[k, :, 3]) - p_BoBcm_B[k]
    K, b, diag = _added_mass_system(M, tau, v, J_h, R, p_BoBcm_B, bias_acc, A_C, r_C, scale,
                                    kirchhoff)
    if s0 < 0:
        vdot = np.linalg.solve(K, b)
    else:
        n = M.shape[0]
        rest = np.array([i for i in range(n) if i < s0 or i >= s0 + 6])
        vdot = np.zeros(n)
        vdot[s0:s0 + 6] = vdot_s
        if rest.size:
            Krr = np.ascontiguousarray(K[rest][:, rest])
            Krs = np.ascontiguousarray(K[rest][:, s0:s0 + 6])
            vdot[rest] = np.linalg.solve(Krr, b[rest] - Krs @ vdot_s)
    return vdot, M @ vdot - tau_plant, diag


class AddedMass:
    """Added mass of every hull as inertia (module docstring): the inertia solve the
    force host (`diagram/hull_forces.py`) calls with the net wrench on every body.

    Every force on the bodies besides gravity and joint damping must reach the solve (τ_F
    of the module docstring is their sum): the plant receives τ alone, so a force not
    summed by the host does not act.

    Outputs (on the host): ``added_mass``, diag(A_k) of each hull in turn (6 per hull;
    [rot; trans], body axes); the host's `generalized_force` is the solution's τ.

    Records: the module's current added mass ``module_added_mass_x_M, _y_M, _z_M`` [kg]
    and pitch added inertia ``module_added_inertia_y_M`` [kg m²] (module axes).
    """

    NAME = "added_mass"

    def __init__(self, plant, hulls: list[AddedMassHull], prescribed=None,
                 kirchhoff: bool = False):
        """``prescribed``: None, or (floating body, motion with ``state(t) -> (X_WB, V, A)``,
        ω_n) for a body whose motion is imposed. ``kirchhoff``: the full Kirchhoff terms
        (module docstring)."""
        self.plant = plant
        self.hulls = list(hulls)
        self.prescribed = prescribed
        # Its acceleration is a function of time (still water leaves no input that
        # depends on time).
        self.uses_time = prescribed is not None
        self._ctx = plant.CreateDefaultContext()  # for `current` and `solve_state`
        self.nv = plant.num_velocities()
        self.kirchhoff = bool(kirchhoff)
        self._world = plant.world_frame()
        self._frames = {}
        self._zero = np.zeros(3)
        # Joint damping (the plant applies it itself): it must enter the solve too, or it
        # would act on the rigid inertia alone. D v with D diagonal over the velocities.
        nv = self.nv
        self._damping = np.zeros(nv)
        for i in range(plant.num_joints()):
            j = plant.get_joint(JointIndex(i))
            if j.num_velocities() > 0:
                self._damping[j.velocity_start():j.velocity_start() + j.num_velocities()] = \
                    j.default_damping_vector()
        self._p_cm = np.array([h.p_BoBcm_B for h in self.hulls], float).reshape(-1, 3)
        self._A_C = np.array([h.A_C0 for h in self.hulls], float).reshape(-1, 6, 6)
        self._hull_index = np.array([int(h.body_index) for h in self.hulls], np.int64)
        self._hull_frames = [self._frame(h.body_index) for h in self.hulls]
        self._area_index = np.array([h.area_index for h in self.hulls], np.int64)
        self._S0 = np.array([h.S0 for h in self.hulls], float)
        nh = len(self.hulls)
        self._X = np.zeros((nh, 3, 4))
        self._bias = np.zeros((nh, 6))
        self._no_wrench = np.zeros((0, 6))
        self._no_rows = np.zeros(0, np.int64)
        self._no_vdot = np.zeros(6)
        self._no_areas = np.zeros(1)
        self._no_centroids = np.zeros(3)
        self.outputs = {"added_mass": 6 * nh}
        names = [h.name for h in self.hulls]
        self.records = ()
        if "module" in names:
            k = 6 * names.index("module")
            self.records = (Record("added_mass", tuple(
                Column(name, unit, doc, k + j) for name, unit, doc, j in (
                    ("module_added_mass_x_M", "kg", "module's surge added mass, x_M", 3),
                    ("module_added_mass_y_M", "kg", "module's sway added mass, y_M", 4),
                    ("module_added_mass_z_M", "kg", "module's heave added mass, z_M", 5),
                    ("module_added_inertia_y_M", "kg m^2", "module's pitch added inertia",
                     1)))),)
        self.bind(())

    def bind(self, wrench_bodies):
        """Take the body order of the net wrenches the host hands `solve`
        (``wrench_bodies``: BodyIndex as int, row order)."""
        plant = self.plant
        rows = [int(i) for i in wrench_bodies]
        # Bodies welded to the world (a held ship) have a zero Jacobian: their wrenches
        # are left out.
        self._moving = [(r, b) for r, b in enumerate(rows)
                        if np.any(plant.CalcJacobianSpatialVelocity(
                            self._ctx, JacobianWrtVariable.kV, self._frame(b), self._zero,
                            self._world, self._world))]
        # What `solve` gathers each evaluation: the Jacobian of every body that carries a
        # wrench or a hull (one slot each), and per hull its body, pose and bias.
        jac_bodies = list(dict.fromkeys([b for _, b in self._moving]
                                        + [int(h.body_index) for h in self.hulls]))
        self._jac_frames = [self._frame(b) for b in jac_bodies]
        self._J_all = np.zeros((len(jac_bodies), 6, self.nv))
        self._moving_rows = np.array([r for r, _ in self._moving], np.int64)
        self._moving_slots = np.array([jac_bodies.index(b) for _, b in self._moving],
                                      np.int64)
        self._hull_slots = np.array([jac_bodies.index(int(h.body_index)) for h in self.hulls],
                                    np.int64)

    def _body(self, body_index):
        return self._frame(body_index).body()

    def _frame(self, body_index):
        if body_index not in self._frames:
            body = self.plant.get_body(BodyIndex(int(body_index)))
            self._frames[body_index] = body.body_frame()
        return self._frames[body_index]

    def _placement(self, areas, centroids, poses):
        """(scale (nh,), r_C (nh, 3)): S/S0 of every hull and its wetted centroid from its
        centre of mass in body axes, p_BcmC_B, for body poses ``poses`` (body index →
        (R_WB, p_WBo))."""
        scale = np.array([areas[h.area_index] / h.S0 for h in self.hulls])
        r_C = np.zeros((len(self.hulls), 3))
        c = np.asarray(centroids, float).reshape(-1, 3)
        for k, h in enumerate(self.hulls):
            if scale[k] > 0.0:
                R, p = poses[h.body_index]
                r_C[k] = R.T @ (c[h.area_index] - p) - h.p_BoBcm_B
        return scale, r_C

    def current(self, x, areas, centroids) -> list[np.ndarray]:
        """A_k of every hull at plant state x (module docstring), about its Bcm in body
        axes."""
        self.plant.SetPositionsAndVelocities(self._ctx, x)
        poses = {}
        for h in self.hulls:
            X = self.plant.EvalBodyPoseInWorld(self._ctx, self._body(h.body_index))
            poses[h.body_index] = (X.rotation().matrix(), X.translation())
        scale, r_C = self._placement(areas, centroids, poses)
        return [_shifted(self._A_C[k], r_C[k], scale[k]) for k in range(len(self.hulls))]

    def prescribed_acceleration(self, t, ctx):
        """(velocity slice, v̇) of the prescribed body at time t (module docstring)."""
        body, motion, wn = self.prescribed
        X_p, V_p, A_p = motion.state(t)
        X = self.plant.EvalBodyPoseInWorld(ctx, body)
        V = self.plant.EvalBodySpatialVelocityInWorld(ctx, body)
        R_err = X_p.rotation().multiply(X.rotation().inverse())
        aa = R_err.ToAngleAxis()
        e = np.concatenate([aa.angle() * aa.axis(), X_p.translation() - X.translation()])
        dV = V_p - V.get_coeffs()
        start = body.floating_velocities_start_in_v()
        return slice(start, start + 6), A_p + 2.0 * wn * dV + wn * wn * e

    def solve(self, ev, wrenches, forces=()) -> AddedMassSolution:
        """The accelerations with added mass (and the prescribed motion, if any), the
        generalized force that yields them and the hulls' current added mass
        (`AddedMassSolution`), at the host's `Evaluation` ``ev`` (its plant context holds
        the state).

        ``wrenches``: (n, 6) net [m_Bo; f] in W on the bodies given to `bind` (or None);
        ``forces``: any other ExternallyAppliedSpatialForce list."""
        plant, ctx = self.plant, ev.plant_context
        v = np.asarray(ev.v, float)
        M = plant.CalcMassMatrix(ctx)
        # What the plant adds itself: gravity and joint damping (and the bias C v it
        # accounts for); every other force reaches it through τ.
        tau_plant = (plant.CalcGravityGeneralizedForces(ctx) - plant.CalcBiasTerm(ctx)
                     - self._damping * v)
        tau_rigid = tau_plant
        kV = JacobianWrtVariable.kV
        for F in forces:
            # A user's own forces: any application point.
            i = int(F.body_index)
            w = F.F_Bq_W.get_coeffs()
            p = F.p_BoBq_B
            if np.any(p):
                R = plant.EvalBodyPoseInWorld(ctx, self._body(i)).GetAsMatrix34()[:, :3]
                w = w.copy()
                w[:3] += cross3(R @ p, w[3:])
            J = plant.CalcJacobianSpatialVelocity(ctx, kV, self._frame(i), self._zero,
                                                  self._world, self._world)
            tau_rigid = tau_rigid + J.T @ w
        # Gather: one Jacobian per body involved, the pose and bias acceleration of each
        # wet hull; the rest is one compiled kernel.
        J_all = self._J_all
        for slot, frame in enumerate(self._jac_frames):
            J_all[slot] = plant.CalcJacobianSpatialVelocity(ctx, kV, frame, self._zero,
                                                            self._world, self._world)
        ws = ev.results.get("wetted_surface")
        if ws is not None:
            areas, centroids = ws.wetted_area, ws.wetted_centroid.ravel()
        else:
            areas, centroids = self._no_areas, self._no_centroids
        areas = np.asarray(areas, float)
        X_all, bias = self._X, self._bias
        waves = ev.waves
        water = waves is not None and not waves.is_still
        in_water = []
        for k, h in enumerate(self.hulls):
            if areas[h.area_index] <= 0.0:  # dry (S0 > 0: S/S0 > 0 exactly when S > 0)
                continue
            X_all[k] = ev.X_WB[self._hull_index[k]]
            bias[k] = plant.CalcBiasSpatialAcceleration(
                ctx, kV, self._hull_frames[k], h.p_BoBcm_B, self._world,
                self._world).get_coeffs()
            if water and h.water_acceleration:
                in_water.append(k)
        if in_water:
            # A (V̇ − U̇_w): the water's acceleration at each wet hull's Bcm enters like a
            # bias, subtracted (one evaluation of the sea for all of them).
            p_cm = np.array([X_all[k, :, :3].copy() @ self.hulls[k].p_BoBcm_B + X_all[k, :, 3]
                             for k in in_water])
            a_w = waves.acceleration(p_cm)
            for r, k in enumerate(in_water):
                bias[k, 3:] -= a_w[r]
        rows = self._moving_rows
        if wrenches is None:
            wrenches, rows = self._no_wrench, self._no_rows
        if self.prescribed is None:
            s0, vdot_s = -1, self._no_vdot
        else:
            ps, vdot_s = self.prescribed_acceleration(ev.t, ctx)
            s0 = ps.start
        return AddedMassSolution(*_solve_kernel(
            M, tau_rigid, tau_plant, v, J_all, wrenches, rows, self._moving_slots,
            self._hull_slots, X_all, areas, np.asarray(centroids, float), self._area_index,
            self._S0, self._p_cm, bias, self._A_C, self.kirchhoff, s0,
            np.asarray(vdot_s, float)))

    def output(self, name: str, solution: AddedMassSolution) -> np.ndarray:
        if name == "added_mass":
            return solution.diag.ravel()
        raise KeyError(name)

    @staticmethod
    def from_scenario(s, model) -> AddedMassSpec | None:
        """Present with `effects.added_mass` (where there are wetted panels), or to hold a
        prescribed ship (moving at forward speed, or by its RAOs) on its path."""
        hulls = ()
        if s.effects.added_mass and (s.effects.hydrostatics or s.effects.drag):
            hulls = HullModels.of(model).added_mass_hulls
        prescribed = None
        if not model.ship_held and s.ship.motion in ("fixed", "rao"):
            rao = read_rao_table(s.ship.rao_table) if s.ship.motion == "rao" else None
            field = model.wave_field
            motion = ShipMotion(field, rao, s.ship.rao_origin, X_WS_at_rest(s),
                                s.ship.forward_speed)
            prescribed = (model.bodies["ship"], motion, s.ship.tracking_frequency)
        if not hulls and prescribed is None:
            return None
        return AddedMassSpec(hulls, prescribed, s.hydrodynamics.kirchhoff_munk)

    @classmethod
    def build(cls, spec: AddedMassSpec, model) -> AddedMass:
        return cls(model.plant, list(spec.hulls), spec.prescribed, spec.kirchhoff)
