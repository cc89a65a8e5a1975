"""`LaunchResult`: the sampled launch and the quantities derived from it.

Everything here is computed after the run from the step records (state and its
derivative, body spatial accelerations, and every system's declared records at every
integrator step; `diagram/recorder.py`). The timeseries is sampled uniformly at
`simulation.sample_rate` (states by cubic Hermite interpolation between steps, records
linearly); its columns are the plant's kinematics (`model/kinematics.py`) followed by the
columns each system declares with its records (`forces/records.py`), in Diagram order.
The summary's peaks and events are read off the step records, which are exact solution
points: the kinematic peaks here, and the entries each record's summary function adds.
Columns and the summary are documented in the README ("Outputs").
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from drake_launch.forces.records import SummaryInput, peak
from drake_launch.model import kinematics
from drake_launch.model.kinematics import kinematic_columns
from drake_launch.occupants import OccupantCriteria, evaluate_occupants
from drake_launch.sim.outcomes import RAMP_NORMAL, launch_outcomes


@dataclasses.dataclass
class LaunchResult:
    """A simulated launch.

    Attributes:
        scenario: the scenario that was run.
        columns: ordered mapping column name → (n,) array, the content of timeseries.csv.
        summary: the content of summary.json.
        poses: name → (n, 4, 4) homogeneous X_WB of ship, ramp, pontoon and module.
        stats: integrator statistics and wall time.
        units: column name → unit of the declared record columns.
    """

    scenario: object
    columns: dict
    summary: dict
    poses: dict
    stats: dict
    layout: object = None
    wave_field: object = None
    steps: dict = None  # the same columns at every integrator step (exact points)
    units: dict = None

    @property
    def time(self) -> np.ndarray:
        return self.columns["time"]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]


def record_columns(recorder, values: dict) -> tuple[dict, dict]:
    """(columns, units) of every declared record from its values (key → (n, size))."""
    cols, units = {}, {}
    for key, _, rec in recorder.records:
        V = values[key]
        for c in rec.columns:
            cols[c.name] = c.values(V)
            units[c.name] = c.unit
    return cols, units


def _uniform_samples(ld, recorder, steps_diag, T, rate=None):
    """States, body accelerations and records on a uniform grid (the output grid at
    `simulation.sample_rate`, or ``rate`` [Hz]).

    States are the cubic Hermite interpolant (scipy) through the step ends with their
    recorded time derivatives, generalized accelerations its derivative (exact at the step
    ends), body accelerations from those by `CalcSpatialAccelerationsFromVdot`, and
    records are interpolated linearly between the steps.
    """
    s = ld.scenario
    plant = ld.plant
    ts = np.array(recorder.t)
    rate = s.simulation.sample_rate if rate is None else rate
    t = np.arange(0.0, T + 0.5 / rate, 1.0 / rate)
    t = t[t <= ts[-1] + 1e-12]
    t[-1] = min(t[-1], ts[-1])
    spline = CubicHermiteSpline(ts, np.array(recorder.x), np.array(recorder.xdot), axis=0)
    X = spline(t)
    Xd = spline(t, 1)
    nq, nv = plant.num_positions(), plant.num_velocities()
    if "module" in ld.bodies:
        qs = ld.bodies["module"].floating_positions_start()
        X[:, qs:qs + 4] /= np.linalg.norm(X[:, qs:qs + 4], axis=1, keepdims=True)
    ctx = plant.CreateDefaultContext()
    A = np.zeros((t.size, plant.num_bodies(), 6))
    for i in range(t.size):
        plant.SetPositionsAndVelocities(ctx, X[i])
        acc = plant.CalcSpatialAccelerationsFromVdot(ctx, Xd[i, nq:nq + nv])
        A[i] = np.array([a.get_coeffs() for a in acc])
    diag = {}
    for name, V in steps_diag.items():
        diag[name] = np.column_stack([np.interp(t, ts, V[:, j]) for j in range(V.shape[1])]) \
            if V.shape[1] else np.zeros((t.size, 0))
    return t, X, A, diag


def _kinematic_summary(x: SummaryInput, sx: dict, module: bool = True) -> dict:
    """The largest ramp angle and, with a ``module``, the peaks of its motion from the
    release on (accelerations of the centre of mass, angular acceleration, specific
    force)."""
    ra_i = int(np.argmax(sx["ramp_angle"]))
    ramp = {"peak_ramp_angle": {"value_deg": float(np.degrees(sx["ramp_angle"][ra_i])),
                                "time": float(x.t[ra_i])}}
    if not module:
        return ramp
    g = x.scenario.environment.gravity
    w = x.window
    tw = x.t[w]
    a_com = sx["a_com"][w]

    def acc_entry(v, tt):
        return {"value_m_s2": v, "value_g": v / g, "time": tt}

    ax_pk, ax_t = peak(tw, a_com[:, 0])
    az_pk, az_t = peak(tw, a_com[:, 2])
    am_pk, am_t = peak(tw, np.linalg.norm(a_com, axis=1))
    ey_pk, ey_t = peak(tw, sx["alpha"][w][:, 1])
    sf_pk, sf_t = peak(tw, np.linalg.norm(sx["spec_M"][w], axis=1))
    return {
        "peak_acceleration": {
            "ax": acc_entry(ax_pk, ax_t),
            "az": acc_entry(az_pk, az_t),
            "magnitude": acc_entry(am_pk, am_t),
        },
        "peak_angular_acceleration_y": {"value_rad_s2": ey_pk, "time": ey_t},
        "peak_specific_force_g": {"value_g": sf_pk, "time": sf_t},
        **ramp,
    }


#: The occupant criteria take the module's motion on a grid of at least this many samples
#: per filter cut-off period (interpolated from the integrator's steps like the outputs),
#: whatever the output rate.
CRITERIA_SAMPLES_PER_CUTOFF = 10


def occupant_criteria(s, t, cols, ex, peaks_from):
    """The occupant criteria (`occupants/`) of the module's motion sampled at times t."""
    R_WM = ex["poses"]["module"][:, :3, :3]
    w = np.column_stack([cols[n] for n in kinematics.MODULE_ANGULAR_VELOCITY])
    return evaluate_occupants(t, R_WM, w, ex["alpha"], ex["a_com"], s.module.center_of_mass,
                              OccupantCriteria.from_config(s.occupants, s.module),
                              s.environment.gravity, peaks_from=peaks_from)


