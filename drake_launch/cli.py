"""The `drake-launch` command line.

    drake-launch run SCENARIO [--set key.path=value ...] [--out DIR] [--no-progress]
                     [--playback [--playback-forces] [--meshcat-host HOST]]
    drake-launch show SCENARIO [--set ...]        print the resolved scenario (all keys)
    drake-launch model SCENARIO --out DIR [--set ...]   write the SDFormat model + meshes
    drake-launch play DIR [--host HOST] [--port N] [--forces]   serve a run in Meshcat
    drake-launch bem SCENARIO [--set ...] [--no-progress]   BEM coefficients of its hulls
    drake-launch stability SCENARIO [--map] [...]    the ramp's equilibrium and modes
    drake-launch sweep SWEEP.yaml [--workers N | --scheduler ADDRESS] [--resume]
    drake-launch sweep-plot DIR [--x KEY] [--y KEY] ...   the sweep's figures

Exit status: 0 success; 2 bad input; 3 diverged, or no converged equilibrium; 130 / 143
SIGINT / SIGTERM; 1 an internal error (DRAKE_LAUNCH_DEBUG=1 shows the traceback).
Theory: docs/cli.md.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
import warnings
from pathlib import Path

from drake_launch.errors import DrakeLaunchError, SimulationDiverged

EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_DIVERGED = 3
DEBUG_ENV = "DRAKE_LAUNCH_DEBUG"

OUT_HELP_REPLACE = ("an existing folder that holds only an earlier run's outputs is replaced "
                    "whole (its old figures or playback.html do not linger); a folder holding "
                    "anything else is refused, never deleted")


class Interrupted(BaseException):
    """SIGINT or SIGTERM arrived (raised by the handler `main` installs)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (no usage block): 'drake-launch run: error:
    argument --port: invalid int value: 'x' (see drake-launch run --help)'."""

    def error(self, message):
        text = " ".join(str(message).split())
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {text} (see {self.prog} --help)\n")


