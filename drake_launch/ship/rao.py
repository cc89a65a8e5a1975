"""Response amplitude operator (RAO) tables of the ship's motion.

Layout read (the common OrcaFlex/AVEVA-style CSV; lines starting with '#' are comments):
one row per (direction, period), columns

    direction_deg, period_s (or frequency_rad_s, or frequency_hz),
    surge_amp, surge_phase_deg, sway_amp, sway_phase_deg, heave_amp, heave_phase_deg,
    roll_amp, roll_phase_deg, pitch_amp, pitch_phase_deg, yaw_amp, yaw_phase_deg

Conventions (those of OrcaFlex's displacement RAOs):
- vessel axes x forward, y port, z up, at the RAO origin;
- amplitudes in m per m of wave amplitude (surge, sway, heave) and deg per m (roll,
  pitch, yaw);
- phase = lag of the response maximum behind the wave crest passing the RAO origin: with
  ζ(origin, t) = a cos(ωt) the response is x(t) = amp · a · cos(ωt − phase);
- direction = direction of wave propagation from the vessel's bow (+x) towards port
  (+y): 180 = head seas, 0 = following seas.

A table over 0–180° is extended to 180–360° by the ship's port/starboard symmetry
(sway, roll and yaw change sign). Between rows the complex RAO is interpolated
bilinearly in direction and period; outside the period range the end values are used.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_launch.errors import ScenarioError
from drake_launch.scenario.tables import read_csv_table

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

    def __call__(self, period, direction_deg) -> np.ndarray:
        """(n, 6) complex RAOs at periods (n,) [s] and propagation directions (n,) [deg]."""
        T = np.clip(np.atleast_1d(np.asarray(period, float)), self.periods[0], self.periods[-1])
        b = np.mod(np.atleast_1d(np.asarray(direction_deg, float)), 360.0)
        d = self.directions
        # Periodic in direction: append the first direction + 360.
        dd = np.concatenate([d, [d[0] + 360.0]])
        HH = np.concatenate([self.H, self.H[:1]], axis=0)
        b = np.where(b < d[0], b + 360.0, b)
        i = np.clip(np.searchsorted(dd, b, side="right") - 1, 0, len(dd) - 2)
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


def read_rao_table(path, key: str = "ship.rao_table") -> RaoTable:
    """Read an OrcaFlex/AVEVA-style RAO table (module docstring); errors name the file."""
    p, rows, cols = read_csv_table(path, key, "RAO table")
    need = {"direction_deg"} | {f"{d}_amp" for d in DOFS} | {f"{d}_phase_deg" for d in DOFS}
    per = [c for c in ("period_s", "frequency_rad_s", "frequency_hz") if c in cols]
    if not need <= set(cols) or not per:
        missing = sorted(need - set(cols)) + ([] if per else ["period_s"])
        raise ScenarioError(str(p), key, "RAO table lacks the columns " + ", ".join(missing))
    try:
        dirs = np.array([float(r["direction_deg"]) % 360.0 for r in rows])
        if per[0] == "period_s":
            T = np.array([float(r["period_s"]) for r in rows])
        elif per[0] == "frequency_rad_s":
            T = 2 * math.pi / np.array([float(r["frequency_rad_s"]) for r in rows])
        else:
            T = 1.0 / np.array([float(r["frequency_hz"]) for r in rows])
        amp = np.array([[float(r[f"{d}_amp"]) for d in DOFS] for r in rows])
        ph = np.radians([[float(r[f"{d}_phase_deg"]) for d in DOFS] for r in rows])
    except (ValueError, ZeroDivisionError) as exc:
        raise ScenarioError(str(p), key, f"unreadable number: {exc}") from None
    amp[:, 3:] = np.radians(amp[:, 3:])  # deg/m → rad/m
    H_rows = amp * np.exp(-1j * ph)  # x = amp a cos(ωt − phase) = Re(amp e^{−i phase} a e^{iωt})
    ud, up = np.unique(dirs), np.unique(T)
    if len(ud) * len(up) != len(rows):
        raise ScenarioError(str(p), key, "the table must have one row for every "
                            f"(direction, period) pair: {len(ud)} directions x {len(up)} "
                            f"periods but {len(rows)} rows")
    H = np.zeros((len(ud), len(up), 6), complex)
    for r in range(len(rows)):
        H[np.searchsorted(ud, dirs[r]), np.searchsorted(up, T[r])] = H_rows[r]
    if ud.max() <= 180.0 + 1e-9 and ud.min() >= -1e-9:
        # Mirror to 180–360 by port/starboard symmetry.
        extra = [(360.0 - d, H[k] * MIRROR) for k, d in enumerate(ud) if 0.0 < d < 180.0]
        if extra:
            ud = np.concatenate([ud, [e[0] for e in extra]])
            H = np.concatenate([H, np.array([e[1] for e in extra])], axis=0)
            order = np.argsort(ud)
            ud, H = ud[order], H[order]
    return RaoTable(ud, up, H, str(p))
