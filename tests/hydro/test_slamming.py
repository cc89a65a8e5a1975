"""Slamming: a flat-bottomed box dropped onto calm water, heeled 10° so that its bottom
wets progressively, against a momentum solution of the same added-mass law computed
here; and the effect switches."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.hydro.reference import AddedMassHull
from drake_launch.hydro.slamming import Slamming
from drake_launch.output.write import timeseries_csv
from drake_launch.scenario.load import load_scenario
from drake_launch.sim.run import run_launch
from tests.conftest import REPO, SCENARIO1, Rz, box_evaluation, make_scenario

PHI = math.radians(10.0)
W0 = -3.0  # vertical speed at first touch [m/s]
A_ISO = 43626.0  # isotropic translational added mass at the reference wetted area [kg]


def drop_scenario():
    # Rotation is frozen by a huge inertia (fixture `rotation_frozen_by_inertia`) and the
    # added mass is isotropic in translation, so the box falls straight at a fixed heel: a
    # one-degree-of-freedom problem.
    s = make_scenario(
        "ramp.lock_angle_deg=20", "effects.contact=false", "effects.drag=false",
        "initial.module.placement=pose", "module.center_of_mass=[6.15, 0.0, 1.25]",
        "module.inertia=[1e12, 1e12, 1e12]",
        f"module.added_mass=[{A_ISO}, {A_ISO}, {A_ISO}, 0, 0, 0]",
        "simulation.duration=0.3", "simulation.sample_rate=1000",
        "initial.module.rpy_deg=[10, 0, 0]", f"initial.module.velocity=[0, 0, {W0}]")
    m = s.module
    R = np.array([[1, 0, 0], [0, math.cos(PHI), -math.sin(PHI)],
                  [0, math.sin(PHI), math.cos(PHI)]])
    corners = np.array([[0, y, z] for y in (-m.breadth / 2, m.breadth / 2) for z in (0, m.height)])
    z_low = (corners @ R.T)[:, 2].min()
    s.initial.module.position = [60.0, 0.0, 1e-3 - z_low]  # lowest edge 1 mm above water
    return s


def wedge_geometry(d, L, B):
    """Immersed volume, wetted area and dS/dd of the heeled box at penetration d of its
    lowest edge, while only the bottom and one side wall are wet (d < B sin φ): the
    section is a right triangle with legs d/sin φ (bottom) and d/cos φ (wall)."""
    d = max(d, 0.0)
    bw, sw = d / math.sin(PHI), d / math.cos(PHI)
    a = 0.5 * bw * sw
    return L * a, L * (bw + sw) + 2 * a, L * (1 / math.sin(PHI) + 1 / math.cos(PHI)) \
        + 4 * d / math.sin(2 * PHI)


@pytest.mark.usefixtures("rotation_frozen_by_inertia")
def test_drop_matches_the_momentum_solution():
    s = drop_scenario()
    m, env = s.module, s.environment
    L, B = m.length, m.breadth
    rho, g = env.water_density, env.gravity
    # S0: the wetted area floating level at T = M/(ρ L B), by hand.
    T = m.mass / (rho * L * B)
    S0 = L * B + 2 * (L + B) * T
    ld = make_launch_diagram(s)
    (hull,) = [h for h in ld.effects["added_mass"].hulls if h.name == "module"]
    assert hull.S0 == pytest.approx(S0, rel=1e-9)

    def rhs(t, y):
        # (M + A) dw/dt = −M g + ρ g V − (dA/dt) w with A = A0 S/S0 and dA/dt only > 0:
        # the momentum balance of body and entrained water, d/dt[(M + A) w] = F.
        z, w = y
        V, S, dS = wedge_geometry(-z, L, B)
        Adot = A_ISO * max(dS * (-w), 0.0) / S0 if -z > 0 else 0.0
        return [w, (-m.mass * g + rho * g * V - Adot * w) / (m.mass + A_ISO * S / S0)]

    sol = solve_ivp(rhs, (0.0, 0.3), [1e-3, W0], rtol=1e-11, atol=1e-12, dense_output=True,
                    max_step=1e-4)
    t_ref = np.linspace(0.0, 0.3, 3001)
    z_ref, w_ref = sol.sol(t_ref)
    assert -z_ref.min() < B * math.sin(PHI)  # stays in the wedge phase the formula covers
    F_ref = np.array([A_ISO * max(wedge_geometry(-z, L, B)[2] * (-w), 0.0) / S0 * (-w)
                      if -z > 0 else 0.0 for z, w in zip(z_ref, w_ref, strict=True)])
    i_ref = int(np.argmax(F_ref))

    r = run_launch(launch=ld)
    st = r.steps  # exact solution points of the integrator
    F = st["module_slamming_force_z"]
    k = int(np.argmax(F))
    # Peak: the model clips panels exactly and differentiates the wetted area along the
    # motion; 1 % covers that difference and the integrator's 1e-3 accuracy.
    assert F[k] == pytest.approx(F_ref[i_ref], rel=0.01)
    # The maximum is flat (within 0.1 % of the peak for ±10 ms), so its time is only
    # defined to about that: 15 ms.
    assert abs(st["time"][k] - t_ref[i_ref]) < 0.015
    # The whole history: force within 1 % of the peak, velocity within 0.2 %.
    F_at = np.interp(st["time"], t_ref, F_ref)
    assert np.max(np.abs(F - F_at)) < 0.01 * F_ref.max()
    np.testing.assert_allclose(st["module_vz"], np.interp(st["time"], t_ref, w_ref),
                               rtol=2e-3)
    # And the slamming really slows the entry: without it the box would be faster.
    assert st["module_vz"][-1] > W0


def test_off_switches_give_the_foundation_model_exactly():
    """Added mass and slamming off: the Diagram has none of their effects, and scenario 1
    gives the foundation model's timeseries to the last printed digit.

    tests/data/foundation_scenario1_3s.csv was written by the first model (hydrostatics,
    drag, contact, stop) once the output was recorded at the integrator's steps; any change
    to what the foundation computes shows up here."""
    s = load_scenario(SCENARIO1, ["simulation.duration=3.0", "simulation.sample_rate=50",
                                  "effects.added_mass=false", "effects.slamming=false"])
    ld = make_launch_diagram(s)
    assert "added_mass" not in ld.effects and "slamming" not in ld.effects
    r = run_launch(launch=ld)
    golden = (REPO / "tests" / "data" / "foundation_scenario1_3s.csv").read_text()
    # The golden file's columns in its own order (the timeseries groups its columns by the
    # system that declares them), printed as timeseries.csv prints them.
    got = timeseries_csv({k: r.columns[k] for k in golden.splitlines()[0].split(",")})
    assert got == golden


@pytest.mark.parametrize("U", [2.0, -1.5])
def test_slamming_of_a_box_wetting_its_walls_on_hand_built_arrays(U):
    """The `Slamming` effect on an `Evaluation` built by hand: a box L x B x H, yawed 20°,
    level at draught d and moving down at U. Its walls wet at the known rate
    Ṡ⁺ = 2 (L + B) U along the waterline (the bottom is already wholly wet), so with the
    translational added mass a I at the wetted part, F = −(Ṡ⁺/S0) a (v − 0) =
    2 (L + B) a U² / S0 upwards, acting where the area grows: the waterline's centroid,
    over the box's centre. Rising (U < 0) the walls dry: no force."""
    L, B, H, d, a = 8.0, 3.0, 2.0, 0.3, 4.0e4
    S0 = L * B + 2 * (L + B) * 0.5  # a reference draught of 0.5 m
    R, p = Rz(math.radians(20.0)), np.array([1.0, 2.0, -d])
    ev, stage, body = box_evaluation([L, B, H], R, p, v_WBo=[0.0, 0.0, -U])
    hull = AddedMassHull("box", 1, np.array([L / 2, B / 2, 0.8]), np.zeros((6, 6)), S0, 0,
                         A_C0=np.diag([0.0, 0.0, 0.0, a, a, a]))
    effect = Slamming(stage.bodies, [hull], stage.panel_set)
    result = effect.calc(ev)
    (W,) = effect.wrenches(result)
    rate = 2 * (L + B) * U
    # The face rates are central differences of areas exactly quadratic in the depth
    # (the waterline lies between two rows of vertices): round-off only, 1e-9 relative
    # covers the areas' ~1e-13 cancellation in a 0.2 mm step.
    np.testing.assert_allclose(effect.output("wetted_area_rate", result),
                               [rate, max(rate, 0.0)], rtol=1e-9)
    if U < 0:
        np.testing.assert_array_equal(W, np.zeros(6))
        return
    F = np.array([0.0, 0.0, 2 * (L + B) * a * U**2 / S0])
    G = p + R @ np.array([L / 2, B / 2, d])  # on the waterline, over the centre
    np.testing.assert_allclose(W[3:], F, rtol=0, atol=1e-9 * F[2])
    np.testing.assert_allclose(W[:3], np.cross(G - p, F), rtol=0, atol=1e-9 * F[2] * L)