def build_result(ld, recorder, stats, T) -> LaunchResult:
    s = ld.scenario
    ts = np.array(recorder.t)
    steps_diag = {k: np.asarray(v).reshape(len(ts), -1) for k, v in recorder.diag.items()}
    t, X, A, diag = _uniform_samples(ld, recorder, steps_diag, T)
    cols, ex = kinematic_columns(ld.model, ld.wave_field, t, X, A)
    rec_cols, units = record_columns(recorder, diag)
    cols.update(rec_cols)
    # Peaks and events are read off the step records: exact solution points.
    scols, sx = kinematic_columns(ld.model, ld.wave_field, ts, np.array(recorder.x),
                                  np.array(recorder.acc))
    scols.update(record_columns(recorder, steps_diag)[0])
    # Peaks of the launch: from the module's release on (a held module's start-up and the
    # growing sea before it are not the launch), leaving out the start of a slide from
    # rest on the ramp while the friction is in its regularisation (`outcomes`).
    t_rel = s.initial.module.release_time if "module" in ld.bodies else 0.0
    # A module held to the end (release after the run): its peaks over the whole run, not
    # at the last sample alone.
    window = ts >= t_rel if t_rel <= ts[-1] else np.ones(ts.size, bool)
    if "module" in ld.bodies and RAMP_NORMAL in scols:
        slip_min = s.outcomes.start_slip_factor * s.contact.regularisation_speed
        start = (scols[RAMP_NORMAL] > 0.0) & (sx["slip_speed"] < slip_min)
        first_slip = np.flatnonzero(window & ~start)
        if first_slip.size:
            window = window & (ts >= ts[first_slip[0]])
    x = SummaryInput(t=ts, columns=scols, window=window, scenario=s)
    summary = {
        "scenario": s.name,
        "duration": float(ts[-1]),
        "release_time": t_rel,
        "peaks_from_time": float(ts[window][0]),
    }
    for _, _, rec in recorder.records:
        if rec.summary is not None:
            summary.update(rec.summary(x))
    summary.update(_kinematic_summary(x, sx, module="module" in ld.bodies))
    if "module" in ld.bodies and t.size >= 2:
        rate_c = CRITERIA_SAMPLES_PER_CUTOFF * s.occupants.filter_cutoff
        if s.simulation.sample_rate >= rate_c:
            occ = occupant_criteria(s, t, cols, ex, float(ts[window][0]))
        else:  # the output grid is too coarse for the criteria: a finer one of their own
            tc, Xc, Ac, _ = _uniform_samples(ld, recorder, {}, T, rate_c)
            cc, exc = kinematic_columns(ld.model, ld.wave_field, tc, Xc, Ac)
            occ = occupant_criteria(s, tc, cc, exc, float(ts[window][0]))
        cols.update(occ.columns(t))
        summary["occupants"] = occ.summary()
        summary["outcomes"] = launch_outcomes(s, ld.layout, ld.wave_field, scols, sx["poses"],
                                              t, ex["poses"])
    summary.update({
        "wall_time_s": stats["wall_time"],
        "startup_time_s": stats.get("startup_time"),
        "simulated_to_wall_time_ratio": stats["simulated_time"] / max(stats["wall_time"], 1e-12),
        "integrator": {
            "scheme": s.simulation.integrator,
            "accuracy": s.simulation.accuracy,
            "max_step": s.simulation.max_step,
            "num_steps": stats["num_steps"],
            "num_derivative_evaluations": stats["num_derivative_evaluations"],
            "largest_step": stats["largest_step"],
            "smallest_step": stats["smallest_step"],
        },
    })
    return LaunchResult(scenario=s, columns=cols, summary=summary, poses=ex["poses"],
                        stats=stats, layout=ld.layout, wave_field=ld.wave_field,
                        steps=scols, units=units)
