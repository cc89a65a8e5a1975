"""Radiation memory: the kernel against an analytic impulse response, the fit against a
known rational kernel and against Capytaine (B, A − A∞, Ogilvie's relation), passivity
(detection and repair) (`hydro.bem.memory`, `rational`, `passivity`), and the `Radiation`
effect against the fit's steady-state response, on hand-built arrays (its state equation
integrated by scipy) and hosted by `HullForces` where a Diagram is needed (its ports,
the linearisation)."""

from __future__ import annotations

import pathlib
import types

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import DiagramBuilder
from scipy.integrate import solve_ivp

from drake_launch.diagram.hull_forces import HullForces
from drake_launch.errors import DrakeLaunchError
from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import cross3
from drake_launch.hydro import radiation as rad
from drake_launch.hydro.bem import memory, passivity, rational
from drake_launch.stability.linearize import central_difference
from drake_launch.waves.field import WaveField
from drake_launch.waves.system import Waves

DATA = pathlib.Path(__file__).resolve().parents[1] / "data" / "radiation_box.npz"


def resonance(a, wn, zeta, s):
    """a s / (s² + 2ζω_n s + ω_n²): a passive (positive-real) damped resonance with a zero
    at s = 0, B ~ ω² at low and ~ω⁻² at high frequency like a radiation kernel."""
    return a * s / (s * s + 2 * zeta * wn * s + wn * wn)


def resonance_impulse(a, wn, zeta, t):
    """Its impulse response, the inverse Laplace transform (analytic)."""
    wd = wn * np.sqrt(1 - zeta ** 2)
    return a * np.exp(-zeta * wn * t) * (np.cos(wd * t) - zeta * wn / wd * np.sin(wd * t))


TWO = [(2.0e5, 1.2, 0.3), (5.0e4, 3.0, 0.15)]  # two damped resonances (a, ω_n, ζ)


def two_resonances(s):
    return sum(resonance(*p, s) for p in TWO)


@pytest.fixture(scope="module")
def box():
    """Capytaine coefficients of the module box (tests/data/make_radiation_box.py)."""
    d = np.load(DATA)
    return {k: d[k] for k in ("omega", "A", "B", "A_inf", "A_zero")}


@pytest.fixture(scope="module")
def box_fit(box):
    return memory.fit_radiation(box["omega"], box["A"], box["B"], box["A_inf"])


def l2(x, omega):
    q = rational._trapezoid_weights(omega)
    return float(np.sqrt(np.sum(q * np.abs(x) ** 2)))


# -- kernel ------------------------------------------------------------------------------


def test_kernel_matches_analytic_impulse_response():
    # B(ω) = Re K(iω) of two resonances, sampled every 0.01 rad/s up to 30 rad/s (10 ω_n),
    # against the analytic impulse response. The piecewise-linear B has error
    # ~Δω² B''/8 (1e-5 relative); beyond 30 rad/s the exact B is 2aζω_n/ω² (1 + O(ω_n²/ω²)),
    # the assumed tail to 1 %, which is ~1e-4 of K(0): bound 1e-3 K(0). Truncating the same
    # data at 30 rad/s instead misses ∫ B dω beyond it, (2/π) Σ 2aζω_n/30 = 1.7 % of K(0).
    w = np.arange(1, 3001) * 0.01
    B = two_resonances(1j * w).real
    t = np.linspace(0.0, 40.0, 801)
    exact = sum(resonance_impulse(*p, t) for p in TWO)
    K = memory.retardation_kernel(w, B, t)
    assert np.max(np.abs(K - exact)) < 1e-3 * exact[0]
    K_cut = memory.retardation_kernel(w, B, t, tail_exponent=None)
    assert np.abs(K_cut[0] - exact[0]) > 1e-2 * exact[0]
    # matrix-valued B: the same kernel entry by entry
    K3 = memory.retardation_kernel(w, np.stack([B, 2 * B], axis=1), t[:5])
    np.testing.assert_allclose(K3, np.stack([K[:5], 2 * K[:5]], axis=1), rtol=1e-12)


