"""Response amplitude operator (RAO) tables of the ship's motion.

Reads the common OrcaFlex/AVEVA-style CSV: one row per (direction, period), with amplitude
and phase columns for surge, sway, heave, roll, pitch and yaw. Conventions (OrcaFlex's
displacement RAOs): vessel axes x forward, y port, z up, at the RAO origin; amplitudes in
m/m and deg/m; with ζ(origin, t) = a cos(ωt) the response is

    x(t) = amp · a · cos(ωt − phase);

direction of propagation from the bow (+x) towards port: 180 = head seas. 0–180° tables
are mirrored by port/starboard symmetry; the complex RAO is interpolated bilinearly.
Theory: docs/ship_motion.md.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_launch.errors import ScenarioError
from drake_launch.scenario.tables import check_range, read_numeric_table, require_columns

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Sign of each motion when the ship is mirrored port/starboard.
MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


@dataclasses.dataclass(frozen=True)
class RaoTable:
    """RAOs on a grid: directions (nd,) [deg, ascending, within 0–360), periods (np,)
    [s, ascending], H (nd, np, 6) complex, x(t) = Re(H a e^{iωt}) per unit amplitude in
    vessel axes (m/m, rad/m)."""

    directions: np.ndarray
    periods: np.ndarray
    H: np.ndarray
    source: str = ""

    def direction_gap(self, direction_deg) -> np.ndarray:
        """(n,) widths [deg] of the gaps between the table's directions (periodic) that
        propagation directions (n,) [deg] fall in: what `__call__` interpolates across
        (360 for a table of one direction, used for every wave); 0 on a table direction
        (within 1e-6 deg: nothing is interpolated)."""
        dd, b, i = self._direction_bracket(direction_deg)
        on = np.minimum(b - dd[i], dd[i + 1] - b) < 1e-6
        return np.where(on, 0.0, dd[i + 1] - dd[i])

    def _direction_bracket(self, direction_deg):
        """(dd, b, i): the table's directions closed periodically (the first + 360 at the
        end), the directions (n,) [deg] brought into [dd[0], dd[0] + 360), and the index
        of the table direction at or below each: b lies in [dd[i], dd[i + 1]]."""
        b = np.mod(np.atleast_1d(np.asarray(direction_deg, float)), 360.0)
        d = self.directions
        dd = np.concatenate([d, [d[0] + 360.0]])
        b = np.where(b < d[0], b + 360.0, b)
        i = np.clip(np.searchsorted(dd, b, side="right") - 1, 0, len(dd) - 2)
        return dd, b, i

    def __call__(self, period, direction_deg) -> np.ndarray:
        """(n, 6) complex RAOs at periods (n,) [s] and propagation directions (n,) [deg]."""
        T = np.clip(np.atleast_1d(np.asarray(period, float)), self.periods[0], self.periods[-1])
        # Periodic in direction: the first direction's RAOs again at its + 360.
        dd, b, i = self._direction_bracket(direction_deg)
        HH = np.concatenate([self.H, self.H[:1]], axis=0)
        wb = (b - dd[i]) / (dd[i + 1] - dd[i])
        j = np.clip(np.searchsorted(self.periods, T, side="right") - 1, 0,
                    len(self.periods) - 2)
        if len(self.periods) == 1:
            H0, H1 = HH[i, 0], HH[i + 1, 0]
            return (1 - wb)[:, None] * H0 + wb[:, None] * H1
        wt = (T - self.periods[j]) / (self.periods[j + 1] - self.periods[j])
        H00, H01 = HH[i, j], HH[i, j + 1]
        H10, H11 = HH[i + 1, j], HH[i + 1, j + 1]
        return ((1 - wb)[:, None] * ((1 - wt)[:, None] * H00 + wt[:, None] * H01)
                + wb[:, None] * ((1 - wt)[:, None] * H10 + wt[:, None] * H11))


#: Widest gap between an RAO table's directions [deg] across which a wave's RAO is
#: interpolated without a warning (a table every 15-30 deg is usual).
RAO_MAX_DIRECTION_GAP_DEG = 90.0


class RaoRangeWarning(UserWarning):
    """Waves met at directions the RAO table does not resolve."""


#: Limits of an RAO table's values. Displacement RAOs of a ship are about 1 m/m at long
#: periods (heave follows the wave) and peak at resonance; 20 m/m and 90 deg/m leave room
#: for a lightly damped resonance while catching a table in other units (mm, rad vs deg).
#: Periods up to 1000 s: beyond any sea wave.
RAO_MAX_TRANSLATION = 20.0
RAO_MAX_ROTATION_DEG = 90.0
RAO_MAX_PERIOD = 1000.0
RAO_MAX_PHASE_DEG = 1e4


def read_rao_table(path, key: str = "ship.rao_table") -> RaoTable:
    """Read an OrcaFlex/AVEVA-style RAO table (module docstring); errors name the file,
    the line and the column: every value finite, periods in (0, RAO_MAX_PERIOD] s,
    directions within +-360 deg, amplitudes >= 0 and below RAO_MAX_*, at least one row
    and one row for every (direction, period) pair."""
    what = "RAO table"
    per_cols = ("period_s", "frequency_rad_s", "frequency_hz")
    amp_cols = tuple(f"{d}_amp" for d in DOFS)
    ph_cols = tuple(f"{d}_phase_deg" for d in DOFS)
    p, header, v, lines = read_numeric_table(
        path, key, what, ("direction_deg", *per_cols, *amp_cols, *ph_cols))
    per = require_columns(p, key, what, header, ("direction_deg", *amp_cols, *ph_cols),
                          one_of=per_cols, values=v, lines=lines)
    check_range(p, key, what, lines, "direction_deg", v["direction_deg"], -360.0, 360.0,
                "a direction in degrees", unit="deg")
    if per == "period_s":
        check_range(p, key, what, lines, per, v[per], 0.0, RAO_MAX_PERIOD,
                    "a wave period", lo_open=True, unit="s")
        T = np.array(v[per])
    else:
        scale = 2 * math.pi if per == "frequency_rad_s" else 1.0
        unit = "rad/s" if per == "frequency_rad_s" else "Hz"
        check_range(p, key, what, lines, per, v[per], scale / RAO_MAX_PERIOD, math.inf,
                    f"a period of at most {RAO_MAX_PERIOD:g} s", unit=unit)
        T = scale / v[per]
    for d, c in zip(DOFS, amp_cols, strict=True):
        rot = d in ("roll", "pitch", "yaw")
        check_range(p, key, what, lines, c, v[c], 0.0,
                    RAO_MAX_ROTATION_DEG if rot else RAO_MAX_TRANSLATION,
                    "an RAO amplitude", unit="deg/m" if rot else "m/m")
    for c in ph_cols:
        check_range(p, key, what, lines, c, v[c], -RAO_MAX_PHASE_DEG, RAO_MAX_PHASE_DEG,
                    "a phase in degrees", unit="deg")
    dirs = np.mod(v["direction_deg"], 360.0)
    amp = np.column_stack([v[c] for c in amp_cols])
    ph = np.radians(np.column_stack([v[c] for c in ph_cols]))
    rows = range(lines.size)
    amp[:, 3:] = np.radians(amp[:, 3:])  # deg/m → rad/m
    H_rows = amp * np.exp(-1j * ph)  # x = amp a cos(ωt − phase) = Re(amp e^{−i phase} a e^{iωt})
    ud, up = np.unique(dirs), np.unique(T)
    i_d, i_t = np.searchsorted(ud, dirs), np.searchsorted(up, T)
    pair = i_d * len(up) + i_t
    uniq, count = np.unique(pair, return_counts=True)
    if np.any(count > 1):
        r = int(np.flatnonzero(pair == uniq[np.argmax(count > 1)])[1])
        raise ScenarioError(str(p), key, f"line {int(lines[r])}: a second row for direction "
                            f"{dirs[r]:g} deg, period {T[r]:.6g} s; one row per pair")
    if len(ud) * len(up) != len(rows):
        raise ScenarioError(str(p), key, "the table must have one row for every "
                            f"(direction, period) pair: {len(ud)} directions x {len(up)} "
                            f"periods but {len(rows)} rows")
    H = np.zeros((len(ud), len(up), 6), complex)
    H[i_d, i_t] = H_rows
    if ud.max() <= 180.0 + 1e-9 and ud.min() >= -1e-9:
        # Mirror to 180–360 by port/starboard symmetry.
        extra = [(360.0 - d, H[k] * MIRROR) for k, d in enumerate(ud) if 0.0 < d < 180.0]
        if extra:
            ud = np.concatenate([ud, [e[0] for e in extra]])
            H = np.concatenate([H, np.array([e[1] for e in extra])], axis=0)
            order = np.argsort(ud)
            ud, H = ud[order], H[order]
    return RaoTable(ud, up, H, str(p))