class _Signals:
    """SIGINT and SIGTERM raise `Interrupted` once; later ones are ignored so that the
    clean-up after the first (deleting a temporary folder) is not cut short."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.first = None
        self._previous = {}

    def _handler(self, signum, frame):
        if self.first is not None:
            return
        self.first = signum
        raise Interrupted(signum)

    def __enter__(self):
        import threading

        if threading.current_thread() is threading.main_thread():
            for sig in self.SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc):
        for sig, h in self._previous.items():
            signal.signal(sig, h)


def _one_line(text) -> str:
    return " ".join(str(text).split())


def _warn_one_line(message, category, filename, lineno, file=None, line=None):
    print(f"drake-launch: warning: {_one_line(message)}", file=sys.stderr, flush=True)


def _available_cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _load(args):
    """The scenario of the command line, with every file it points at read and checked
    (`diagram.inputs.check_inputs`) before anything runs."""
    from drake_launch.scenario.load import load_scenario

    s = load_scenario(args.scenario, args.overrides)
    from drake_launch.diagram.inputs import check_inputs

    check_inputs(s, str(args.scenario))
    return s


def _add_scenario_args(p: argparse.ArgumentParser):
    p.add_argument("scenario", help="scenario YAML file (see scenarios/)")
    p.add_argument("--set", dest="overrides", action="append", default=[],
                   metavar="KEY.PATH=VALUE",
                   help="override one scenario key, e.g. --set initial.ramp_angle_deg=30 "
                        "(repeatable; the value is read as YAML)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="drake-launch",
        description="Simulate a lifesaving module launched from a ship's stern ramp (Drake).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = sub.add_parser(
        "run", help="simulate a scenario and write its outputs",
        description="Simulate SCENARIO and write timeseries.csv, summary.json, "
                    "scenario_resolved.yaml, trajectory.npz (what 'drake-launch play' "
                    "replays), the figures fig6/7/8 (PNG) and, with --playback, "
                    "playback.html to --out, as one set: written into a temporary sibling "
                    "folder and renamed into place at the end, so the folder holds one "
                    "run's complete set or nothing (also when interrupted: exit 130 for "
                    "Ctrl-C, 143 for SIGTERM). The output path is checked before the "
                    f"simulation starts; {OUT_HELP_REPLACE}.")
    _add_scenario_args(run)
    run.add_argument("--out", default=None,
                     help="output folder (default: runs/<scenario name>); replaced whole if "
                          "it holds an earlier run")
    run.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    run.add_argument("--playback", action="store_true",
                     help="also record the launch in Meshcat and write playback.html: a "
                          "self-contained page (no server needed) that plays the module, "
                          "ramp, pontoon, ship's stern and water surface")
    run.add_argument("--playback-forces", action="store_true",
                     help="draw in playback.html the contact force (magenta) and the "
                          "hydrostatic + drag + slamming force (green) on the module as "
                          "arrows from its centre of mass, 4 m per module weight (implies "
                          "--playback)")
    run.add_argument("--meshcat-host", default="localhost", metavar="HOST",
                     help="with --playback: interface on which the Meshcat server that "
                          "builds playback.html listens while it does (default: localhost; "
                          "'*' for all interfaces)")

    show = sub.add_parser("show", help="print the resolved scenario, defaults included",
                          description="Print SCENARIO with overrides merged over the "
                                      "defaults, as YAML.")
    _add_scenario_args(show)

    model = sub.add_parser("model", help="write the SDFormat model and hull meshes",
                           description="Write package.xml, launch_system.sdf and the OBJ "
                                       "hull meshes of SCENARIO into --out.")
    _add_scenario_args(model)
    model.add_argument("--out", required=True,
                       help="folder to write into (whole: an earlier model's folder is "
                            "replaced, a folder holding anything else refused)")

    _add_stability_parser(sub)
    _add_bem_parser(sub)
    _add_sweep_parser(sub)

    play = sub.add_parser(
        "play", help="serve a recorded run live in Meshcat",
        description="Serve the run recorded in DIR (trajectory.npz and "
                    "scenario_resolved.yaml, written by 'drake-launch run') live in "
                    "Meshcat for interactive viewing, without re-simulating; prints the "
                    "URL to open and serves until Ctrl-C.")
    play.add_argument("run_dir", metavar="DIR", help="output folder of a run")
    play.add_argument("--host", default="localhost",
                      help="interface to listen on (default: localhost; '*' for all "
                           "interfaces)")
    play.add_argument("--port", type=int, default=None,
                      help="TCP port: 0 (any free port) or 1024..65535 (default: the first "
                           "free one from 7000)")
    play.add_argument("--forces", action="store_true",
                      help="draw the contact and hydrodynamic force arrows on the module")
    return parser


#: The module stations of a stability map when --stations is not given (with a module).
DEFAULT_STATIONS = "none,0.5,3,6"


def _add_stability_parser(sub):
    st = sub.add_parser(
        "stability", help="ramp equilibrium, linearisation, modes; stability maps",
        description="Find the static equilibrium of the ramp with its pontoon (alone, or "
                    "with the module resting on it, held by its hook) in still water, "
                    "linearise the Diagram about it and report the equilibrium angle, the "
                    "restoring-moment slope about the hinge, the ramp's pitch period and "
                    "damping ratio and all eigenvalues with their modes (stability.json). "
                    "With --map, sweep hinge height x module station x pontoon volume on "
                    "a Dask cluster and write stability_map.csv and one PNG per station.")
    _add_scenario_args(st)
    st.add_argument("--station", type=float, default=None, metavar="S",
                    help="module's trailing end S m down the ramp, 0 to ramp.length "
                         "(default: the ramp alone)")
    st.add_argument("--hinge-height", type=float, default=None, metavar="H",
                    help="hinge height above nominal still water [m], ship.hinge_height's "
                         "range (default: scenario)")
    st.add_argument("--sea-level", type=float, default=0.0, metavar="Z",
                    help="rise of the mean water level above nominal [m] (default 0); the "
                         "hinge height above it stays in ship.hinge_height's range")
    st.add_argument("--pontoon-volume", type=float, default=None, metavar="V",
                    help="pontoon volume [m^3] (its height changes, within pontoon.height's "
                         "range; default: scenario)")
    st.add_argument("--out", default=None,
                    help="output folder (default: runs/<scenario name>_stability); written "
                         "whole, an earlier study's folder is replaced whole")
    st.add_argument("--map", action="store_true", help="sweep and write stability maps")
    st.add_argument("--hinge-heights", default="4:10:0.5", metavar="A:B:STEP|LIST",
                    help="hinge heights of the map [m] (default 4:10:0.5); every axis: "
                         "finite values, step > 0, at most 200 values, 5000 points per map")
    st.add_argument("--stations", default=None, metavar="LIST",
                    help="module stations of the map [m], 'none' = ramp alone "
                         f"(default {DEFAULT_STATIONS}; none with module.present false)")
    st.add_argument("--pontoon-volumes", default="30:70:10", metavar="A:B:STEP|LIST",
                    help="pontoon volumes of the map [m^3] (default 30:70:10)")
    st.add_argument("--workers", type=int, default=2,
                    help="Dask worker processes for the map, 1 to the number of cores "
                         "(default 2)")
    st.add_argument("--no-progress", action="store_true",
                    help="hide the map's progress bar")
    return st


STABILITY_FLAGS = dict(station="--station", hinge_height="--hinge-height",
                       sea_level="--sea-level", pontoon_volume="--pontoon-volume")


def _map_axes(args, s):
    """The map's axes from the flags, each value through the range of its scenario key."""
    from drake_launch.stability.maps import MAX_AXIS_VALUES, MAX_MAP_POINTS, no_repeats, parse_range
    from drake_launch.stability.study import check_stability_args

    def axis(flag, text):
        try:
            return parse_range(text)
        except ValueError as exc:
            raise DrakeLaunchError(f"{flag}: {exc}") from None

    hs = axis("--hinge-heights", args.hinge_heights)
    vols = axis("--pontoon-volumes", args.pontoon_volumes)
    if args.stations is None:
        args.stations = DEFAULT_STATIONS if s.module.present else "none"
    items = [x.strip() for x in args.stations.split(",") if x.strip()]
    if not items or len(items) > MAX_AXIS_VALUES:
        raise DrakeLaunchError(f"--stations: {len(items)} values; 1 to {MAX_AXIS_VALUES}")
    stations = []
    for x in items:
        if x.lower() == "none":
            stations.append(None)
            continue
        try:
            stations.append(float(x))
        except ValueError:
            raise DrakeLaunchError(f"--stations: {x!r} is not a number or 'none'") from None
    try:
        no_repeats(stations, args.stations)
    except ValueError as exc:
        raise DrakeLaunchError(f"--stations: {exc}") from None
    n = len(hs) * len(vols) * len(stations)
    if n > MAX_MAP_POINTS:
        raise DrakeLaunchError(f"--hinge-heights x --stations x --pontoon-volumes: {n} points, "
                               f"at most {MAX_MAP_POINTS} (~1-3 s each per worker)")
    for st in stations:
        check_stability_args(s, station=st, sea_level=args.sea_level,
                             names={**STABILITY_FLAGS, "station": "--stations"})
    for h in hs:
        check_stability_args(s, hinge_height=h, sea_level=args.sea_level,
                             names={**STABILITY_FLAGS, "hinge_height": "--hinge-heights"})
    for v in vols:
        check_stability_args(s, pontoon_volume=v, sea_level=args.sea_level,
                             names={**STABILITY_FLAGS, "pontoon_volume": "--pontoon-volumes"})
    return hs, stations, vols