def test_kernel_rejects_bad_input():
    with pytest.raises(DrakeLaunchError, match="increasing"):
        memory.retardation_kernel([1.0, 0.5], [0.0, 0.0], [0.0])
    with pytest.raises(DrakeLaunchError, match="tail_exponent"):
        memory.retardation_kernel([0.5, 1.0], [0.0, 0.0], [0.0], tail_exponent=3)
    with pytest.raises(DrakeLaunchError, match="times"):
        memory.retardation_kernel([0.5, 1.0], [0.0, 0.0], [-1.0])
    A = np.zeros((2, 6, 6))
    with pytest.raises(DrakeLaunchError, match="finite"):
        memory.fit_radiation([0.5, 1.0], A, A + np.nan, np.zeros((6, 6)))
    with pytest.raises(DrakeLaunchError, match="shapes"):
        memory.fit_radiation([0.5, 1.0], A, A[:, :3], np.zeros((6, 6)))


# -- fit of a known rational kernel ------------------------------------------------------


def test_fit_recovers_rational_kernel_at_its_order():
    w = np.linspace(0.1, 6.0, 60)
    K = two_resonances(1j * w)
    e = memory.fit_entry(w, K, 5, 5, tol=1e-6)
    assert e.order == 4  # two pairs of poles: orders 1-3 miss by > 8 %
    dense = np.geomspace(0.01, 100.0, 500)  # recovered everywhere, not only on the data
    ref = two_resonances(1j * dense)
    assert np.max(np.abs(e.response(dense) - ref) / np.abs(ref)) < 1e-6
    poles = np.sort_complex(e.poles)
    true = np.sort_complex(np.array([-z * wn + 1j * wn * np.sqrt(1 - z * z)
                                     for _, wn, z in TWO]))
    np.testing.assert_allclose(poles, true, rtol=1e-6)
    # time domain: C exp(A t) B of the realisation = the analytic impulse response
    A, b, c = e.realisation()
    from scipy.linalg import expm
    t = np.array([0.0, 0.7, 3.0])
    Kt = [c @ expm(A * tk) @ b for tk in t]
    exact = sum(resonance_impulse(*p, t) for p in TWO)
    np.testing.assert_allclose(Kt, exact, rtol=1e-6, atol=1e-6 * exact[0])
    np.testing.assert_allclose(e.kernel(t), exact, rtol=1e-6, atol=1e-6 * exact[0])


def test_fit_radiation_on_synthetic_matrix_picks_entries_and_orders():
    # K = Σ_k R_k r_k(s) with PSD 2 x 2 R_k (pitch, heave) and passive resonances r_k, so
    # the data are passive: heave r1 + r2 (order 4), pitch 20 r1 + 5 r2 + r3 (order 6),
    # pitch-heave −3 r1 + r2 (order 4); nothing else. From A, B as a BEM gives them.
    w = np.linspace(0.1, 6.0, 60)
    s = 1j * w
    r1, r2 = (resonance(*p, s) for p in TWO)
    r3 = resonance(3e6, 1.5, 0.4, s)
    K = np.zeros((w.size, 6, 6), complex)
    K[:, 5, 5] = r1 + r2
    K[:, 1, 1] = 20 * r1 + 5 * r2 + r3
    K[:, 1, 5] = K[:, 5, 1] = -3 * r1 + r2
    A_inf = np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * 1e4
    A = A_inf + K.imag / w[:, None, None]
    fit = memory.fit_radiation(w, A, K.real, A_inf, tol=1e-6)
    assert [(e.i, e.j) for e in fit.entries] == [(1, 1), (1, 5), (5, 5)]
    assert fit.orders[5, 5] == 4 and fit.orders[1, 1] == 6 and fit.orders[1, 5] == 4
    assert fit.n_states == 6 + 2 * 4 + 4
    np.testing.assert_allclose(fit.frequency_response(w), K, rtol=0, atol=1e-6 * np.abs(K).max())
    np.testing.assert_allclose(fit.added_mass(w), A, rtol=1e-6)
    assert fit.is_stable and passivity.check_passivity(fit).passive and not fit.passivity_enforced
    # the state-space form is the same transfer function: C (iωI − A)⁻¹ B
    Ar, Br, Cr = fit.state_space
    wk = 1.3
    G = Cr @ np.linalg.solve(1j * wk * np.eye(Ar.shape[0]) - Ar, Br)
    np.testing.assert_allclose(G, fit.frequency_response(np.array([wk]))[0], rtol=1e-10,
                               atol=1e-10 * np.abs(G).max())


