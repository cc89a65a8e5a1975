"""The `bem` hydrodynamic model in the Diagram against results our time-domain
code did not produce: the free decay of the module box against the free decay computed in
the frequency domain from Capytaine's A(ω) and B(ω) directly, and against the single-dof
estimates ω²(M + A(ω)) = C, ζ = B/(2ω(M + A)) (its damping ratio identified by a
least-squares fit of one damped oscillation); the radiation fits of the shipped
coefficients against those coefficients; a launch that comes to rest.

The module floats free, its rotation centre at mid-length (heave and pitch decouple from
each other, and it floats level), drag and slamming off: only hydrostatics, the added
mass A∞ and the radiation memory act.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from scipy.integrate import cumulative_trapezoid

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.hydro.bem.coefficients import (
    bem_coefficients,
    heave_pitch_stiffness,
    natural_frequency,
    symmetrised,
)
from drake_launch.hydro.bem.memory import RadiationFitWarning, cached_fit
from drake_launch.hydro.bem.passivity import check_passivity
from drake_launch.hydro.bem.request import HEAVE, NAVAL_DOFS, PITCH, SURGE, scenario_bem_requests
from drake_launch.hydro.bem.solve import capytaine_body
from drake_launch.hydro.bem.store import find_stored, read_dataset
from drake_launch.model.layout import make_layout
from drake_launch.sim.run import run_launch
from tests.conftest import make_scenario

BEM = ("module.hydrodynamic_model=bem", "pontoon.hydrodynamic_model=bem")


def afloat(*extra):
    return make_scenario(
        *BEM, "ramp.lock_angle_deg=20", "effects.contact=false", "effects.drag=false",
        "effects.slamming=false", "initial.module.placement=pose",
        "module.center_of_mass=[6.15, 0.0, 1.09]", "simulation.sample_rate=100",
        "simulation.duration=10", *extra)


def coefficients(s):
    req = scenario_bem_requests(s, make_layout(s))["module"]
    return req, symmetrised(bem_coefficients(req), req.hull)


def frequency_domain_free_decay(c, dofs, M, C, x0, t, w_max=60.0, n=30001):
    """(n_t, k) motion in ``dofs`` (Drake indices) of a body released from rest at x0, from
    the frequency domain alone: held at x0 by the force C x0, which is removed at t = 0,
    x(t) = x0 − ∫_0^t h(τ) dτ C x0 with h the impulse response of
    G(iω) = (C − ω² (M + A(ω)) + iω B(ω))⁻¹, h(t) = (2/π) ∫ Re G(iω) cos ωt dω (causal).
    A and B are Capytaine's, linear between its frequencies (B from 0 at ω = 0), beyond
    the last one A → A∞ and B as ω⁻²; the integral by the trapezoid rule to w_max."""
    w = np.linspace(1e-6, w_max, n)  # ω = 0 left out: a free surge is singular there
    w_hi = c.omega[-1]
    k = len(dofs)
    A = np.empty((n, k, k))
    B = np.empty((n, k, k))
    tail = (w_hi / np.maximum(w, w_hi)) ** 2
    for a, i in enumerate(dofs):
        for b, j in enumerate(dofs):
            A[:, a, b] = np.where(w <= w_hi, np.interp(w, c.omega, c.A[:, i, j]),
                                  c.A_inf[i, j] + (c.A[-1, i, j] - c.A_inf[i, j]) * tail)
            B[:, a, b] = np.where(w <= w_hi,
                                  np.interp(w, np.r_[0.0, c.omega], np.r_[0.0, c.B[:, i, j]]),
                                  c.B[-1, i, j] * tail)
    G = np.linalg.inv(C[None] - w[:, None, None] ** 2 * (M[None] + A)
                      + 1j * w[:, None, None] * B)
    f = G.real @ (C @ x0)
    h = (2 / math.pi) * np.trapezoid(f[None] * np.cos(np.outer(t, w))[:, :, None], w, axis=1)
    return x0[None, :] - cumulative_trapezoid(h, t, initial=0.0, axis=0)


def period_and_damping(t, y):
    """(damped period, damping ratio) of a free decay released from rest at y[0]: the time
    to the next extremum of the same sign and the logarithmic decrement over it,
    ζ = δ / √(4π² + δ²) (extrema refined by a parabola through three samples)."""
    d = np.diff(y)
    ext = np.flatnonzero(d[:-1] * d[1:] < 0) + 1
    k = next(i for i in ext if np.sign(y[i]) == np.sign(y[0]))
    a, b, c_ = y[k - 1], y[k], y[k + 1]
    off = 0.5 * (a - c_) / (a - 2 * b + c_)
    t1, y1 = t[k] + off * (t[1] - t[0]), b - 0.25 * (a - c_) * off
    delta = math.log(y[0] / y1)
    return t1 - t[0], delta / math.sqrt(4 * math.pi**2 + delta**2)


@pytest.fixture(scope="module")
def decays():
    """Heave (released 2 cm low) and pitch (1°, about the centre of mass) free decays."""
    s = afloat()
    m, env = s.module, s.environment
    T = m.mass / (env.water_density * m.length * m.breadth)  # level draught
    s.initial.module.position = [60.0, 0.0, -T - 0.02]
    heave = run_launch(launch=make_launch_diagram(s))
    s = afloat("initial.module.rpy_deg=[0, 1.0, 0]")
    com = np.asarray(s.module.center_of_mass)
    R = RollPitchYaw(0.0, math.radians(1.0), 0.0).ToRotationMatrix()
    s.initial.module.position = list(RigidTransform([60.0, 0.0, -T]).multiply(com)
                                     - R.multiply(com))
    pitch = run_launch(launch=make_launch_diagram(s))
    return s, heave, pitch


@pytest.mark.slow
def test_free_decay_against_the_frequency_domain_solution(decays):
    """The time-domain model (A∞ + the fitted memory, `radiation.py`, through the Diagram's
    exact solve) against the frequency-domain free decay of the same Capytaine
    coefficients, in surge, heave and pitch together: the motions within 2 % of the
    release amplitude (the fit is within 5 % of K(iω) in L2, the response averages it;
    observed 0.8 % heave, 0.7 % pitch); their periods within 3 % and damping ratios within
    15 % of each other."""
    s, heave, pitch = decays
    req, c = coefficients(s)
    m = s.module
    C_heave, C_pitch = heave_pitch_stiffness(req)
    dofs = [SURGE, HEAVE, PITCH]
    M = np.diag([m.mass, m.mass, m.inertia[1]])
    C = np.diag([0.0, C_heave, C_pitch])
    z = heave["module_z"] - (heave["module_z"][0] + 0.02)  # from the equilibrium
    z_fd = frequency_domain_free_decay(c, dofs, M, C, np.array([0, -0.02, 0]), heave.time)[:, 1]
    th = np.radians(pitch["module_pitch_deg"])
    th_fd = frequency_domain_free_decay(c, dofs, M, C, np.array([0, 0, math.radians(1.0)]),
                                        pitch.time)[:, 2]
    assert np.max(np.abs(z - z_fd)) < 0.02 * 0.02
    assert np.max(np.abs(th - th_fd)) < 0.02 * math.radians(1.0)
    for t, y, y_fd in ((heave.time, z, z_fd), (pitch.time, th, th_fd)):
        T_td, zeta_td = period_and_damping(t, y)
        T_fd, zeta_fd = period_and_damping(t, y_fd)
        assert T_td == pytest.approx(T_fd, rel=0.03)
        assert zeta_td == pytest.approx(zeta_fd, rel=0.15)


def damped_oscillation_fit(t, y, zeta0, w0):
    """ζ of the one damped oscillation a e^{−ζ ω_n t} cos(ω_n √(1 − ζ²) t + φ) that fits
    the samples (t, y) best in least squares (scipy's `curve_fit`, bounded to 0 < ζ < 1 and
    ω_n > 0, started from ζ0, ω0): the usual identification of a free decay by one mode."""
    from scipy.optimize import curve_fit

    def one_mode(t, a, zeta, wn, phase):
        return a * np.exp(-zeta * wn * t) * np.cos(wn * np.sqrt(1 - zeta**2) * t + phase)

    p, _ = curve_fit(one_mode, t - t[0], y, p0=[y[0], zeta0, w0, 0.0],
                     bounds=([-np.inf, 1e-6, 1e-6, -math.pi], [np.inf, 0.999, np.inf, math.pi]))
    return p[1]


@pytest.mark.slow
def test_free_decay_against_the_single_dof_estimates(decays):
    """The issue's frequency-domain estimates of one uncoupled dof: ω_n from
    ω²(M + A(ω)) = C and ζ = B(ω_n) / (2 ω_n (M + A(ω_n))) (`natural_frequency`).

    - The free decay's period is the damped one, T_n / √(1 − ζ²): within 3 % in heave and
      pitch (observed +2.0 %, +1.2 %).
    - Its damping ratio, identified as that of the one damped oscillation fitted to the
      decay by least squares over the first n natural periods: within 15 % in heave and
      pitch for every window n = 2 … 4 (observed heave +8.8 … +13.6 %, pitch −2.6 …
      +10.5 %).
    - The same fits of the exact frequency-domain decay of the same coefficients
      (`frequency_domain_free_decay`) within 2 % of these (observed ≤ 0.7 %): the spread
      between windows and against the estimate is the single-dof estimate's, not the
      time-domain model's.

    Why windows from two periods: with B frequency-dependent the decay is not one
    exponential. It is the sum of the fitted model's modes (in pitch ζ = 0.18, 0.31, 0.39,
    of comparable weight), and its decrement grows from cycle to cycle, so the first cycle
    is dominated by that start-up. Pitch's first-cycle logarithmic decrement gives 0.093
    against the estimate's 0.124 (−25 %; a one-period fit −34 %, 1.5 periods −15 %), the
    exact frequency-domain decay the same; heave's first-cycle decrement is +3.7 %, and
    asserted, but its fits reach +13.6 %, 1.4 points inside the tolerance. The test fails
    with the memory force scaled by 0.8 (pitch fits −24 … −14 %, heave −16 … −12 %) or by
    1.2 (pitch +20 … +35 %, heave +37 … +42 %).
    """
    s, heave, pitch = decays
    req, c = coefficients(s)
    m = s.module
    C_heave, C_pitch = heave_pitch_stiffness(req)
    dofs = [SURGE, HEAVE, PITCH]
    M = np.diag([m.mass, m.mass, m.inertia[1]])
    C = np.diag([0.0, C_heave, C_pitch])
    z = heave["module_z"] - (heave["module_z"][0] + 0.02)
    z_fd = frequency_domain_free_decay(c, dofs, M, C, np.array([0, -0.02, 0]), heave.time)[:, 1]
    th = np.radians(pitch["module_pitch_deg"])
    th_fd = frequency_domain_free_decay(c, dofs, M, C, np.array([0, 0, math.radians(1.0)]),
                                        pitch.time)[:, 2]
    for dof, inertia, K, t, y, y_fd in ((HEAVE, m.mass, C_heave, heave.time, z, z_fd),
                                        (PITCH, m.inertia[1], C_pitch, pitch.time, th,
                                         th_fd)):
        wn, _, _, zeta = natural_frequency(c, dof, inertia, K)
        T, z1 = period_and_damping(t, y)
        assert T == pytest.approx(2 * math.pi / wn / math.sqrt(1 - zeta**2), rel=0.03)
        if dof == HEAVE:
            assert z1 == pytest.approx(zeta, rel=0.15)
        for n in (2.0, 2.5, 3.0, 3.5, 4.0):
            keep = t - t[0] <= n * 2 * math.pi / wn
            zeta_fit = damped_oscillation_fit(t[keep], y[keep], zeta, wn)
            assert zeta_fit == pytest.approx(zeta, rel=0.15), (dof, n, zeta_fit, zeta)
            zeta_fd = damped_oscillation_fit(t[keep], y_fd[keep], zeta, wn)
            assert zeta_fit == pytest.approx(zeta_fd, rel=0.02), (dof, n, zeta_fit, zeta_fd)


@pytest.mark.parametrize("hull", ["module", "pontoon"])
def test_radiation_fit_of_the_shipped_coefficients(hull):
    """The state-space memory of the shipped BEM data: its frequency response within 5 %
    (L2 over the stored frequencies, trapezoid weights) of B(ω) and of A(ω) − A∞ for every
    kept entry, computed here from the realisation; stable; passive on a dense grid. The
    data are the symmetric parts (B_ij + B_ji)/2: radiation is reciprocal, and the rest is
    the BEM mesh's own asymmetry (up to 7 % for the tilted pontoon, `bem.coefficients`)."""
    s = make_scenario(*BEM)
    req = scenario_bem_requests(s, make_layout(s))[hull]
    c = symmetrised(bem_coefficients(req), req.hull)
    fit = cached_fit(c, tol=s.hydrodynamics.radiation_tolerance,
                     max_order=s.hydrodynamics.radiation_max_order)
    assert fit.is_stable
    A_r, B_r, C_r = fit.state_space
    w = c.omega
    K = np.array([C_r @ np.linalg.solve(1j * wi * np.eye(A_r.shape[0]) - A_r, B_r) for wi in w])
    dw = np.zeros_like(w)
    dw[1:] += 0.5 * np.diff(w)
    dw[:-1] += 0.5 * np.diff(w)
    for e in fit.entries:
        i, j = e.i, e.j
        Bd = 0.5 * (c.B[:, i, j] + c.B[:, j, i])
        Ad = 0.5 * (c.A[:, i, j] + c.A[:, j, i]) - 0.5 * (c.A_inf[i, j] + c.A_inf[j, i])
        eB = math.sqrt(np.sum(dw * (K[:, i, j].real - Bd) ** 2) / np.sum(dw * Bd**2))
        eA = math.sqrt(np.sum(dw * (K[:, i, j].imag / w - Ad) ** 2) / np.sum(dw * Ad**2))
        assert eB < 0.05 and eA < 0.05, (e.i, e.j, eB, eA)
    assert check_passivity(fit).passive