def _cmd_stability(args) -> int:
    import json

    s = _load(args)
    from drake_launch.output.write import RunFolder, jsonable
    from drake_launch.stability.maps import (
        bem_solves_needed,
        map_pngs,
        map_summary,
        rows_csv,
        stability_map,
    )
    from drake_launch.stability.study import check_stability_args, ramp_stability

    out = args.out if args.out is not None else str(Path("runs") / f"{s.name}_stability")
    cores = _available_cores()
    if not 1 <= args.workers <= cores:
        raise DrakeLaunchError(f"--workers {args.workers}: 1 to {cores} (the cores available; "
                               "one worker process per core)")
    if args.map:
        hs, stations, vols = _map_axes(args, s)
    else:
        check_stability_args(s, args.station, args.hinge_height, args.sea_level,
                             args.pontoon_volume, names=STABILITY_FLAGS)
    folder = RunFolder(out, kind="stability").open()  # before the study: a bad path first
    args._folder = folder
    try:
        if args.map:
            n_bem = bem_solves_needed(s, hs, stations, vols, args.sea_level)
            if n_bem is None or n_bem:
                many = ("each distinct hinge height and pontoon volume not yet solved needs"
                        if n_bem is None else f"{n_bem} hull state{'s' * (n_bem > 1)} "
                        f"need{'s' * (n_bem == 1)}")
                print(f"drake-launch: stability map: {many} a BEM solve with Capytaine "
                      "first, about a minute each on 2 cores (kept in the cache for later "
                      "runs)", file=sys.stderr, flush=True)
            rows = stability_map(s, hs, stations, vols, args.sea_level, workers=args.workers,
                                 progress=not args.no_progress)
            files = {"stability_map.csv": rows_csv(rows), **map_pngs(rows, s.name)}
            for name, data in files.items():
                folder.write(name, data)
            _stop_if_signalled(args)
            folder.commit()
            print(f"{map_summary(rows)}; wrote {folder.out / 'stability_map.csv'} and "
                  f"{len(set(r['module_station'] for r in rows))} maps")
            return 0
        r = ramp_stability(s, args.station, args.hinge_height, args.sea_level,
                           args.pontoon_volume)
        report = {k: v for k, v in r.items() if not k.startswith("_")}
        folder.write("stability.json",
                     json.dumps(jsonable(report), indent=2, allow_nan=False) + "\n")
        _stop_if_signalled(args)
        folder.commit()
    except BaseException:
        folder.discard()
        raise
    where = "ramp alone" if args.station is None else f"module at {args.station:g} m"
    print(f"{s.name}, {where}, hinge {report['hinge_height_above_water']:.2f} m above water: "
          f"equilibrium {report['equilibrium_angle_deg']:.3f} deg"
          f"{' (on its stop)' if report['on_stop'] else ''}, pontoon {report['pontoon']}, "
          f"restoring slope {report['restoring_moment_slope']:.4g} N m/rad, pitch period "
          f"{report['pitch_period'] or float('nan'):.3f} s, damping ratio "
          f"{report['pitch_damping_ratio'] or 0.0:.4f}, "
          f"{'stable' if report['stable'] else 'UNSTABLE'} ({report['linearisation']['method']})")
    print(f"  wrote {folder.out / 'stability.json'}")
    return 0 if report["converged"] else 3


