"""Ramp stability: equilibria against an independent moment balance, the linearisation
against a small-amplitude nonlinear simulation of the same Diagram and against Drake's
own Linearize, and a stability map on a real Dask cluster."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import RevoluteJoint, RevoluteSpring, SpatialInertia
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Linearize
from scipy.optimize import brentq

from drake_launch.sim.run import run_launch
from drake_launch.stability.equilibrium import stability_scenario
from drake_launch.stability.linearize import central_difference, linearize
from drake_launch.stability.maps import stability_map
from drake_launch.stability.study import ramp_stability
from tests.conftest import Ry, make_scenario
from tests.helpers import hinge_inertia, hinge_moment


def module_moment(theta, s, station):
    """Hinge moment of the module's weight resting on the deck at ``station`` (dry):
    its centre of mass at (station + x_G, 0, z_G − δ) in the ramp frame, δ the static node
    compression M g cos θ / (n E)."""
    m = s.module
    n_nodes = s.contact.nodes_along * s.contact.nodes_across
    delta = m.mass * s.environment.gravity * math.cos(theta) / (n_nodes * s.contact.stiffness)
    p = Ry(theta) @ np.array([station + m.center_of_mass[0], 0.0, m.center_of_mass[2] - delta])
    return p[0] * m.mass * s.environment.gravity  # (r × F)_y = −r_x F_z, F_z = −M g


@pytest.mark.parametrize("station", [None, 0.5])
def test_equilibrium_angle_matches_the_moment_balance(station):
    s = make_scenario()
    r = ramp_stability(s, station)
    assert r["converged"]

    def total(th):
        return hinge_moment(th, s) + (module_moment(th, s, station) if station is not None
                                      else 0.0)

    theta = brentq(total, math.radians(1), math.radians(35.9), xtol=1e-12)
    # The module's nodes and hook let it settle by a fraction of a millimetre beyond the
    # estimate δ above: 0.005° bounds that (and the ramp alone agrees to round-off).
    assert r["equilibrium_angle_deg"] == pytest.approx(math.degrees(theta), abs=5e-3)
    assert r["stable"] and not r["on_stop"] and r["pontoon"] == "partly immersed"
    # The restoring-moment slope is the balance's own slope.
    d = 1e-5
    slope = -(total(theta + d) - total(theta - d)) / (2 * d)
    assert r["restoring_moment_slope"] == pytest.approx(slope, rel=0.01)


def damped_fit(t, y, T_guess, zeta_guess):
    """(undamped period, damping ratio) of y(t) = A e^(−ζωt) cos(ω√(1−ζ²) t + φ) + c, by
    nonlinear least squares (scipy) over the whole record."""
    from scipy.optimize import curve_fit

    def model(t, A, w, z, ph, c):
        return A * np.exp(-z * w * t) * np.cos(w * math.sqrt(max(1 - z * z, 1e-12)) * t + ph) + c

    p0 = [np.ptp(y) / 2, 2 * math.pi / T_guess, zeta_guess, 0.0, y[-1]]
    p, _ = curve_fit(model, t, y, p0=p0, maxfev=20000)
    return 2 * math.pi / p[1], p[2]


@pytest.mark.slow
@pytest.mark.parametrize("station", [None, 0.5])
def test_linearised_pitch_matches_a_small_amplitude_simulation(station):
    # A hinge damper gives the pitch mode a damping ratio worth comparing (~0.1); drag and
    # slamming are quadratic and vanish in the linearisation, so the swing is kept small
    # (0.05°) for them to stay below 1 % of the linear damping.
    s = make_scenario("ramp.hinge_damping=6e6")
    r = ramp_stability(s, station)
    T_lin, z_lin = r["pitch_period"], r["pitch_damping_ratio"]
    assert 0.05 < z_lin < 0.3
    eq = r["_equilibrium"]
    sc = stability_scenario(s, station)
    sc.initial.ramp_angle_deg = math.degrees(eq.angle) + 0.05
    sc.simulation.duration = 6 * T_lin
    sc.simulation.sample_rate = 50.0
    if station is not None:
        # Start the module at its equilibrium pose relative to the ramp.
        sc.initial.module.station = eq.module[0]
    res = run_launch(sc)
    keep = res.time > 0.5 * T_lin  # after the faster modes' start-up transient
    T_sim, z_sim = damped_fit(res.time[keep], res["ramp_angle_deg"][keep], T_lin, z_lin)
    assert T_sim == pytest.approx(T_lin, rel=0.02)
    assert z_sim == pytest.approx(z_lin, rel=0.02)


def test_central_difference_agrees_with_drakes_linearize():
    """A Diagram Drake can convert to AutoDiffXd: a damped pendulum on a revolute spring."""
    b = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(b, 0.0)
    body = plant.AddRigidBody("bob", SpatialInertia.SolidBoxWithMass(50.0, 1.0, 0.2, 0.2))
    j = plant.AddJoint(RevoluteJoint("pin", plant.world_frame(), body.body_frame(),
                                     [0, 1, 0], damping=30.0))
    plant.AddForceElement(RevoluteSpring(j, 0.3, 4000.0))
    plant.Finalize()
    d = b.Build()
    ctx = d.CreateDefaultContext()
    # The pendulum's equilibrium: spring moment balances gravity (bob at its origin: none).
    plant.SetPositions(plant.GetMyMutableContextFromRoot(ctx), [0.3])
    A_ad = np.array(Linearize(d, ctx).A())
    A_fd, _, err = central_difference(d, ctx)
    np.testing.assert_allclose(A_fd, A_ad, rtol=1e-7, atol=1e-7)
    assert err < 1e-6
    # Our dispatcher takes the autodiff route here, and central differences for the
    # launch Diagram (Python force systems).
    assert linearize(d, ctx).method == "autodiff"


@pytest.mark.slow
def test_stability_map_on_a_dask_cluster():
    s = make_scenario()
    rows = stability_map(s, [7.0, 25.0], [None], [52.26], workers=2)
    by_h = {r["hinge_height"]: r for r in rows}
    assert by_h[7.0]["converged"] and by_h[7.0]["stable"]
    assert by_h[7.0]["equilibrium_angle_deg"] == pytest.approx(21.709, abs=1e-3)
    # 25 m up the pontoon cannot reach the water: the ramp hangs on its 36° stop.
    assert by_h[25.0]["on_stop"] and by_h[25.0]["pontoon"] == "dry"
    assert by_h[25.0]["equilibrium_angle_deg"] > 36.0


@pytest.mark.slow
def test_cli_stability_report(tmp_path):
    import json
    import subprocess
    import sys

    from tests.conftest import SCENARIO1

    p = subprocess.run([sys.executable, "-m", "drake_launch.cli", "stability", str(SCENARIO1),
                        "--station", "0.5", "--out", str(tmp_path)], capture_output=True,
                       text=True)
    assert p.returncode == 0, p.stderr
    rep = json.loads((tmp_path / "stability.json").read_text())
    for key in ("equilibrium_angle_deg", "restoring_moment_slope", "pitch_period",
                "pitch_damping_ratio", "eigenvalues", "modes", "stable", "on_stop", "pontoon"):
        assert key in rep
    assert len(rep["eigenvalues"]) >= 7  # 14 states, complex pairs listed once
    bad = subprocess.run([sys.executable, "-m", "drake_launch.cli", "stability",
                          str(SCENARIO1), "--map", "--hinge-heights", "x:y"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr


def test_hinge_damper_acts_on_the_whole_inertia():
    """ζ = c / (2 √(K (I + A))) with I the dry inertia about the hinge and A the hulls'
    added inertia about it (as in tests/hydro/test_added_mass.py): the damper must act
    against the inertia that includes the water, not the dry one alone."""
    c = 6e6
    s = make_scenario(f"ramp.hinge_damping={c}")
    r = ramp_stability(s, None)
    I, A = hinge_inertia(r["_equilibrium"].launch, s)
    K = r["restoring_moment_slope"]
    assert r["pitch_damping_ratio"] == pytest.approx(c / (2 * math.sqrt(K * (I + A))), rel=0.02)


@pytest.mark.slow
def test_pontoon_radiation_damps_the_ramp_pitch_as_the_linearisation_says():
    """With the BEM pontoon the linearisation includes the radiation memory's states and
    reports the ramp's pitch mode (the mode that carries a hinge-angle release,
    `study.pitch_mode`) with its physical damping ratio: against a small-amplitude
    nonlinear free decay of the same Diagram within 10 %, the period within
    2 %. The paper model has no radiation: its ratio is ~1e-6."""
    s = make_scenario("module.hydrodynamic_model=bem", "pontoon.hydrodynamic_model=bem")
    r = ramp_stability(s, None)
    T_lin, z_lin = r["pitch_period"], r["pitch_damping_ratio"]
    assert 0.005 < z_lin < 0.2
    assert ramp_stability(make_scenario(), None)["pitch_damping_ratio"] < 1e-4
    eq = r["_equilibrium"]
    sc = stability_scenario(s, None)
    sc.initial.ramp_angle_deg = math.degrees(eq.angle) + 0.05
    sc.simulation.duration = 9 * T_lin
    sc.simulation.sample_rate = 20.0
    res = run_launch(sc)
    # After the faster, more damped modes have gone (the next one, T ≈ 2.8 s, ζ ≈ 0.17,
    # is down to e^-3 by 1.6 T_lin).
    keep = res.time > 1.6 * T_lin
    T_sim, z_sim = damped_fit(res.time[keep], res["ramp_angle_deg"][keep], T_lin, z_lin)
    assert T_sim == pytest.approx(T_lin, rel=0.02)
    assert z_sim == pytest.approx(z_lin, rel=0.10)


def test_a_failed_map_point_is_counted_and_marked_apart_from_no_equilibrium():
    """A point whose study raised (its `error` filled) is reported as failed in the
    command's summary line and drawn with its own marker, not as 'no equilibrium'."""
    import warnings

    from drake_launch.stability.maps import failed, map_pngs, map_summary

    base = dict(module_station=None, pontoon_volume=52.26, equilibrium_angle_deg=20.0,
                on_stop=False, pontoon="partly immersed")
    rows = [dict(base, hinge_height=6.0, converged=False, error="radiation: ..."),
            dict(base, hinge_height=7.0, converged=True, stable=True),
            dict(base, hinge_height=8.0, converged=True, stable=False),
            dict(base, hinge_height=9.0, converged=False)]
    assert [failed(r) for r in rows] == [True, False, False, False]
    assert map_summary(rows) == ("4 points, 1 unstable, 1 failed (see the error column of "
                                 "stability_map.csv)")
    assert map_summary(rows[1:]) == "3 points, 1 unstable"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. Matplotlib ignoring a marker's edge colour
        png = map_pngs(rows, "test")["stability_map_ramp_alone.png"]
        # Every point plainly stable: no marks, no legend (nor Matplotlib's warning of one
        # without entries).
        plain = map_pngs([rows[1]], "test")["stability_map_ramp_alone.png"]
    assert png.startswith(b"\x89PNG") and plain.startswith(b"\x89PNG")


