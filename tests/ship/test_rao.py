"""The RAO-prescribed ship: the hinge follows the table's amplitude and phase in a
single-component sea (at the encounter frequency when sailing), and the ramp and module
do not push it off its path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.errors import ScenarioError
from drake_launch.ship.rao import read_rao_table
from drake_launch.sim.run import run_launch
from tests.conftest import fit_sinusoid, make_scenario

# A made-up table: 2 directions x 2 periods, vessel axes (x forward, y port, z up).
ROWS = {  # (direction, period): {dof: (amp, phase_deg)}
    (0, 8): dict(surge=(0.3, 80), sway=(0, 0), heave=(0.7, 10), roll=(0, 0), pitch=(1.0, 95),
                 yaw=(0, 0)),
    (0, 10): dict(surge=(0.5, 85), sway=(0, 0), heave=(0.9, 5), roll=(0, 0), pitch=(0.8, 92),
                  yaw=(0, 0)),
    (180, 8): dict(surge=(0.4, -80), sway=(0, 0), heave=(0.6, 20), roll=(0, 0),
                   pitch=(1.2, -100), yaw=(0, 0)),
    (180, 10): dict(surge=(0.6, -85), sway=(0, 0), heave=(0.8, 12), roll=(0, 0),
                    pitch=(0.9, -96), yaw=(0, 0)),
}
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def write_table(path):
    head = "direction_deg,period_s," + ",".join(f"{d}_amp,{d}_phase_deg" for d in DOFS)
    lines = ["# test table", head]
    for (b, T), v in ROWS.items():
        lines.append(f"{b},{T}," + ",".join(f"{v[d][0]},{v[d][1]}" for d in DOFS))
    path.write_text("\n".join(lines) + "\n")
    return path


def expected(dof, direction, T):
    """The table's complex RAO at period T between the 8 s and 10 s rows (linear)."""
    w = (T - 8) / 2
    h8 = ROWS[(direction, 8)][dof]
    h10 = ROWS[(direction, 10)][dof]
    H = [a * np.exp(-1j * math.radians(p)) for a, p in (h8, h10)]
    return (1 - w) * H[0] + w * H[1]


def rao_scenario(table, *extra):
    return make_scenario(
        "ship.motion=rao", f"ship.rao_table={table}", "ship.rao_origin=[0, 0, 0]",
        "effects.waves=true", "waves.sea=regular", "waves.regular.height=2.0",
        "waves.regular.period=9.0", "waves.regular.direction_deg=0", "waves.ramp_time=0",
        "simulation.duration=30", "simulation.sample_rate=20", *extra)


@pytest.mark.slow
@pytest.mark.parametrize("speed,T", [(0.0, 9.0), (1.0, 9.5)])
def test_hinge_follows_the_table_in_head_seas(tmp_path, speed, T):
    table = write_table(tmp_path / "rao.csv")
    # Waves running aft along +x_W meet the ship head on: relative direction 180. At
    # 1 m/s the 9.5 s wave is met every 8.9 s, inside the table's 8–10 s.
    s = rao_scenario(table, f"ship.forward_speed={speed}", f"waves.regular.period={T}")
    ld = make_launch_diagram(s)
    r = run_launch(launch=ld)
    a = 1.0
    w = 2 * math.pi / T
    k = w**2 / s.environment.gravity
    we = w + speed * k  # encounter frequency: ω − k·U with U = −speed x̂, k along +x
    Te = 2 * math.pi / we
    X = r.poses["ship"]
    t = r.time
    # Wave crest phase at the moving origin: ζ = a cos(we t − ψ), ψ = k x0 + φ = 0.
    heave = X[:, 2, 3] - s.ship.hinge_height
    surge_S = X[:, 0, 3] + speed * t  # minus the steady advance
    pitch_S = np.arctan2(X[:, 0, 2], X[:, 0, 0])  # rotation about +y_S
    for y, dof, sign in ((heave, "heave", 1.0), (surge_S, "surge", -1.0),
                         (pitch_S, "pitch", -1.0)):
        H = sign * expected(dof, 180, Te) * (math.pi / 180 if dof == "pitch" else 1.0)
        amp, lag = fit_sinusoid(t, y, we)
        assert amp == pytest.approx(a * abs(H), rel=0.01), dof
        # Phase lag behind the crest, to 1 degree.
        d = (lag - (-np.angle(H))) % (2 * math.pi)
        assert min(d, 2 * math.pi - d) < math.radians(1.0), dof