def _add_bem_parser(sub):
    bem = sub.add_parser(
        "bem", help="BEM added mass, radiation damping and wave forces of the hulls",
        description="Find (shipped with the package or in the cache) or compute with "
                    "Capytaine (the 'bem' extra) the BEM coefficients of the module and "
                    "the pontoon of SCENARIO at their reference floating states; print "
                    "where they are stored and, per hull, A_inf and, at the natural "
                    "frequency of the free hull in heave and in pitch, A and B. Cache: "
                    "$DRAKE_LAUNCH_CACHE/bem, else the user's cache folder.")
    _add_scenario_args(bem)
    bem.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    return bem


def _cmd_bem(args) -> int:
    import math

    s = _load(args)
    from drake_launch.hydro.bem.coefficients import (
        bem_coefficients,
        heave_pitch_stiffness,
        natural_frequency,
    )
    from drake_launch.hydro.bem.request import HEAVE, PITCH, scenario_bem_requests
    from drake_launch.hydro.bem.store import find_stored, shipped_dir
    from drake_launch.model.layout import make_layout

    requests = scenario_bem_requests(s, make_layout(s))
    inertia = {"module": (s.module.mass, s.module.inertia[1]),
               "pontoon": (s.pontoon.mass, s.pontoon.inertia[1])}
    for name, req in requests.items():
        found = find_stored(req)
        where = ("shipped" if found is not None and found.parent == shipped_dir()
                 else "cached" if found is not None else "computed")
        c = bem_coefficients(req, progress=not args.no_progress)
        print(f"{s.name} {name}: {where} {c.path} ({c.hull_panels} hull + {c.lid_panels} "
              f"lid panels, {c.omega.size} frequencies {c.omega[0]:g}-{c.omega[-1]:g} "
              f"rad/s, Capytaine {c.capytaine_version})")
        stiff = heave_pitch_stiffness(req)
        print(f"  {'dof':5s} {'A_inf':>11s} {'w_n rad/s':>9s} {'T_n s':>6s} {'A(w_n)':>11s} "
              f"{'B(w_n)':>11s} {'zeta':>6s}   (free hull: own mass, hydrostatic C)")
        for label, dof, m, k in (("heave", HEAVE, inertia[name][0], stiff[0]),
                                 ("pitch", PITCH, inertia[name][1], stiff[1])):
            nat = natural_frequency(c, dof, m, k)
            head = f"  {label:5s} {c.A_inf[dof, dof]:11.4g}"
            if nat is None:
                print(f"{head} {'-':>9s} (no w_n in the stored range)")
                continue
            wn, an, bn, zeta = nat
            print(f"{head} {wn:9.3f} {2 * math.pi / wn:6.3f} {an:11.4g} "
                  f"{bn:11.4g} {zeta:6.3f}")
    paper = [f"{name}.hydrodynamic_model" for name in requests
             if getattr(s, name).hydrodynamic_model == "paper"]
    if paper:  # computed for a bem scenario of the same hulls, not used by this one
        print(f"drake-launch: note: {args.scenario} sets {' and '.join(paper)} = paper: "
              "these coefficients are not used by its runs (set bem to use them)",
              file=sys.stderr)


