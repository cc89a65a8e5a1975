"""Seas no wave model should be given: a regular wave steeper than breaking is refused,
a sea state steeper than observed seas and a sea beyond a hull's BEM frequencies are
warned of (`diagram.inputs.check_sea_steepness`, `hydro.diffraction`)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from drake_launch.diagram.inputs import SeaStateWarning, check_sea_steepness
from drake_launch.errors import ScenarioError
from drake_launch.waves import sea_states
from tests.conftest import make_scenario

G = 9.81


def test_breaking_height_is_michell_s_limit_in_deep_water_and_miche_s_in_shallow():
    """Deep water: H = 0.142 λ with λ = g T² / (2π) (no dispersion solve needed). Depth d:
    H = 0.142 λ tanh(k d), λ and k checked against ω² = g k tanh(k d) by hand here; in very
    shallow water it tends to 0.142 · 2π d = 0.89 d (the solitary-wave limit's order)."""
    T = 6.0
    assert sea_states.breaking_height(T, math.inf, G) == pytest.approx(
        0.142 * G * T**2 / (2 * math.pi), rel=1e-12)
    d = 10.0
    assert sea_states.breaking_height(T, d, G) == pytest.approx(_miche(T, d), rel=1e-9)
    assert sea_states.breaking_height(60.0, 0.5, G) == pytest.approx(0.142 * 2 * math.pi * 0.5,
                                                                     rel=2e-3)


def _miche(T, d):
    """0.142 λ tanh(k d) with k from ω² = g k tanh(k d) solved here by scipy's brentq."""
    from scipy.optimize import brentq

    w = 2 * math.pi / T
    k = brentq(lambda k: G * k * math.tanh(k * d) - w * w, 1e-6, 10.0, xtol=1e-15)
    return 0.142 * 2 * math.pi / k * math.tanh(k * d)


def _regular(H, T, *extra):
    return make_scenario("effects.waves=true", "waves.sea=regular", f"waves.regular.height={H}",
                         f"waves.regular.period={T}", *extra)


def test_a_regular_wave_steeper_than_breaking_is_refused_naming_the_key_and_the_limit():
    T = 4.0
    H_max = 0.142 * G * T**2 / (2 * math.pi)  # 3.545 m
    check_sea_steepness(_regular(0.99 * H_max, T), "s.yaml")
    with pytest.raises(ScenarioError) as e:
        check_sea_steepness(_regular(1.01 * H_max, T), "s.yaml")
    msg = str(e.value)
    assert msg.startswith("s.yaml: key 'waves.regular.height'") and f"{H_max:.3g} m" in msg
    # Finite depth lowers the limit (3 m of water: 2.04 m, not 3.55 m).
    H3 = _miche(T, 3.0)
    assert H3 < 0.6 * H_max
    check_sea_steepness(_regular(0.99 * H3, T, "environment.water_depth=3.0"))
    with pytest.raises(ScenarioError, match=f"at most {H3:.3g} m"):
        check_sea_steepness(_regular(1.01 * H3, T, "environment.water_depth=3.0"))


def test_a_sea_steeper_than_observed_seas_is_warned_of_not_refused():
    """Hs/λp above 1/15 (severe seas lie near 1/16 to 1/20): Hs 6 m at Tp 6 s is 1/9.4;
    the shipped rough head seas (Hs 3 m, Tp 8 s) are 1/33."""
    def spectrum(hs, tp):
        return make_scenario("effects.waves=true", "waves.sea=spectrum",
                             f"waves.spectrum.hs={hs}", f"waves.spectrum.tp={tp}")

    with pytest.warns(SeaStateWarning, match=r"Hs/lambda_p = 1/9\.37"):
        check_sea_steepness(spectrum(6.0, 6.0))
    with pytest.warns(SeaStateWarning):  # just above the threshold
        check_sea_steepness(spectrum(1.01 * G * 8.0**2 / (2 * math.pi) / 15, 8.0))
    lam = G * 8.0**2 / (2 * math.pi)
    assert 3.0 / lam == pytest.approx(1 / 33.4, rel=1e-2)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SeaStateWarning)
        check_sea_steepness(spectrum(3.0, 8.0))
        # just below the threshold: no warning
        check_sea_steepness(spectrum(0.99 * G * 8.0**2 / (2 * math.pi) / 15, 8.0))


def _table(tmp_path, rows):
    path = tmp_path / "comps.csv"
    path.write_text("amplitude_m,period_s,phase_deg,direction_deg\n"
                    + "".join(f"{a},{T},0,0\n" for a, T in rows))
    return make_scenario("effects.waves=true", "waves.sea=table", f"waves.table={path}"), path