@pytest.mark.slow
def test_a_bem_launch_comes_to_rest_after_it_leaves_the_ramp():
    """Scenario 1 with the BEM model: the radiation memory takes the motion out of the
    water; 30 s after the last ramp contact the module's heave speed is below 0.01 m/s
    (observed 2e-6 m/s). The paper model, with no radiation damping, still
    heaves at ~0.2 m/s then: the test can tell them apart."""
    from drake_launch.scenario.load import load_scenario
    from tests.conftest import REPO

    over = ["simulation.duration=40", "simulation.sample_rate=20"]
    for name, limit in (("scenario1_bem.yaml", None), ("scenario1_still_water.yaml", 0.05)):
        r = run_launch(load_scenario(REPO / "scenarios" / name, over))
        t_last = r.summary["last_ramp_contact_end_time"]
        assert t_last is not None and t_last < 10.0
        vz = np.abs(r["module_vz"][r.time >= t_last + 30.0])
        if limit is None:
            assert vz.size and vz.max() < 0.01
        else:
            assert vz.max() > limit


@pytest.mark.slow
@pytest.mark.parametrize("omega", [0.8, 1.6, 2.4])
def test_heave_rao_in_regular_head_waves_against_capytaine(omega):
    """The free module (BEM model: Froude–Krylov and hydrostatics from the panels,
    diffraction from BEM, radiation memory) in a regular wave of 5 cm amplitude running
    along its length: its steady heave amplitude per metre of wave against Capytaine's own
    RAO (`capytaine.post_pro.rao` of the shipped dataset, with Capytaine's hydrostatic
    stiffness and the module's rigid inertia), within 10 % (observed 0.05 %,
    1.1 %, 2.0 %), and its phase within 10° (the wave's phase at the module's mean
    position). At 2.4 rad/s the Froude–Krylov and diffraction forces nearly cancel (the RAO
    is 0.16): the memory fit's few per cent of error on K moves the small difference's
    phase most there (observed 6.8°)."""
    cpt = pytest.importorskip("capytaine")
    import xarray as xr

    from tests.conftest import fit_sinusoid

    s0 = make_scenario(*BEM)
    req = scenario_bem_requests(s0, make_layout(s0))["module"]
    ds = read_dataset(find_stored(req)).sel(omega=[omega])
    body = capytaine_body(req)
    body.mass = s0.module.mass
    dofs = list(NAVAL_DOFS)
    inertia = xr.DataArray(np.diag([s0.module.mass] * 3 + list(s0.module.inertia)),
                           dims=["influenced_dof", "radiating_dof"],
                           coords={"influenced_dof": dofs, "radiating_dof": dofs})
    ds = ds.assign(inertia_matrix=inertia,
                   hydrostatic_stiffness=body.compute_hydrostatic_stiffness(rho=req.rho,
                                                                            g=req.g))
    X = complex(cpt.post_pro.rao(ds, wave_direction=0.0).sel(
        omega=omega, radiating_dof="Heave").values)
    a, T = 0.05, 2 * math.pi / omega
    x0 = 60.0
    s = make_scenario(
        *BEM, "ramp.lock_angle_deg=20", "effects.contact=false", "effects.drag=false",
        "effects.slamming=false", "initial.module.placement=pose", "effects.waves=true",
        "waves.sea=regular", f"waves.regular.height={2 * a}", f"waves.regular.period={T}",
        f"waves.ramp_time={2 * T}", f"simulation.duration={12 * T}", "simulation.sample_rate=50")
    m, env = s.module, s.environment
    s.initial.module.position = [x0, 0.0, -m.mass / (env.water_density * m.length * m.breadth)]
    r = run_launch(launch=make_launch_diagram(s))
    keep = r.time > 7 * T  # the start-up ramp and the radiation's transient gone
    amp, lag = fit_sinusoid(r.time[keep], r["module_z"][keep], omega)
    assert amp / a == pytest.approx(abs(X), rel=0.10)
    # z = Re(a X e^{ik Δx} e^{−iωt}) = a|X| cos(ωt − arg X − k Δx): Δx the module's mean
    # displacement from the BEM's reference pose over the window (it drifts a little with
    # the waves' second-order force; k from deep-water dispersion).
    k = omega**2 / env.gravity
    dx = float(np.mean(r["module_x"][keep])) - s.module.center_of_mass[0]
    expected = np.angle(X) + k * dx
    d = (lag - expected + math.pi) % (2 * math.pi) - math.pi
    assert abs(math.degrees(d)) < 10.0