def _add_sweep_parser(sub):
    sw = sub.add_parser(
        "sweep", help="run a grid or Monte Carlo set of launches on a Dask cluster",
        description="Run the launches of SWEEP.yaml (a base scenario, fixed overrides, a "
                    "grid or a seeded Monte Carlo set over any scenario keys, wave seeds; "
                    "see scenarios/sweeps/ and drake_launch/sweep/definition.py) on a "
                    "local Dask cluster or an existing one, and write one row per launch "
                    "to DIR/results.parquet (parameters, status and reason, the flattened "
                    "summary, seed, wall time). Each finished launch is kept at once, so "
                    "an interrupted sweep continues with --resume. Exit status: 0 done "
                    "(failed launches are rows), 2 bad sweep file or refused folder, 1 "
                    "the cluster went away, 130/143 interrupted by SIGINT/SIGTERM.")
    sw.add_argument("sweep", type=Path, metavar="SWEEP.yaml", help="sweep file")
    sw.add_argument("--out", type=Path, default=None, metavar="DIR",
                    help="sweep folder (default: runs/<sweep name>_sweep)")
    where = sw.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=2, metavar="N",
                       help="worker processes of the local cluster (default 2)")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="use an existing Dask cluster: its scheduler's address "
                            "(tcp://host:port) or scheduler file")
    sw.add_argument("--resume", action="store_true",
                    help="continue the sweep in DIR where it stopped (the same sweep "
                         "definition only)")
    sw.add_argument("--no-progress", action="store_true", help="hide the progress bar")

    sp = sub.add_parser(
        "sweep-plot", help="operability map, exceedance curves and parameter panels",
        description="From the table in DIR (written by 'drake-launch sweep'; an "
                    "unfinished sweep's finished launches otherwise) write "
                    "operability_map_<OUTCOME>.png (OUTCOME over --x and --y, the worst "
                    "case over seeds per cell, hatched where launches diverged or failed), "
                    "exceedance_<OUTCOME>.png (P(OUTCOME > x) per parameter group) and "
                    "parameters_<OUTCOME>.png (OUTCOME against each swept key).")
    sp.add_argument("sweep_dir", type=Path, metavar="DIR", help="sweep folder")
    sp.add_argument("--x", default=None, metavar="KEY", help="x axis (default: first swept key)")
    sp.add_argument("--y", default=None, metavar="KEY",
                    help="y axis (default: second swept key)")
    sp.add_argument("--color", default=None, metavar="OUTCOME",
                    help="outcome column (default: occupants.governing.ratio, the worst "
                         "occupant criterion ratio over seats and criteria)")
    sp.add_argument("--stat", default="max", choices=("max", "mean", "median", "min"),
                    help="statistic of a map cell over its launches (default max)")
    sp.add_argument("--group", default=None, metavar="KEY[,KEY]",
                    help="exceedance groups (default: every swept key if that gives at "
                         "most 8 groups, else --x)")
    sp.add_argument("--limit", type=float, default=None, metavar="VALUE",
                    help="draw this outcome value (a criterion) on the map and the curves "
                         "(default: 1 for a criterion ratio column, none otherwise)")
    sp.add_argument("--out", type=Path, default=None, metavar="DIR",
                    help="where to write the PNGs (default: the sweep folder)")
    return sw


