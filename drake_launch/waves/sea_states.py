"""Sea states as sums of regular components (paper eq. 30): regular waves, JONSWAP and
Pierson–Moskowitz spectra with optional cos-2s spreading, an imported table of
components, or a measured elevation record.

Spectral shapes and spreading come from `wavespectra` (scaled to 4 √m0 = Hs); the
discretisation is ours: n equal frequency bins over [lo · f_p, hi · f_p], each component
at a seeded random frequency in its bin with variance a²/2 the spectrum's integral over
the bin (Σ a²/2 = m0 of the band), phases uniform on [0, 2π) from
`numpy.random.default_rng(seed)`, directions in n_dir bins over β_m ± 90° (angles in W).
Same seed, same sea.
Theory: docs/waves.md.
"""

from __future__ import annotations

import math

import numpy as np

from drake_launch.errors import ScenarioError
from drake_launch.scenario.tables import check_range, read_numeric_table, require_columns
from drake_launch.waves.field import wave_number


def _fine_spectrum(kind: str, hs: float, tp: float, gamma: float):
    from wavespectra.construct import frequency

    fp = 1.0 / tp
    fine = np.linspace(0.02 * fp, 20.0 * fp, 20000)
    if kind == "jonswap":
        S = np.asarray(frequency.jonswap(fine, fp=fp, gamma=gamma, hs=hs))
    elif kind == "pierson_moskowitz":
        S = np.asarray(frequency.pierson_moskowitz(fine, fp=fp, hs=hs))
    else:
        raise ValueError(f"unknown spectrum '{kind}'")
    return fine, S


def bin_variances(kind, edges, hs, tp, gamma) -> np.ndarray:
    """∫ S df over each frequency bin [edges[i], edges[i+1]] [m²] (trapezoid on a fine
    grid of the wavespectra spectrum)."""
    fine, S = _fine_spectrum(kind, hs, tp, gamma)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (S[1:] + S[:-1]) * np.diff(fine))])
    return np.diff(np.interp(edges, fine, cum))


def spectrum_density(kind: str, f: np.ndarray, hs: float, tp: float, gamma: float) -> np.ndarray:
    """One-sided variance density S(f) [m²/Hz] at frequencies f [Hz], scaled so that
    4 √m0 = Hs over the wide range 0.02 f_p … 20 f_p (wavespectra)."""
    fine, S = _fine_spectrum(kind, hs, tp, gamma)
    return np.interp(f, fine, S, left=0.0, right=0.0)


def spreading_weights(theta_deg: np.ndarray, mean_deg: float, s: float) -> np.ndarray:
    """cos-2s spreading G(θ) [1/deg] at directions θ (Cartwright, via wavespectra);
    the directional spread is σ = √(2/(s + 1)) rad."""
    from wavespectra.construct import direction

    dspr = math.degrees(math.sqrt(2.0 / (s + 1.0)))
    G = np.asarray(direction.cartwright(theta_deg % 360.0, dm=mean_deg % 360.0, dspr=dspr))
    return G


def frequency_count(n_components: int, n_directions: int) -> int:
    """Frequencies of a spectrum discretised into ``n_components`` over ``n_directions``
    bins: the nearest whole number of frequencies, at least one (the sea then has
    frequencies x directions components, `diagram.inputs` warns when that differs)."""
    return max(1, int(n_components / n_directions + 0.5))


def spectrum_components(kind, hs, tp, gamma, direction_deg, spreading_s, n_components,
                        n_directions, lo, hi, seed):
    """(a, ω, φ, β) of a discretised spectrum (module docstring)."""
    rng = np.random.default_rng(seed)
    n_dir = max(1, int(n_directions)) if spreading_s > 0 else 1
    n_f = frequency_count(n_components, n_dir)
    fp = 1.0 / tp
    edges = np.linspace(lo * fp, hi * fp, n_f + 1)
    df = edges[1] - edges[0]
    f = edges[:-1] + rng.uniform(0.0, 1.0, n_f) * df
    var = bin_variances(kind, edges, hs, tp, gamma)
    if n_dir == 1:
        a = np.sqrt(2.0 * var)
        beta = np.full(n_f, math.radians(direction_deg))
        freq = f
    else:
        dth = 180.0 / n_dir
        th = direction_deg - 90.0 + dth * (np.arange(n_dir) + 0.5)
        G = spreading_weights(th, direction_deg, spreading_s)
        share = G / G.sum()  # the spreading's share of each direction bin (±90° sector)
        a = np.sqrt(2.0 * np.outer(var, share)).ravel()
        freq = np.repeat(f, n_dir)
        beta = np.radians(np.tile(th, n_f))
    phase = rng.uniform(0.0, 2 * math.pi, a.size)
    return a, 2 * math.pi * freq, phase, beta