def test_ship_overtaking_the_waves_lags_the_wave_it_meets(tmp_path):
    """Following seas at 15 m/s, faster than the 5.83 s wave (c = 9.1 m/s): the encounter
    frequency ω − k·U is negative, the ship meets the crests from behind every 9 s. It
    must respond to the wave as it feels it, ζ(t) at its moving origin, with the table's
    phase lag behind that (not ahead of it, as a table phase applied at −|ω_e| would)."""
    table = write_table(tmp_path / "rao.csv")
    T = 5.83
    s = rao_scenario(table, "ship.forward_speed=15", f"waves.regular.period={T}",
                     "waves.regular.direction_deg=180", "module.present=false")
    ld = make_launch_diagram(s)
    r = run_launch(launch=ld)
    w = 2 * math.pi / T
    k = w**2 / s.environment.gravity
    we = w - 15.0 * k  # k = −k x̂, U = −15 x̂
    assert we < 0
    t = r.time
    # The wave it meets: the elevation at the RAO origin (the hinge) moving at −15 x̂.
    p0 = ld.ship_motion.p_R0
    zeta = np.array([ld.wave_field.elevation(np.array([[p0[0] - 15.0 * ti, p0[1], 0.0]]),
                                             ti)[0] for ti in t])
    heave = r.poses["ship"][:, 2, 3] - s.ship.hinge_height
    H = expected("heave", 0, 2 * math.pi / abs(we))
    amp_z, lag_z = fit_sinusoid(t, zeta, abs(we))
    amp_h, lag_h = fit_sinusoid(t, heave, abs(we))
    assert amp_z == pytest.approx(1.0, rel=1e-3)
    assert amp_h == pytest.approx(abs(H), rel=0.01)
    d = (lag_h - lag_z - (-np.angle(H))) % (2 * math.pi)
    assert min(d, 2 * math.pi - d) < math.radians(1.0)


def test_ramp_and_module_do_not_push_the_prescribed_ship(tmp_path):
    table = write_table(tmp_path / "rao.csv")
    s = rao_scenario(table, "simulation.duration=8")
    ld = make_launch_diagram(s)
    r = run_launch(launch=ld)
    motion = ld.ship_motion
    err = max(np.linalg.norm(r.poses["ship"][i][:3, 3] - motion.state(t)[0].translation())
              for i, t in enumerate(r.time))
    # The module lands on the ramp and slides off: the ship stays on its path to 1 mm.
    assert err < 1e-3
    assert r.summary["water_entry_time"] is not None


def test_sailing_ship_keeps_its_path_with_every_force_off():
    """Forward speed with the ramp locked and every effect off: no force effect at all, yet
    the ship is prescribed (constant speed) and must not fall under gravity."""
    off = [f"effects.{e}=false" for e in ("hydrostatics", "drag", "contact", "added_mass",
                                           "slamming", "waves", "wind")]
    s = make_scenario("ship.forward_speed=2.0", "ramp.lock_angle_deg=26",
                      "module.present=false", "simulation.duration=1.0", *off)
    ld = make_launch_diagram(s)
    assert "added_mass" in ld.effects  # the inertia solve holds the ship on its path
    r = run_launch(launch=ld)
    p = r.poses["ship"][:, :3, 3]
    p0 = ld.ship_motion.state(0.0)[0].translation()
    # Straight and level at 2 m/s astern-ward (-x_W), to 1 mm.
    np.testing.assert_allclose(p[:, 2], p0[2], atol=1e-3)
    np.testing.assert_allclose(p[:, 0], p0[0] - 2.0 * r.time, atol=1e-3)


def test_table_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("direction_deg,period_s,heave_amp\n0,8,1\n")
    with pytest.raises(ScenarioError, match=r"bad\.csv.*lacks the columns"):
        read_rao_table(bad)
    with pytest.raises(ScenarioError, match="not found"):
        read_rao_table(tmp_path / "none.csv")


def test_symmetric_extension(tmp_path):
    tab = read_rao_table(write_table(tmp_path / "rao.csv"))
    # 0–180 only: 180–360 mirrored; here just 0 and 180, both on the symmetry plane.
    h = tab([9.0], [180.0])[0]
    np.testing.assert_allclose(h[2], expected("heave", 180, 9.0))
    np.testing.assert_allclose(h[4], expected("pitch", 180, 9.0) * math.pi / 180)


def _one_direction_table(tmp_path, direction):
    cols = ["direction_deg", "period_s"] + [f"{d}_{k}" for d in
                                           ("surge", "sway", "heave", "roll", "pitch", "yaw")
                                           for k in ("amp", "phase_deg")]
    rows = [[direction, T] + [0.5, 0.0] * 6 for T in (5.0, 10.0)]
    p = tmp_path / "rao.csv"
    p.write_text(",".join(cols) + "\n" + "".join(",".join(map(str, r)) + "\n" for r in rows))
    return read_rao_table(p)


def test_waves_between_rao_directions_far_apart_are_warned_of(tmp_path):
    """A table of one direction (90 deg, mirrored to 270) has gaps of 180 deg, by hand:
    head seas (180 deg from the bow) fall in one, and the warning says so; the shipped
    box-ship table (every 15 deg) resolves every direction and gives none."""
    import warnings

    from drake_launch.ship.motion import _warn_direction_gap
    from drake_launch.ship.rao import RaoRangeWarning
    from tests.conftest import REPO

    one = _one_direction_table(tmp_path, 90.0)
    assert one.directions.tolist() == [90.0, 270.0]
    assert one.direction_gap([180.0, 0.0, 90.0, -90.0]).tolist() == [180.0, 180.0, 0.0, 0.0]
    with pytest.warns(RaoRangeWarning, match=r"100 % of the sea's variance.*180 deg from "
                                             r"the bow, in a gap of 180 deg"):
        _warn_direction_gap(one, np.array([180.0, 170.0]), np.array([1.0, 0.5]))
    box = read_rao_table(REPO / "scenarios" / "rao" / "box_ship_150m.csv")
    assert np.max(np.diff(box.directions)) <= 30.0
    with warnings.catch_warnings():
        warnings.simplefilter("error", RaoRangeWarning)
        _warn_direction_gap(box, np.linspace(-180.0, 180.0, 73), np.ones(73))