def _cmd_sweep(args) -> int:
    from drake_launch.sweep.definition import load_sweep
    from drake_launch.sweep.run import SweepAborted, check_sweep_folder, run_sweep

    sweep = load_sweep(args.sweep)
    out = args.out or Path("runs") / f"{sweep.name}_sweep"
    cores = _available_cores()
    if args.scheduler is None and not 1 <= args.workers <= cores:
        raise DrakeLaunchError(f"--workers {args.workers}: 1 to {cores} (the cores available; "
                               "one worker process per core; --scheduler for a larger "
                               "cluster)")
    check_sweep_folder(out)  # a refused folder before the sweep's first line (run_sweep again)
    print(sweep.describe(), flush=True)
    try:
        report = run_sweep(sweep, out, workers=args.workers, scheduler=args.scheduler,
                           resume=args.resume, progress=not args.no_progress)
    except (KeyboardInterrupt, Interrupted) as exc:
        # SIGINT and SIGTERM arrive as `Interrupted` (main's handler); every finished
        # launch is already kept as its own part file.
        from drake_launch.sweep.table import finished_ids

        n = len(finished_ids(out)) if out.is_dir() else 0
        print(f"drake-launch: interrupted: {n} of {len(sweep.launches)} launches kept in "
              f"{out}; continue with: drake-launch sweep {args.sweep} --out {out} --resume",
              file=sys.stderr)
        return 128 + int(getattr(exc, "signum", signal.SIGINT))
    except SweepAborted as exc:
        print(f"drake-launch: error: {exc}", file=sys.stderr)
        return 1
    c = report.counts
    bad = ", ".join(f"{c[s]} {s}" for s in ("diverged", "bad input", "failed") if c.get(s))
    again = f" ({report.resumed} finished before)" if report.resumed else ""
    print(f"{report.num_launches} launches: {c.get('ok', 0)} ok{', ' + bad if bad else ''}"
          f"{again}; {report.wall_time:.1f} s; wrote {report.table}")
    return 0