def test_a_table_component_steeper_than_breaking_is_refused_naming_the_file(tmp_path):
    """A wave table is a sum of regular components: one whose H = 2a exceeds Miche's limit
    at its period (deep water, by hand: 0.142 g T² / (2π), 0.2216 m at 1 s) is refused,
    naming the table and the key; just below it passes."""
    H1 = 0.142 * G / (2 * math.pi)
    check_sea_steepness(_table(tmp_path, [(0.99 * H1 / 2, 1.0), (1.0, 12.0)])[0])
    s, path = _table(tmp_path, [(1.0, 12.0), (1.01 * H1 / 2, 1.0)])
    with pytest.raises(ScenarioError) as e:
        check_sea_steepness(s)
    msg = str(e.value)
    assert msg.startswith(f"{path}: key 'waves.table'") and "period 1 s" in msg
    assert f"at most {H1:.3g} m" in msg and "(1 of 2 such)" in msg


def test_a_steep_table_sea_is_warned_of_with_its_hs_and_tp(tmp_path):
    """Hs = 4 √(Σ a²/2) and Tp of the most energetic component, by hand: amplitudes 2 m at
    6 s and 1 m at 8 s give Hs = 4 √2.5 = 6.32 m at Tp 6 s, Hs/λp = 1/8.9 (each component
    below Miche's limit); 0.5 m and 0.2 m at 8 s and 10 s do not warn."""
    hs = 4 * math.sqrt((2.0**2 + 1.0**2) / 2)
    lam = G * 6.0**2 / (2 * math.pi)
    with pytest.warns(SeaStateWarning, match=rf"waves.table: Hs = {hs:.3g} m at Tp = 6 s "
                                             rf"has Hs/lambda_p = 1/{lam / hs:.3g}"):
        check_sea_steepness(_table(tmp_path, [(2.0, 6.0), (1.0, 8.0)])[0])
    with warnings.catch_warnings():
        warnings.simplefilter("error", SeaStateWarning)
        check_sea_steepness(_table(tmp_path, [(0.5, 8.0), (0.2, 10.0)])[0])


def test_the_peak_of_an_equal_energy_table_is_where_its_components_crowd(tmp_path):
    """Another tool's table of 60 equal-energy components of a Pierson-Moskowitz sea, Hs
    3 m and Tp 10 s (S(ω) = 5/16 Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ωp/ω)⁴), its equal-energy bins by
    hand here): Hs within 1 % and Tp within 3 % (observed 0.3 %; a bin near the peak is
    about 2 % of ωp wide), so its
    steepness 1/52 gives no warning; the first component's period (2.3 s) would say 1/2.6."""
    wp, hs = 2 * math.pi / 10.0, 3.0
    om = np.linspace(0.2 * wp, 6.0 * wp, 200001)
    S = 5 / 16 * hs**2 * wp**4 * om**-5 * np.exp(-1.25 * (wp / om) ** 4)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (S[1:] + S[:-1]) * np.diff(om))])
    edges = np.interp(np.linspace(0.0, cum[-1], 61), cum, om)
    centres = 0.5 * (edges[1:] + edges[:-1])[::-1]  # highest frequency first
    a = np.full(60, math.sqrt(2 * cum[-1] / 60))
    s, _ = _table(tmp_path, [(ai, 2 * math.pi / w) for ai, w in zip(a, centres, strict=True)])
    got_hs, got_tp, share = sea_states.component_sea(a, centres)
    assert got_hs == pytest.approx(4 * math.sqrt(cum[-1]), rel=1e-12)
    assert got_hs == pytest.approx(hs, rel=0.01)
    assert got_tp == pytest.approx(10.0, rel=0.03) and share < 0.05
    with warnings.catch_warnings():
        warnings.simplefilter("error", SeaStateWarning)
        check_sea_steepness(s)


def test_a_record_with_a_harmonic_steeper_than_breaking_is_refused(tmp_path):
    """A record of a 3 m amplitude, 1 s wave (20 samples a period) holds a harmonic 27
    times Miche's limit: refused naming the record; the same at 10 cm (H/λ = 0.128, below
    the limit) is a regular wave, run without a warning of a steep sea."""
    t = np.arange(0.0, 100.0, 0.05)
    path = tmp_path / "rec.csv"
    for amp, refused in ((3.0, True), (0.1, False)):
        path.write_text("time_s,elevation_m\n" + "".join(
            f"{ti:.2f},{amp * math.sin(2 * math.pi * ti):.6f}\n" for ti in t))
        s = make_scenario("effects.waves=true", "waves.sea=record", f"waves.record={path}")
        if refused:
            with pytest.raises(ScenarioError, match=r"key 'waves.record'.*harmonic of "
                                                    r"amplitude 3 m at period 1 s"):
                check_sea_steepness(s)
        else:
            with warnings.catch_warnings():
                warnings.simplefilter("error", SeaStateWarning)
                check_sea_steepness(s)