# -- the module box: Capytaine ------------------------------------------------------------


def test_box_fit_within_five_percent_stable_and_passive(box, box_fit):
    fit, w = box_fit, box["omega"]
    # kept: the diagonal, surge-heave-pitch and sway-roll-yaw; the couplings between the
    # two groups (zero by the centre-plane symmetry, ~1e-8 of the diagonals in Capytaine's
    # output) are dropped; surge-heave (zero by the box's fore-aft symmetry up to the 0.15 m
    # centre-of-mass offset, which moves heave into pitch, not into surge) is dropped too.
    names = {(memory.DOF_NAMES[e.i], memory.DOF_NAMES[e.j]) for e in fit.entries}
    assert names == {("roll", "roll"), ("pitch", "pitch"), ("yaw", "yaw"), ("surge", "surge"),
                     ("sway", "sway"), ("heave", "heave"), ("roll", "yaw"), ("roll", "sway"),
                     ("yaw", "sway"), ("pitch", "surge"), ("pitch", "heave")}
    K = memory.frequency_response_from_coefficients(w, box["A"], box["B"], box["A_inf"])
    Ks = 0.5 * (K + K.transpose(0, 2, 1))
    B_fit, A_fit = fit.damping(w), fit.added_mass(w)
    for e in fit.entries:
        i, j = e.i, e.j
        # against the reciprocity-symmetrised Capytaine data, recomputed here, the brief's
        # bound: 5 % L2 over the stored range, B and A − A∞ separately
        eB = l2(B_fit[:, i, j] - Ks[:, i, j].real, w) / l2(Ks[:, i, j].real, w)
        dA = Ks[:, i, j].imag / w
        eA = l2(A_fit[:, i, j] - box["A_inf"][i, j] - dA, w) / l2(dA, w)
        assert eB < 0.05 and eA < 0.05, (i, j, eB, eA)
        assert abs(eB - e.error_B) < 1e-9 and abs(eA - e.error_A) < 1e-9
        # against each of Capytaine's own K_ij and K_ji: within 5 % plus the data's own
        # asymmetry (10 % of roll-sway on this coarse mesh), which no symmetric fit can follow
        for a, b in ((i, j), (j, i)):
            asym = l2(K[:, a, b] - Ks[:, a, b], w) / l2(K[:, a, b], w)
            err = l2(fit.frequency_response(w)[:, a, b] - K[:, a, b], w) / l2(K[:, a, b], w)
            assert err < 0.05 + asym
    assert fit.is_stable and np.max(fit.eigenvalues.real) < -0.05
    chk = passivity.check_passivity(fit)
    assert chk.passive and chk.margin >= 0.0
    assert chk.low_frequency >= 0.0 and chk.high_frequency >= 0.0
    # an independent grid (linear, not the check's own) finds no violation either
    grid = np.linspace(1e-3, 60.0, 20001)
    lam = np.linalg.eigvalsh(fit.damping(grid) / np.sqrt(np.outer(fit.dof_scale,
                                                                   fit.dof_scale)))
    assert lam[:, 0].min() > -1e-9 * lam[:, -1].max()
    # K̂(0) = 0 is imposed: steady translation radiates nothing
    assert np.max(np.abs(fit.frequency_response(np.array([1e-9])))) < 1e-6 * fit.dof_scale.max()