def _cmd_sweep_plot(args) -> int:
    import math

    from drake_launch.output.write import check_files_folder, write_files
    from drake_launch.sweep.plots import DEFAULT_OUTCOME, default_limit, sweep_pngs
    from drake_launch.sweep.table import read_results

    if args.limit is not None and not math.isfinite(args.limit):
        raise DrakeLaunchError(f"--limit {args.limit}: expected a finite number (the "
                               "outcome value drawn as the limit)")
    if args.out is not None:
        check_files_folder(args.out, "--out")  # before the plots are drawn
    df, manifest = read_results(args.sweep_dir)
    group = [g.strip() for g in args.group.split(",") if g.strip()] if args.group else None
    color = args.color or DEFAULT_OUTCOME
    limit = args.limit if args.limit is not None else default_limit(color)
    pngs = sweep_pngs(df, manifest, x=args.x, y=args.y, color=color,
                      stat=args.stat, group=group, limit=limit, source=str(args.sweep_dir))
    out = args.out or args.sweep_dir
    for path in write_files(out, pngs, "--out"):  # rendered first: a bad --out writes none
        print(f"  wrote {path}")
    if not manifest.get("complete", True):
        print(f"  (an unfinished sweep: {len(df)} of {manifest.get('num_launches')} launches)")
    return 0


def _cmd_run(args) -> int:
    # The scenario first: a bad one is refused before Drake's systems load.
    scenario = _load(args)
    from drake_launch.output.write import RunFolder, write_outputs
    from drake_launch.sim.run import check_run_budget, run_launch

    check_run_budget(scenario, source=str(args.scenario))
    out = args.out if args.out is not None else str(Path("runs") / scenario.name)
    # Checked and created before the simulation: an unusable path costs no simulation.
    folder = RunFolder(out).open()
    args._folder = folder
    try:
        meshcat = None
        if args.playback or args.playback_forces:
            from drake_launch.viz.playback import make_meshcat, quiet_drake_log

            # Started before the run, so a host that cannot be used fails at once; it only
            # lives while playback.html is built, so its "listening at" line is not shown.
            with quiet_drake_log():
                meshcat = make_meshcat(host=args.meshcat_host, port=0)
        _stop_if_signalled(args)  # a signal swallowed while the libraries loaded
        result = run_launch(scenario, progress=not args.no_progress)
        extra = {}
        if meshcat is not None:
            from drake_launch.viz.playback import record_launch

            record_launch(meshcat, result, show_forces=args.playback_forces)
            extra["playback.html"] = meshcat.StaticHtml()
        _stop_if_signalled(args)
        written = write_outputs(result, figures=False if args.no_figures else None,
                                extra=extra, folder=folder)
    except BaseException:
        folder.discard()
        raise
    s = result.summary
    ratio = s["simulated_to_wall_time_ratio"]
    if scenario.module.present:
        left = s["last_ramp_contact_end_time"]
        left = f"{left:.2f} s" if left is not None else "not within the run"
        what = (f"last ramp contact ends: {left}; "
                f"peak |a| = {s['peak_acceleration']['magnitude']['value_g']:.2f} g")
    else:
        what = (f"no module (module.present = false); "
                f"peak ramp angle = {s['peak_ramp_angle']['value_deg']:.2f} deg")
    print(f"{scenario.name}: {s['duration']:.2f} s simulated in {s['wall_time_s']:.2f} s "
          f"(x{ratio:.1f}; start-up {s['startup_time_s']:.1f} s); {what}")
    for path in written.values():
        print(f"  wrote {path}")
    return 0


def _cmd_show(args) -> int:
    from drake_launch.scenario.load import dump_scenario

    sys.stdout.write(dump_scenario(_load(args)))
    return 0


def _cmd_model(args) -> int:
    from drake_launch.model.layout import make_layout
    from drake_launch.model.sdf import write_model
    from drake_launch.output.write import RunFolder

    s = _load(args)
    folder = RunFolder(args.out, kind="model").open()
    args._folder = folder
    try:
        path = write_model(folder.tmp, s, make_layout(s))
        _stop_if_signalled(args)
        folder.commit()
    except BaseException:
        folder.discard()
        raise
    print(f"wrote {folder.out / path.name}")
    return 0