def test_a_sea_beyond_a_hull_s_bem_frequencies_is_warned_of():
    """More than 1 % of the variance above the BEM data's last frequency (where the
    diffraction force is held at its last value) is said; a sea within the range is not."""
    from drake_launch.hydro.diffraction import BemRangeWarning, warn_beyond_bem_frequencies
    from drake_launch.waves.field import WaveField

    class Hull:
        name = "module"
        omega = np.linspace(0.1, 5.0, 50)

    within = WaveField(np.array([1.0, 0.5]), np.array([1.0, 4.0]), np.zeros(2), np.zeros(2))
    beyond = WaveField(np.array([1.0, 0.2]), np.array([1.0, 6.0]), np.zeros(2), np.zeros(2))
    with warnings.catch_warnings():
        warnings.simplefilter("error", BemRangeWarning)
        warn_beyond_bem_frequencies(Hull, within)
    with pytest.warns(BemRangeWarning, match=r"module hull: 4% of the sea's variance .* 5 rad/s"):
        warn_beyond_bem_frequencies(Hull, beyond)


def test_a_bem_launch_in_short_waves_warns_that_they_lie_beyond_its_data():
    """The Diagram's diffraction says so for each BEM hull: a 1 s regular wave (6.3 rad/s)
    lies above the shipped data's 5 rad/s."""
    from drake_launch.diagram.launch_diagram import make_launch_diagram
    from drake_launch.hydro.diffraction import BemRangeWarning

    s = make_scenario("module.hydrodynamic_model=bem", "pontoon.hydrodynamic_model=bem",
                      "effects.waves=true", "waves.sea=regular", "waves.regular.height=0.05",
                      "waves.regular.period=1.0")
    with pytest.warns(BemRangeWarning) as caught:
        make_launch_diagram(s)
    hulls = sorted(str(w.message).split(" hull")[0] for w in caught
                   if w.category is BemRangeWarning)
    assert hulls == ["diffraction of the module", "diffraction of the pontoon"]


def test_a_sweep_driver_leaves_a_breaking_wave_to_the_launch_s_own_row():
    """The once-per-sweep steepness warning must not stop the sweep at a launch whose wave
    cannot exist: the worker's check makes that launch's 'bad input' row."""
    import warnings

    from drake_launch.diagram.inputs import SeaStateWarning
    from drake_launch.sweep.run import _warn_steep_seas

    class Launch:
        launch_id = "x"

    class Steep:
        launch_id = "y"

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning or error fails the test
        assert _warn_steep_seas([(Launch, _regular(0.5, 0.6))]) is None
    # The positive control: a sea steeper than observed (Hs/λp = 6 / 39.0 = 0.15 > 1/15)
    # beside the breaking wave is warned of once, counting only itself.
    steep = make_scenario("effects.waves=true", "waves.sea=spectrum", "waves.spectrum.hs=6",
                          "waves.spectrum.tp=5")
    with pytest.warns(SeaStateWarning, match="1 of 2 launches") as caught:
        _warn_steep_seas([(Launch, _regular(0.5, 0.6)), (Steep, steep)])
    assert len([w for w in caught if w.category is SeaStateWarning]) == 1


def test_a_spread_spectrum_s_components_round_to_whole_frequencies_with_a_warning():
    """Components are frequencies x direction bins: 8 over 5 bins make 2 x 5 = 10 (the
    nearest whole number of frequencies to 1.6), 7 and 1 make 5, 12 makes 10, and the
    warning gives the count the sea has; a multiple of the bins (200 over 5) warns of
    nothing."""
    def spread(n):
        return make_scenario("effects.waves=true", "waves.sea=spectrum",
                             "waves.spectrum.spreading_s=10", "waves.spectrum.directions=5",
                             f"waves.spectrum.components={n}")

    for n, used in ((8, 10), (7, 5), (1, 5), (12, 10)):
        with pytest.warns(SeaStateWarning, match=rf"components = {n} over .* = {used} comp"):
            check_sea_steepness(spread(n))
        sp = spread(n).waves.spectrum
        a, *_ = sea_states.spectrum_components(sp.kind, sp.hs, sp.tp, sp.gamma,
                                               sp.direction_deg, sp.spreading_s, n, 5,
                                               sp.f_min_factor, sp.f_max_factor, 0)
        assert a.size == used
    with warnings.catch_warnings():
        warnings.simplefilter("error", SeaStateWarning)
        check_sea_steepness(spread(200))