def test_ogilvie_relation_from_damping_alone(box):
    # A(ω) − A∞ = −(1/ω) ∫ K(t) sin ωt dt with K from Capytaine's B(ω) only, against
    # Capytaine's own A(ω) − A∞. The data end at 6 rad/s where B is still 6 % (heave) to
    # 70 % (yaw) of its peak, so the unknown true tail dominates the error: with the ω⁻²
    # tail the L2 errors measured 1.6-3.9 %, bound 5 %; truncating at 6 rad/s gives 13-17 %
    # for surge, sway and yaw (checked, so the tail is shown to matter). Sine transform by
    # the trapezoid rule, Δt = 0.01 s (ω Δt ≤ 0.06: 3e-4 relative), to 100 s (K ~ 1e-4).
    w, A, B, A_inf = box["omega"], box["A"], box["B"], box["A_inf"]
    t = np.linspace(0.0, 100.0, 10001)
    q = np.full(t.size, t[1] - t[0])
    q[[0, -1]] /= 2
    S = np.sin(np.outer(w, t)) * q

    def added(tail):
        K = memory.retardation_kernel(w, B, t, tail_exponent=tail)
        return -np.einsum("wt,tij->wij", S, K) / w[:, None, None]

    ref = A - A_inf
    dA, dA_cut = added(2.0), added(None)
    for i, j in [(0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (5, 5), (1, 3), (1, 5), (0, 4)]:
        assert l2(dA[:, i, j] - ref[:, i, j], w) < 0.05 * l2(ref[:, i, j], w), (i, j)
    for i in (2, 3, 4):
        assert l2(dA_cut[:, i, i] - ref[:, i, i], w) > 0.10 * l2(ref[:, i, i], w)


# -- passivity: detection and repair -------------------------------------------------------


def test_non_passive_fit_is_detected_and_repaired():
    w = np.linspace(0.1, 6.0, 60)
    s = 1j * w
    K = np.zeros((w.size, 6, 6), complex)
    K[:, 5, 5] = two_resonances(s)
    K[:, 1, 1] = 30.0 * two_resonances(s)
    K[:, 1, 5] = K[:, 5, 1] = -5.4 * two_resonances(s)  # det = (30 - 29.16) x heave²: PSD
    A_inf = np.eye(6)
    fit = memory.fit_radiation(w, A_inf + K.imag / w[:, None, None], K.real, A_inf, tol=1e-6,
                            passive=False)
    assert passivity.check_passivity(fit).passive
    # spoil it: a narrow negative-damping resonance at 2 rad/s in the coupling, which
    # makes B_35² > B_33 B_55 around there (the diagonals alone stay positive)
    bump = -0.03 * resonance(2.0e5, 2.0, 0.05, s)
    bad = []
    for e in fit.entries:
        if (e.i, e.j) == (1, 5):
            poles = np.concatenate([e.poles, [-0.1 + 2.0j * np.sqrt(1 - 0.05 ** 2)]])
            coeffs = rational._fit_residues(s, K[:, 1, 5] + bump, poles,
                                       *rational._entry_weights(w, K[:, 1, 5] + bump), True)
            e = memory.RadiationEntry(1, 5, poles, coeffs, 0.0, 0.0)
        bad.append(e)
    bad = memory.RadiationFit(tuple(bad), fit.dof_scale, w, fit.K_data, A_inf, fit.tol)
    chk = passivity.check_passivity(bad)
    assert not chk.passive and chk.margin < -1e-3 and abs(chk.omega_worst - 2.0) < 0.2
    Bw = bad.damping(np.array([chk.omega_worst]))[0]
    assert Bw[1, 1] > 0 and Bw[5, 5] > 0
    fixed = passivity.enforce_passivity(bad)
    after = passivity.check_passivity(fixed)
    assert after.passive and fixed.passivity_enforced
    np.testing.assert_array_equal(fixed.eigenvalues, bad.eigenvalues)  # poles kept
    # the repair is a small change: the coupling moves towards the (passive) data by part
    # of the bump, and the diagonals, passive each, move by less than the bump's size
    bump_rel = l2(bump, w) / l2(K[:, 1, 5], w)
    e = [x for x in fixed.entries if (x.i, x.j) == (1, 5)][0]
    assert e.error < bump_rel
    assert all(x.error < bump_rel for x in fixed.entries if x.i == x.j)


# -- the effect ----------------------------------------------------------------------------


class PrescribedMotion:
    """A body in a prescribed motion (no dynamics): R_WB(t) = R0 exp(θ(t) ê),
    θ̇ = a cos Ωt, so ω_B = a cos(Ωt) ê exactly, and v_Bcm_B = Re[v̂ e^{iΩt}] in body axes.
    Bo stays at the origin (the radiation force does not depend on position)."""

    def __init__(self, p_BoBcm_B, R0, axis, a, v_hat, Omega):
        self.p, self.R0, self.e = np.asarray(p_BoBcm_B), R0, np.asarray(axis)
        self.a, self.v_hat, self.Omega = a, np.asarray(v_hat), Omega

    def V_B(self, t):
        return np.concatenate([self.a * np.cos(self.Omega * t) * self.e,
                               np.real(self.v_hat * np.exp(1j * self.Omega * t))])

    def R(self, t):
        from pydrake.common.eigen_geometry import AngleAxis

        theta = self.a / self.Omega * np.sin(self.Omega * t)
        return self.R0.multiply(RotationMatrix(AngleAxis(theta, self.e)))

    def world(self, t):
        """(R_WB (3, 3), ω_WB (3,), v_WBo (3,)) in W, as the plant gives them."""
        R = self.R(t)
        V = self.V_B(t)
        w_W = R.multiply(V[:3])
        v_Bo = R.multiply(V[3:]) - cross3(w_W, R.multiply(self.p))
        return np.ascontiguousarray(R.matrix()), w_W, v_Bo


def integrate_memory(sys, motion, area, t_end, h=0.02):
    """(t, x) of the effect's states from rest on the grid 0, h, …, t_end: ẋ =
    `Radiation.state_derivative` for the prescribed motion and the wetted area S(t) (its
    `gains`), integrated by scipy (DOP853, rtol 1e-10)."""
    def xdot(t, x):
        R, w, v = motion.world(t)
        g_in, _ = sys.gains([area(t)])
        return sys.state_derivative(x, R[None], w[None], v[None], g_in)

    t = np.linspace(0.0, t_end, int(round(t_end / h)) + 1)
    sol = solve_ivp(xdot, (0.0, t_end), np.zeros(sys.num_states), method="DOP853", t_eval=t,
                    rtol=1e-10, atol=1e-14)
    assert sol.success, sol.message
    return sol.t, sol.y.T


def radiation_force(sys, x, area):
    """(n, 6) F_B = [m_Bcm_B; f_B] of the one hull at each state x[k] and area area[k]."""
    return np.array([sys.body_force(xk, sys.gains([ak])[1])[0] for xk, ak in zip(x, area,
                                                                                  strict=True)])


class WettedAreas(Effect):
    """Stands in for the `WettedSurface` effect in a host: its result's `wetted_area`."""

    NAME = "wetted_surface"

    def __init__(self, areas):
        self.areas = np.asarray(areas, float)

    def calc(self, ev):
        return types.SimpleNamespace(wetted_area=self.areas)


def hosted(plant, effects):
    """(builder, host): ``plant`` (added first: its states come first in the Diagram),
    still water, and the force host of ``effects``."""
    builder = DiagramBuilder()
    builder.AddSystem(plant)
    waves = builder.AddSystem(Waves(WaveField.still()))
    return builder, HullForces.AddToBuilder(builder, plant, effects, waves)


def free_body_plant():
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("hull", SpatialInertia.SolidBoxWithMass(4.4e4, 12.3, 5.65, 2.5))
    plant.Finalize()
    return plant, body


P_CM = np.array([6.30, 0.0, 1.09])  # the module's Bcm in its frame M (CONVENTIONS.md)
S0 = 80.0


def test_steady_state_force_and_dissipation(box, box_fit):
    # Ω = 1.7 rad/s (a stored frequency, heave damping at its peak), a body rotating about
    # a tilted body axis and translating in all three body directions with phases, wetted
    # at 70 % of S0 (split scaling: the force is 0.7 of the full one). From rest, 60 s:
    # the slowest fitted pole decays as e^{-0.167 t} (5e-5 left). The effect's state
    # derivative integrated by scipy's DOP853 (rtol 1e-10), sampled every 0.02 s.
    k = int(np.argmin(np.abs(box["omega"] - 1.7)))
    Omega = float(box["omega"][k])
    plant, body = free_body_plant()
    hull = rad.RadiationHull("box", int(body.index()), P_CM, S0, 0, box_fit)
    sys = rad.Radiation([hull], 1)
    R0 = RotationMatrix(RollPitchYaw(0.1, 0.3, -0.4))
    axis = np.array([0.3, 1.0, 0.2]) / np.linalg.norm([0.3, 1.0, 0.2])
    v_hat = np.array([0.3, 0.1j, 0.5 + 0.2j])
    motion = PrescribedMotion(P_CM, R0, axis, 0.05, v_hat, Omega)
    t, x = integrate_memory(sys, motion, lambda t: 0.7 * S0, 60.0)
    F = radiation_force(sys, x, np.full(t.size, 0.7 * S0))
    T = 2 * np.pi / Omega
    last = t >= t[-1] - T - 1e-9
    V_hat = np.concatenate([0.05 * axis, v_hat])
    Kfit = box_fit.frequency_response(np.array([Omega]))[0]
    expect = -0.7 * np.real(np.outer(np.exp(1j * Omega * t[last]), Kfit @ V_hat))
    # the fit's steady state, to integration and transient error
    assert np.max(np.abs(F[last] - expect)) < 1e-4 * np.max(np.abs(expect))  # 1.3e-7 seen
    # Capytaine's: damping B(Ω) v and the added-mass correction iΩ (A(Ω) − A∞) v, to the
    # fit's accuracy at this frequency (its L2 errors are ≤ 4 %; measured here 1.4 %)
    Kcap = box["B"][k] + 1j * Omega * (box["A"][k] - box["A_inf"])
    Kcap = 0.5 * (Kcap + Kcap.T)
    cap = -0.7 * np.real(np.outer(np.exp(1j * Omega * t[last]), Kcap @ V_hat))
    assert np.linalg.norm(F[last] - cap) < 0.05 * np.linalg.norm(cap)
    # energy dissipated over a cycle, −∮ F·V dt = T × the mean of the power P(t) = −F·V,
    # which in steady state is c0 + c1 cos 2Ωt + c2 sin 2Ωt exactly: c0 by least squares
    # over the last two periods; expected (T/2) s Re(V̂ᴴ K̂ V̂) > 0
    two = t >= t[-1] - 2 * T
    V2 = np.array([motion.V_B(tk) for tk in t[two]])
    P = -np.sum(F[two] * V2, axis=1)
    basis = np.stack([np.ones(P.size), np.cos(2 * Omega * t[two]), np.sin(2 * Omega * t[two])],
                     axis=1)
    coef, *_ = np.linalg.lstsq(basis, P, rcond=None)
    assert np.max(np.abs(basis @ coef - P)) < 1e-4 * np.max(np.abs(P))  # that form indeed
    E = T * float(coef[0])
    E_fit = 0.5 * T * 0.7 * float(np.real(np.conj(V_hat) @ Kfit @ V_hat))
    E_cap = 0.5 * T * 0.7 * float(np.real(np.conj(V_hat) @ box["B"][k] @ V_hat))
    assert E > 0.0
    assert abs(E - E_fit) < 1e-4 * E_fit
    assert abs(E_fit - E_cap) < 0.05 * E_cap  # 0.15 % measured
    # the wrenches: F_B turned to W, moment shifted from Bcm to Bo; the same from the
    # host's ports (its `radiation.*` outputs and the plant's `spatial_force` list) for
    # the body at the final pose and velocity with the final memory state
    R, w, v = motion.world(t[-1])
    Rm = motion.R(t[-1])
    F_W = SpatialForce(Rm.multiply(F[-1, :3]), Rm.multiply(F[-1, 3:]))
    expect_Bo = F_W.Shift(-Rm.multiply(P_CM)).get_coeffs()
    tol = dict(rtol=1e-12, atol=1e-9 * np.abs(expect_Bo).max())
    np.testing.assert_allclose(sys.wrenches_of(x[-1], R[None], sys.gains([0.7 * S0])[1])[0],
                               expect_Bo, **tol)
    builder, host = hosted(plant, [WettedAreas([0.7 * S0]), sys])
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    pctx = plant.GetMyMutableContextFromRoot(ctx)
    plant.SetFreeBodyPose(pctx, body, RigidTransform(Rm, np.zeros(3)))
    plant.SetFreeBodySpatialVelocity(pctx, body, SpatialVelocity(w, v))
    hctx = host.GetMyMutableContextFromRoot(ctx)
    hctx.SetContinuousState(x[-1])
    np.testing.assert_allclose(host.GetOutputPort("radiation.radiation_force").Eval(hctx),
                               F[-1], rtol=1e-12, atol=1e-12 * np.abs(F[-1]).max())
    np.testing.assert_allclose(host.GetOutputPort("radiation.wrenches").Eval(hctx),
                               expect_Bo, **tol)
    (F_list,) = host.GetOutputPort("spatial_force").Eval(hctx)
    assert int(F_list.body_index) == int(body.index())
    np.testing.assert_allclose(F_list.F_Bq_W.get_coeffs(), expect_Bo, **tol)


def varying_area(t):
    """Wetted area S(t) = S0 (0.5 + 0.5 sin 2.3t)², wetting and drying fully every 2.7 s."""
    return S0 * (0.5 + 0.5 * np.sin(2.3 * t)) ** 2


def test_split_scaling_stays_passive_while_wetting_varies(box_fit):
    # With s(t) = S/S0 varying between 0 and 1 at a frequency unrelated to the motion's,
    # the work done on the water from rest, W(t) = −∫₀ᵗ F·V dt, must stay ≥ 0 at every t
    # (docs/radiation.md: ∫ y·(√s V) ≥ 0, the fit's passivity). Checked every 0.02 s over
    # 20 s by the trapezoid rule on P = −F·V (its error ~ 1e-4 of the peak work rate, far
    # below the margins seen; the minimum of W over t > 0.5 s is asserted well above it).
    plant, body = free_body_plant()
    hull = rad.RadiationHull("box", int(body.index()), P_CM, S0, 0, box_fit)
    sys = rad.Radiation([hull], 1)
    axis = np.array([0.0, 1.0, 0.0])
    motion = PrescribedMotion(P_CM, RotationMatrix(), axis, 0.05, np.array([0.4, 0.0, 0.6j]),
                              1.7)
    t, x = integrate_memory(sys, motion, varying_area, 20.0)
    F = radiation_force(sys, x, varying_area(t))
    P = -np.sum(F * np.array([motion.V_B(tk) for tk in t]), axis=1)
    W = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(t))])
    assert W[-1] > 0.0
    assert W.min() > -1e-4 * np.abs(P).max() * t[-1]
    assert W[t > 0.5].min() > 0.0


