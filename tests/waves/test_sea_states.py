"""Sea states: discretised spectra against their moments, peak and realised height;
seeds; imported component tables and elevation records."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_launch.errors import ScenarioError
from drake_launch.waves import sea_states
from drake_launch.waves.field import WaveField
from drake_launch.waves.sea import wave_field_for
from tests.conftest import make_scenario


def spectrum(kind="jonswap", hs=3.0, tp=8.0, seed=1, n=200, s=0.0, ndir=1):
    return sea_states.spectrum_components(kind, hs, tp, 3.3, 0.0, s, n, ndir, 0.5, 3.0, seed)


@pytest.mark.parametrize("kind", ["jonswap", "pierson_moskowitz"])
def test_zeroth_moment_is_hs_squared_over_16(kind):
    a, w, _, _ = spectrum(kind)
    m0 = np.sum(a**2 / 2)
    # Each component carries its bin's integral of S, so only the truncation to
    # [0.5, 3] f_p is missing (< 2 %: PM has the longer tail).
    assert m0 == pytest.approx(3.0**2 / 16, rel=0.02)


def test_peak_at_tp():
    a, w, _, _ = spectrum(n=400)
    f = w / (2 * math.pi)
    df = (3.0 - 0.5) / 8.0 / 400
    i = int(np.argmax(a**2))
    # The largest component is the one of the bin holding f_p.
    assert abs(f[i] - 1 / 8.0) <= df
    assert sea_states.spectrum_density("jonswap", np.array([1 / 8.0 - 0.002, 1 / 8.0,
                                                            1 / 8.0 + 0.002]), 3.0, 8.0,
                                       3.3).argmax() == 1


def test_realised_hs_of_a_long_record():
    s = make_scenario("effects.waves=true", "waves.sea=spectrum", "waves.spectrum.hs=3.0",
                      "waves.spectrum.tp=8.0", "waves.ramp_time=0", "seed=7")
    field = wave_field_for(s)
    t = np.arange(0.0, 3 * 3600.0, 0.5)
    zeta = np.array([field.elevation(np.zeros((1, 3)), tt)[0] for tt in t[::1]])
    hs = 4 * np.std(zeta)
    # Three hours are ~1350 peak periods; with fixed amplitudes the sample variance only
    # fluctuates through beating between components: 3 %.
    assert hs == pytest.approx(4 * math.sqrt(np.sum(field.amplitude**2 / 2)), rel=0.03)
    assert hs == pytest.approx(3.0, rel=0.04)


def test_same_seed_same_sea_other_seed_other_sea():
    a1, w1, p1, b1 = spectrum(seed=3)
    a2, w2, p2, b2 = spectrum(seed=3)
    np.testing.assert_array_equal(a1, a2)
    np.testing.assert_array_equal(p1, p2)
    a3, w3, p3, _ = spectrum(seed=4)
    assert not np.allclose(p1, p3)
    # The same spectrum: the same variance in every frequency bin.
    np.testing.assert_allclose(a3, a1, rtol=1e-12)
    f1 = WaveField(a1, w1, p1, b1)
    f3 = WaveField(a3, w3, p3, b1)
    x = np.zeros((1, 3))
    assert f1.elevation(x, 100.0)[0] != pytest.approx(f3.elevation(x, 100.0)[0], abs=1e-3)


def test_directional_spreading_keeps_the_energy_and_the_mean():
    a, w, p, b = spectrum(n=200, s=10.0, ndir=8)
    assert a.size == 200
    assert np.sum(a**2 / 2) == pytest.approx(3.0**2 / 16, rel=0.02)
    # Energy-weighted mean direction is the mean direction (0), spread about it.
    e = a**2
    assert abs(np.sum(e * np.sin(b)) / np.sum(e)) < 1e-9
    spread = math.sqrt(np.sum(e * b**2) / np.sum(e))
    assert 0.2 < spread < math.sqrt(2 / 11) * 1.3


def test_component_table(tmp_path):
    p = tmp_path / "sea.csv"
    p.write_text("# two components\namplitude_m,period_s,phase_deg,direction_deg\n"
                 "0.5,8,30,0\n0.2,5,-45,90\n")
    a, w, ph, b = sea_states.table_components(p)
    np.testing.assert_allclose(a, [0.5, 0.2])
    np.testing.assert_allclose(w, [2 * math.pi / 8, 2 * math.pi / 5])
    np.testing.assert_allclose(np.degrees(ph), [30, -45])
    np.testing.assert_allclose(np.degrees(b), [0, 90])
    bad = tmp_path / "bad.csv"
    bad.write_text("amp,period\n1,2\n")
    with pytest.raises(ScenarioError, match=r"bad\.csv.*amplitude_m"):
        sea_states.table_components(bad)


def test_a_table_from_another_tool_with_agreeing_periods_and_a_note_column(tmp_path):
    """Period and frequency columns that agree are both allowed (the period is read);
    a column no reader knows that is no misspelling is ignored with a warning naming it."""
    from drake_launch.scenario.tables import TableColumnsWarning

    p = tmp_path / "sea.csv"
    p.write_text("amplitude_m,period_s,frequency_hz,phase_deg,direction_deg,note\n"
                 "0.5,8,0.125,30,0,peak\n0.2,5,0.2,-45,90,tail\n")
    with pytest.warns(TableColumnsWarning, match=r"sea\.csv.*ignored: note"):
        a, w, _, _ = sea_states.table_components(p)
    np.testing.assert_allclose(w, [2 * math.pi / 8, 2 * math.pi / 5])


def test_elevation_record_is_reproduced_at_the_origin(tmp_path, rng):
    t = np.arange(0.0, 600.0, 0.5)
    # A record made of three harmonics of the record length plus noise-free mean 0.1 m.
    z = (0.1 + 0.8 * np.cos(2 * np.pi * 75 / 600 * t + 0.3)
         + 0.3 * np.cos(2 * np.pi * 120 / 600 * t - 1.0) + 0.1 * np.sin(2 * np.pi * 200 / 600 * t))
    p = tmp_path / "record.csv"
    p.write_text("time_s,elevation_m\n" + "".join(f"{a},{b}\n" for a, b in zip(t, z, strict=True)))
    a, w, ph, b = sea_states.record_components(p, 0.0, 400)
    f = WaveField(a, w, ph, b)
    got = np.array([f.elevation(np.zeros((1, 3)), tt)[0] for tt in t])
    np.testing.assert_allclose(got, z - z.mean(), atol=1e-9)


@pytest.mark.parametrize("body", ["time_s,elevation_m\n0,0.1\n0.5,abc\n",
                                  "time_s,elevation_m\n0,0.1\n0.5\n"])
def test_unreadable_record_names_the_file(tmp_path, body):
    p = tmp_path / "record.csv"
    p.write_text(body)
    with pytest.raises(ScenarioError, match="record.csv.*waves.record.*unreadable number"):
        sea_states.record_components(p, 0.0, 10)