def test_a_map_counts_the_bem_solves_its_points_need(tmp_path, monkeypatch):
    """Before a map starts, the command says how many hull states have no stored BEM data
    (each a Capytaine solve of about a minute): none for the paper model or the shipped
    hinge height, one pontoon state per other hinge height (the module floats level
    whatever the ramp does: no state of its own per point)."""
    from drake_launch.cache import ENV
    from drake_launch.stability.maps import bem_solves_needed

    monkeypatch.setenv(ENV, str(tmp_path))  # an empty cache: only the shipped files
    bem_s = make_scenario("module.hydrodynamic_model=bem", "pontoon.hydrodynamic_model=bem")
    assert bem_solves_needed(make_scenario(), [6.0, 7.0], [None], [52.26]) == 0
    assert bem_solves_needed(bem_s, [7.0], [None, 0.5], [52.26]) == 0
    assert bem_solves_needed(bem_s, [6.0, 6.5, 7.0], [None, 0.5], [52.26]) == 2


def test_a_map_of_the_ramp_alone_takes_no_module_stations_by_default():
    """With module.present false and no --stations the map's stations are the ramp alone
    (the default stations, for a module, would each be refused); given stations are
    still checked."""
    import argparse

    from drake_launch.cli import DEFAULT_STATIONS, _map_axes
    from drake_launch.errors import ScenarioError

    def axes(s, stations):
        return _map_axes(argparse.Namespace(hinge_heights="6,7", pontoon_volumes="52.26",
                                            stations=stations, sea_level=0.0), s)

    alone = make_scenario("module.present=false")
    assert axes(alone, None)[1] == [None]
    assert axes(make_scenario(), None)[1] == [None, 0.5, 3.0, 6.0]
    assert DEFAULT_STATIONS == "none,0.5,3,6"
    with pytest.raises(ScenarioError, match="no module to place"):
        axes(alone, "none,3")