def test_dry_hull_keeps_no_memory_with_split_scaling(box_fit):
    # While dry (S = 0), "split" scales the input to zero: the states do not integrate the
    # motion (ẋ = A x), and no force. "output" (F = −(S/S0) C x only) integrates the dry
    # motion: its memory would act as soon as the hull touches the water.
    plant, body = free_body_plant()
    hull = rad.RadiationHull("box", int(body.index()), P_CM, S0, 0, box_fit)
    R = np.eye(3)[None]  # the plant's default pose, with this spatial velocity
    w, v = np.array([[0.1, -0.2, 0.3]]), np.array([[1.0, 0.5, -2.0]])
    out = {}
    for wetting in ("split", "output"):
        sys = rad.Radiation([hull], 1, wetting=wetting)
        x = np.zeros(sys.num_states)  # the default state
        g_in, g_out = sys.gains([0.0])
        xdot = sys.state_derivative(x, R, w, v, g_in)
        assert not np.any(sys.wrenches_of(x, R, g_out))
        out[wetting] = np.abs(xdot).max()
    assert out["split"] == 0.0 and out["output"] > 0.1 * rad.STATE_SCALE  # scaled states
    with pytest.raises(DrakeLaunchError, match="wetting"):
        rad.Radiation([hull], 1, wetting="input")


