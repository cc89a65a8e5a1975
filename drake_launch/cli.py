"""The `drake-launch` command line.

    drake-launch run SCENARIO [--set key.path=value ...] [--out DIR] [--no-progress]
    drake-launch show SCENARIO [--set ...]        print the resolved scenario (all keys)
    drake-launch model SCENARIO --out DIR [--set ...]   write the SDFormat model + meshes

Exit status: 0 success; 2 bad input (scenario, override, mesh, arguments), with a message
naming the file, the key and the allowed range; 3 the simulation diverged (time, body,
cause); no traceback for either, and no output files from a failed run.
"""

from __future__ import annotations

import argparse
import sys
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
                    "scenario_resolved.yaml and the figures fig6/7/8 (PNG) to --out.")
    _add_scenario_args(run)
    run.add_argument("--out", type=Path, default=None,
                     help="output folder (default: runs/<scenario name>)")
    run.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")

    show = sub.add_parser("show", help="print the resolved scenario, defaults included",
                          description="Print SCENARIO with overrides merged over the "
                                      "defaults, as YAML.")
    _add_scenario_args(show)

    model = sub.add_parser("model", help="write the SDFormat model and hull meshes",
                           description="Write package.xml, launch_system.sdf and the OBJ "
                                       "hull meshes of SCENARIO into --out.")
    _add_scenario_args(model)
    model.add_argument("--out", type=Path, required=True, help="folder to write into")
    return parser


def _cmd_run(args) -> int:
    from drake_launch.output.write import write_outputs
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    scenario = load_scenario(args.scenario, args.overrides)
    out = args.out or Path("runs") / scenario.name
    result = run_launch(scenario, progress=not args.no_progress)
    written = write_outputs(result, out, figures=False if args.no_figures else None)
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


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    commands = {"run": _cmd_run, "show": _cmd_show, "model": _cmd_model}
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