def test_a_fit_that_misses_its_tolerance_is_used_with_a_warning():
    """A valid scenario must run: when an entry misses `hydrodynamics.radiation_tolerance`
    up to `radiation_max_order` (the pontoon at a hinge 6 m above the water has its
    roll-yaw entry at 6.4 % at order 16), the fit the search ends with is kept, stable and
    passive, and the build warns once per such hull, naming the hull, the entries and both
    keys. Here the module's entries at order 2 at most."""
    s = make_scenario(*BEM, "hydrodynamics.radiation_max_order=2")
    with pytest.warns(RadiationFitWarning) as caught:
        ld = make_launch_diagram(s)
    text = [str(w.message) for w in caught if w.category is RadiationFitWarning]
    assert sum(t.startswith("radiation fit of the module hull: ") for t in text) == 1
    assert all("hydrodynamics.radiation_tolerance" in t
               and "hydrodynamics.radiation_max_order" in t for t in text)
    fits = {h.name: h.fit for h in ld.effects["radiation"].hulls}
    fit = fits["module"]
    assert not fit.within_tol and max(e.order for e in fit.entries) <= 2
    assert fit.is_stable and check_passivity(fit).passive
    r = run_launch(launch=ld, duration=0.5)
    assert np.all(np.isfinite(r["module_z"]))