def _cmd_play(args) -> int:
    from drake_launch.viz.playback import check_host, check_port, make_meshcat, record_launch
    from drake_launch.viz.recorded import load_recorded_run

    check_port(args.port)  # the flags first: cheaper than reading the run
    check_host(args.host)
    result = load_recorded_run(args.run_dir)
    meshcat = make_meshcat(host=args.host, port=args.port)
    record_launch(meshcat, result, show_forces=args.forces)
    print(f"{result.scenario.name}: serving {args.run_dir} at {meshcat.web_url()} "
          "(Ctrl-C to stop)", flush=True)
    args._signal_stops = True  # from here on Ctrl-C or SIGTERM is the normal stop: exit 0
    try:
        while True:
            time.sleep(0.5)
    except Interrupted:  # Ctrl-C, or a service manager's SIGTERM: a normal stop
        # Drake's Meshcat lets an open browser's idle connections time out (~10 s).
        print("stopped; closing Meshcat (an open browser tab can hold it ~10 s)",
              flush=True)
    return 0


def _interrupted(signum, args) -> int:
    folder = getattr(args, "_folder", None)
    what = f"after {folder.out} was written" if folder and folder.committed else \
        "nothing written"
    print(f"drake-launch: interrupted by {signal.Signals(signum).name}; {what}",
          file=sys.stderr)
    return 128 + int(signum)


def _stop_if_signalled(args) -> None:
    """Raise `Interrupted` if a SIGINT or SIGTERM arrived and was swallowed on the way
    (a library's ``except BaseException``: trimesh's import catches one), so that a
    command stops before its next long step or its outputs, not after them."""
    signals = getattr(args, "_signals", None)
    if signals is not None and signals.first is not None:
        raise Interrupted(signals.first)


def main(argv=None) -> int:
    """Run the command line; returns the exit status (module docstring)."""
    previous_showwarning = warnings.showwarning
    warnings.showwarning = _warn_one_line
    signals = _Signals()
    args = None
    try:
        with signals:
            try:
                parser = build_parser()
                args = parser.parse_args(argv)
                args._signals = signals
                if args.command not in ("show", "play", "sweep-plot"):  # they compute nothing
                    from drake_launch.cache import check_cache

                    check_cache()
                commands = {"run": _cmd_run, "show": _cmd_show, "model": _cmd_model,
                            "play": _cmd_play, "stability": _cmd_stability, "bem": _cmd_bem,
                            "sweep": _cmd_sweep, "sweep-plot": _cmd_sweep_plot}
                code = commands[args.command](args)
            except SystemExit:
                raise
            except BaseException as exc:
                # A signal raises `Interrupted` wherever Python runs next; inside a compiled
                # call (numba, a pybind11 callback) it can come back wrapped in another
                # exception (SystemError, RuntimeError, even SimulationDiverged), so the
                # handler's record decides, not the exception's type.
                if signals.first is not None or isinstance(exc, (Interrupted,
                                                                 KeyboardInterrupt)):
                    signum = signals.first if signals.first is not None else signal.SIGINT
                    return _interrupted(signum, args)
                return _report(exc)
            if signals.first is not None and not getattr(args, "_signal_stops", False):
                return _interrupted(signals.first, args)  # arrived, swallowed on the way
            return code
    finally:
        warnings.showwarning = previous_showwarning


def _report(exc: BaseException) -> int:
    """One line on stderr for an exception that ended a command; its exit status."""
    if isinstance(exc, SimulationDiverged):
        print(f"drake-launch: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_DIVERGED
    if isinstance(exc, DrakeLaunchError):
        print(f"drake-launch: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if isinstance(exc, BrokenPipeError):  # e.g. 'drake-launch show ... | head'
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + int(signal.SIGPIPE)
    if isinstance(exc, MemoryError):
        print("drake-launch: error: out of memory", file=sys.stderr)
        return EXIT_INTERNAL
    if not isinstance(exc, Exception) or os.environ.get(DEBUG_ENV):
        raise exc
    print(f"drake-launch: internal error: {type(exc).__name__}: {_one_line(exc)[:300]} "
          f"(set {DEBUG_ENV}=1 for the traceback)", file=sys.stderr)
    return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
