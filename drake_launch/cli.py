"""The `drake-launch` command line.

    drake-launch run SCENARIO [--set key.path=value ...] [--out DIR] [--no-progress]
                     [--playback [--playback-forces] [--meshcat-host HOST]]
    drake-launch show SCENARIO [--set ...]        print the resolved scenario (all keys)
    drake-launch model SCENARIO --out DIR [--set ...]   write the SDFormat model + meshes
    drake-launch play DIR [--host HOST] [--port N] [--forces]   serve a run in Meshcat

Exit status: 0 success; 2 bad input (scenario, override, mesh, arguments), with a message
naming the file, the key and the allowed range; 3 the simulation diverged (time, body,
cause); no traceback for either, and no output files from a failed run.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path

from drake_launch.errors import DrakeLaunchError, SimulationDiverged

EXIT_BAD_INPUT = 2
EXIT_DIVERGED = 3


def _add_scenario_args(p: argparse.ArgumentParser):
    p.add_argument("scenario", type=Path, help="scenario YAML file (see scenarios/)")
    p.add_argument("--set", dest="overrides", action="append", default=[],
                   metavar="KEY.PATH=VALUE",
                   help="override one scenario key, e.g. --set initial.ramp_angle_deg=30 "
                        "(repeatable; the value is read as YAML)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="drake-launch",
        description="Simulate a lifesaving module launched from a ship's stern ramp (Drake).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = sub.add_parser(
        "run", help="simulate a scenario and write its outputs",
        description="Simulate SCENARIO and write timeseries.csv, summary.json, "
                    "scenario_resolved.yaml, trajectory.npz (what 'drake-launch play' "
                    "replays), the figures fig6/7/8 (PNG) and, with --playback, "
                    "playback.html to --out.")
    _add_scenario_args(run)
    run.add_argument("--out", type=Path, default=None,
                     help="output folder (default: runs/<scenario name>)")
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
    model.add_argument("--out", type=Path, required=True, help="folder to write into")

    play = sub.add_parser(
        "play", help="serve a recorded run live in Meshcat",
        description="Serve the run recorded in DIR (trajectory.npz and "
                    "scenario_resolved.yaml, written by 'drake-launch run') live in "
                    "Meshcat for interactive viewing, without re-simulating; prints the "
                    "URL to open and serves until Ctrl-C.")
    play.add_argument("run_dir", type=Path, metavar="DIR", help="output folder of a run")
    play.add_argument("--host", default="localhost",
                      help="interface to listen on (default: localhost; '*' for all "
                           "interfaces)")
    play.add_argument("--port", type=int, default=None,
                      help="TCP port (default: the first free one from 7000; 0: any free "
                           "port)")
    play.add_argument("--forces", action="store_true",
                      help="draw the contact and hydrodynamic force arrows on the module")
    return parser


def _cmd_run(args) -> int:
    from drake_launch.output.write import write_outputs
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    scenario = load_scenario(args.scenario, args.overrides)
    out = args.out or Path("runs") / scenario.name
    meshcat = None
    if args.playback or args.playback_forces:
        from drake_launch.viz.playback import make_meshcat, quiet_drake_log

        # Started before the run, so a host that cannot be used fails at once; it only
        # lives while playback.html is built, so its "listening at" line is not shown.
        with quiet_drake_log():
            meshcat = make_meshcat(host=args.meshcat_host, port=0)
    result = run_launch(scenario, progress=not args.no_progress)
    html = None
    if meshcat is not None:
        from drake_launch.viz.playback import record_launch

        record_launch(meshcat, result, show_forces=args.playback_forces)
        html = meshcat.StaticHtml()
    written = write_outputs(result, out, figures=False if args.no_figures else None)
    if html is not None:
        from drake_launch.output.write import atomic_write_text

        atomic_write_text(out / "playback.html", html)
        written["playback.html"] = out / "playback.html"
    s = result.summary
    ratio = s["simulated_to_wall_time_ratio"]
    left = s["last_ramp_contact_end_time"]
    left = f"{left:.2f} s" if left is not None else "not within the run"
    print(f"{scenario.name}: {s['duration']:.2f} s simulated in {s['wall_time_s']:.2f} s "
          f"(x{ratio:.1f}); last ramp contact ends: {left}; "
          f"peak |a| = {s['peak_acceleration']['magnitude']['value_g']:.2f} g")
    for path in written.values():
        print(f"  wrote {path}")
    return 0


def _cmd_show(args) -> int:
    from drake_launch.scenario.load import dump_scenario, load_scenario

    sys.stdout.write(dump_scenario(load_scenario(args.scenario, args.overrides)))
    return 0


def _cmd_model(args) -> int:
    from drake_launch.plant.layout import make_layout
    from drake_launch.plant.sdf import write_model
    from drake_launch.scenario.load import load_scenario

    s = load_scenario(args.scenario, args.overrides)
    path = write_model(args.out, s, make_layout(s))
    print(f"wrote {path}")
    return 0


def _cmd_play(args) -> int:
    from drake_launch.viz.playback import make_meshcat, record_launch
    from drake_launch.viz.recorded import load_recorded_run

    result = load_recorded_run(args.run_dir)
    meshcat = make_meshcat(host=args.host, port=args.port)
    record_launch(meshcat, result, show_forces=args.forces)
    print(f"{result.scenario.name}: serving {args.run_dir} at {meshcat.web_url()} "
          "(Ctrl-C to stop)", flush=True)

    def stop(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, stop)  # a service manager's stop: same exit
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        # Drake's Meshcat lets an open browser's idle connections time out (~10 s).
        print("stopped; closing Meshcat (an open browser tab can hold it ~10 s)",
              flush=True)
    finally:
        signal.signal(signal.SIGTERM, previous)
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    commands = {"run": _cmd_run, "show": _cmd_show, "model": _cmd_model, "play": _cmd_play}
    try:
        return commands[args.command](args)
    except SimulationDiverged as exc:
        print(f"drake-launch: error: {exc}", file=sys.stderr)
        return EXIT_DIVERGED
    except DrakeLaunchError as exc:
        print(f"drake-launch: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