def test_compact_kernels_match_dense_realisation(box_fit):
    # The derivative and output loops (compact block form) against the dense A_r x + B_r u,
    # C_r x, with V_B and the W/Bo conversion done independently here (numpy, Drake's
    # SpatialForce.Shift), two hulls in tilted poses.
    rng = np.random.default_rng(1)
    hulls = [rad.RadiationHull(f"h{k}", k + 1, P_CM * (k + 1), S0, 0, box_fit)
             for k in range(2)]
    sys = rad.Radiation(hulls, 1)
    x = rng.normal(size=sys.n_states)
    R = np.array([RotationMatrix(RollPitchYaw(*rng.normal(size=3))).matrix() for _ in hulls])
    w, v = rng.normal(size=(2, 3)), rng.normal(size=(2, 3))
    g = np.array([0.3, 1.1])
    p = np.array([h.p_BoBcm_B for h in hulls])
    wB = np.array([R[k].T @ w[k] for k in range(2)])
    VB = np.concatenate([wB, np.array([R[k].T @ v[k] + np.cross(wB[k], p[k])
                                       for k in range(2)])], axis=1)
    xdot = rad._derivative_kernel(x, R, w, v, p, g, sys._diag, sys._off, sys._partner,
                                  sys._b, sys._inp)
    dense = sys.A @ x + sys.B @ (VB * g[:, None]).reshape(-1)
    np.testing.assert_allclose(xdot, dense, rtol=1e-12, atol=1e-12 * np.abs(dense).max())
    W = rad._wrench_kernel(R, x, sys._c, sys._out, p, g)
    y = (sys.C @ x).reshape(2, 6)
    for k in range(2):
        F_W = SpatialForce(-g[k] * R[k] @ y[k, :3], -g[k] * R[k] @ y[k, 3:])
        ref = F_W.Shift(-R[k] @ p[k]).get_coeffs()
        np.testing.assert_allclose(W[k], ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_linearisation_sees_the_radiation_states(box_fit):
    # A free body (no gravity, no other force) with its radiation force fed back, hosted
    # by `HullForces`, linearised by the package's central differences at rest: the
    # radiation block of the Jacobian is A_r and its input block B_r (the body at the
    # identity pose, so V_B = [ω; v_Bcm]); and all modes are stable or neutral (passive
    # memory on a free mass dissipates: no eigenvalue with a positive real part beyond
    # rounding).
    plant, body = free_body_plant()
    hull = rad.RadiationHull("box", int(body.index()), np.zeros(3), S0, 0, box_fit)
    builder, host = hosted(plant, [WettedAreas([S0]), rad.Radiation([hull], 1)])
    builder.Connect(host.get_spatial_force_output_port(),
                    plant.get_applied_spatial_force_input_port())
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    n_plant = plant.num_multibody_states()
    n = ctx.get_continuous_state_vector().size()
    assert n == n_plant + box_fit.n_states
    J, _, err = central_difference(diagram, ctx)
    Ar, Br, Cr = box_fit.state_space
    # the plant's states come first in the Diagram (added first): q (7), v (6), then x,
    # integrated as x' = STATE_SCALE x (the input block scaled, the same force)
    r = slice(n_plant, n)
    Br = Br * rad.STATE_SCALE
    np.testing.assert_allclose(J[r, r], Ar, atol=1e-6 * np.abs(Ar).max())
    np.testing.assert_allclose(J[r, 7:13], Br, atol=1e-6 * np.abs(Br).max())
    eig = np.linalg.eigvals(J[7:, 7:])  # velocities and radiation states
    assert eig.real.max() < 1e-6


def dataclasses_replace(obj, **kw):
    import dataclasses
    return dataclasses.replace(obj, **kw)