#: Limits of a component table, the same as the scenario's own keys: an amplitude up to
#: half the largest regular wave height (waves.regular.height <= 30 m), a period in
#: waves.regular.period's range (0.5, 40] s, directions within +-360 deg, at most
#: waves.spectrum.components' largest count of components (the wave kinematics cost is
#: linear in it).
TABLE_MAX_AMPLITUDE = 15.0
TABLE_PERIOD_RANGE = (0.5, 40.0)
TABLE_MAX_PHASE_DEG = 1e4
TABLE_MAX_ROWS = 5000
#: Limits of an elevation record: |elevation| up to the largest regular wave height
#: (30 m: a larger value is a unit error, e.g. millimetres, or a corrupt sample), at least
#: 8 samples (a spectrum needs a few), at most tables.MAX_ROWS.
RECORD_MAX_ELEVATION = 30.0
RECORD_MIN_SAMPLES = 8


def table_components(path, key="waves.table"):
    """Components from a CSV table with columns `amplitude_m`, `period_s` or
    `frequency_hz`, `phase_deg` and `direction_deg` (travel direction in W, CONVENTIONS.md;
    phase φ of ζ = a cos(k·x − ωt + φ)).

    Every value must be finite and inside the limits above (TABLE_*), with 1 to
    TABLE_MAX_ROWS rows; a ScenarioError names the file, the line and the column."""
    what = "wave component table"
    p, header, v, lines = read_numeric_table(
        path, key, what, ("amplitude_m", "period_s", "frequency_hz", "phase_deg",
                          "direction_deg"))
    per = require_columns(p, key, what, header, ("amplitude_m", "phase_deg", "direction_deg"),
                          one_of=("period_s", "frequency_hz"), values=v, lines=lines)
    if lines.size > TABLE_MAX_ROWS:
        raise ScenarioError(str(p), key, f"{lines.size} components; at most {TABLE_MAX_ROWS} "
                            "(waves.spectrum.components' limit: the cost is linear in them)")
    a = v["amplitude_m"]
    check_range(p, key, what, lines, "amplitude_m", a, 0.0, TABLE_MAX_AMPLITUDE,
                "half the largest waves.regular.height", unit="m")
    lo, hi = TABLE_PERIOD_RANGE
    if per == "period_s":
        check_range(p, key, what, lines, per, v[per], lo, hi, "waves.regular.period's range",
                    lo_open=True, unit="s")
        T = v[per]
    else:
        check_range(p, key, what, lines, per, v[per], 1.0 / hi, 1.0 / lo,
                    "1 / waves.regular.period's range", unit="Hz", lo_open=False)
        T = 1.0 / v[per]
    check_range(p, key, what, lines, "phase_deg", v["phase_deg"], -TABLE_MAX_PHASE_DEG,
                TABLE_MAX_PHASE_DEG, "a phase in degrees", unit="deg")
    check_range(p, key, what, lines, "direction_deg", v["direction_deg"], -360.0, 360.0,
                "a direction in degrees", unit="deg")
    w = 2 * math.pi / T
    return (np.array(a), w, np.radians(v["phase_deg"]), np.radians(v["direction_deg"]))


def record_components(path, direction_deg: float, max_components: int, key="waves.record"):
    """Components reproducing a measured elevation record ζ(t) at the world origin
    (CSV columns `time_s`, `elevation_m`, uniformly sampled): its discrete Fourier
    transform, the mean removed, the largest `max_components` harmonics kept, all
    travelling in `direction_deg`. At x = 0 the sum reproduces the record (periodically
    extended) up to the dropped harmonics.

    Refused with a ScenarioError naming the file, the line and the column: a value that is
    not a finite number (a NaN would otherwise become still water), fewer than
    RECORD_MIN_SAMPLES samples, times not strictly increasing or not uniform, an
    elevation beyond ±RECORD_MAX_ELEVATION, a record without any wave (constant)."""
    what = "elevation record"
    p, header, v, lines = read_numeric_table(path, key, what, ("time_s", "elevation_m"))
    require_columns(p, key, what, header, ("time_s", "elevation_m"))
    t, z = v["time_s"], v["elevation_m"]
    if t.size < RECORD_MIN_SAMPLES:
        raise ScenarioError(str(p), key, f"{t.size} samples; at least {RECORD_MIN_SAMPLES} "
                            "are needed")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0]) + 1
        raise ScenarioError(str(p), key, f"line {int(lines[i])}: time_s = {t[i]:.9g} does not "
                            f"increase (previous {t[i - 1]:.9g}); time_s must increase")
    if np.ptp(dt) > 1e-6 * dt.mean():
        i = int(np.argmax(np.abs(dt - dt.mean()))) + 1
        raise ScenarioError(str(p), key, f"line {int(lines[i])}: the record must be uniformly "
                            f"sampled (step {dt[i - 1]:.9g} s, mean {dt.mean():.9g} s)")
    check_range(p, key, what, lines, "elevation_m", z, -RECORD_MAX_ELEVATION,
                RECORD_MAX_ELEVATION, "the largest waves.regular.height; metres?", unit="m")
    if np.ptp(z) == 0.0:
        raise ScenarioError(str(p), key, "elevation_m is constant: the record holds no wave "
                            "(effects.waves: false is still water)")
    n = t.size
    Z = np.fft.rfft(z - z.mean())
    f = np.fft.rfftfreq(n, d=dt.mean())
    amp = 2.0 * np.abs(Z) / n
    if n % 2 == 0:
        amp[-1] /= 2.0
    amp[0] = 0.0
    keep = np.argsort(amp)[::-1][:max_components]
    keep = keep[amp[keep] > 0]
    w = 2 * math.pi * f[keep]
    # ζ(0, t) = Σ a cos(ω (t − t0) + arg Z) = Σ a cos(−ω t + φ) with φ = −(arg Z − ω t0)
    phase = -(np.angle(Z[keep]) - w * t[0])
    return amp[keep], w, phase, np.full(keep.size, math.radians(direction_deg))


#: Miche's breaking limit of a regular wave, H/λ = MICHE tanh(k d) (Miche 1944; 1/7 in deep
#: water, Stokes' limiting wave): no wave can be steeper.
MICHE = 0.142

#: Significant steepness Hs/λp above which a sea is steeper than the steepest observed
#: (severe seas lie near 1/16 to 1/20, API RP 2MET): a warning, not a refusal.
SEA_STEEPNESS_WARN = 1.0 / 15.0


def breaking_heights(w: np.ndarray, depth: float, g: float) -> np.ndarray:
    """Miche's highest regular waves [m] of angular frequencies ``w`` [rad/s] in water
    ``depth`` [m] (inf: deep): H = MICHE λ tanh(k d), k from the dispersion relation
    (`field.wave_number`)."""
    k = wave_number(np.asarray(w, float), depth, g)
    return MICHE * (2 * math.pi / k) * (np.tanh(k * depth) if math.isfinite(depth) else 1.0)


def breaking_height(period: float, depth: float, g: float) -> float:
    """Miche's highest regular wave [m] of ``period`` [s] (`breaking_heights`)."""
    return float(breaking_heights(np.array([2 * math.pi / period]), depth, g)[0])


def component_sea(a: np.ndarray, w: np.ndarray) -> tuple[float, float, float]:
    """(Hs, Tp, share) of a sum of components of amplitudes ``a`` [m] at angular
    frequencies ``w`` [rad/s] (any directions): Hs = 4 √m0 with m0 = Σ a²/2; Tp = 2π/ω at
    the peak of the spectral density S_k = E_k / Δω_k, E_k the variance at the k-th
    distinct frequency (summed over directions) and Δω_k the spacing around it (half the
    distance between its neighbours; at the ends, the distance to the one neighbour), so
    that a table of equal-energy components peaks where they crowd, not at the first;
    share = the largest E_k / m0 (1 for a regular wave)."""
    a = np.asarray(a, float)
    om, inv = np.unique(np.round(np.asarray(w, float), 12), return_inverse=True)
    E = np.bincount(inv.ravel(), weights=a * a / 2.0)
    m0 = float(E.sum())
    hs = 4.0 * math.sqrt(m0)
    if om.size == 1:
        return hs, 2 * math.pi / float(om[0]), 1.0
    mid = np.diff(om)
    dw = np.empty_like(om)
    dw[0], dw[-1] = mid[0], mid[-1]
    dw[1:-1] = 0.5 * (mid[:-1] + mid[1:])
    k = int(np.argmax(E / dw))
    return hs, 2 * math.pi / float(om[k]), float(E.max() / m0)


def significant_steepness(hs: float, tp: float, g: float) -> float:
    """Hs / λp, λp = g Tp² / (2π) the deep-water length of the peak period."""
    return hs / (g * tp * tp / (2 * math.pi))


def regular_components(height, period, phase_shift, direction_deg):
    """One component: eq. (22), ζ = a cos(k x − ω (t − t0)), a = H/2, φ = ω t0."""
    w = 2 * math.pi / period
    return (np.array([height / 2]), np.array([w]), np.array([w * phase_shift]),
            np.array([math.radians(direction_deg)]))
