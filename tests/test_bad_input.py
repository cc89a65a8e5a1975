"""Every bad input a new user tried ends in one clear line and writes nothing.

One parametrised table per class of input (scenario documents, non-finite numbers,
names and strings, overrides, tables and records, hull meshes, command-line flags, output
folders, the run's budget). Each case asserts the exit status, that stderr is one line
without a traceback, what the line names (the file or flag, the key, the value or what is
allowed) and that nothing was written anywhere in the test's folder. The cases run
in-process (`cli.main`, seconds for the whole table); `test_representatives_in_a_subprocess`
runs one case of each class as a real `drake-launch` process, where the exit status and
the absence of a traceback come from the interpreter itself.
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import trimesh

from drake_launch import cli
from tests.conftest import REPO, SCENARIO1

CLI = [sys.executable, "-m", "drake_launch.cli"]
RAO = REPO / "scenarios" / "rao" / "box_ship_150m.csv"


@dataclasses.dataclass
class Case:
    """A bad input: files to create in the test folder (name → text or bytes), the
    command line ("{d}" is the test folder), the exit status and what stderr names."""

    id: str
    args: list
    expect: list
    files: dict = dataclasses.field(default_factory=dict)
    code: int = 2


def run_args(scenario="{d}/s.yaml", *extra):
    return ["run", scenario, "--out", "{d}/out", "--no-progress", *extra]


def yaml_case(id, text, expect, extra=()):
    return Case(id, run_args("{d}/s.yaml", *extra), expect, {"s.yaml": text})


def _bomb(levels=9):
    lines = ["x0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for i in range(1, levels):
        lines.append(f"x{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]")
    return "\n".join("_" + ln for ln in lines) + f"\nmodule:\n  center_of_mass: *a{levels - 1}\n"


# --------------------------------------------------------------------------- classes

DOCUMENT = [  # the YAML document itself
    yaml_case("top-level list", "- a\n- b\n", ["s.yaml", "<top level>", "mapping", "list"]),
    yaml_case("top-level scalar", "42\n", ["s.yaml", "<top level>", "mapping"]),
    yaml_case("top-level text", "hello world\n", ["<top level>", "mapping", "hello world"]),
    yaml_case("duplicate key", "name: a\nname: b\n", ["'name'", "duplicate", "lines 1 and 2"]),
    yaml_case("duplicate nested key", "ramp:\n  length: 18\n  length: 19\n",
              ["'ramp.length'", "duplicate", "lines 2 and 3"]),
    yaml_case("alias bomb", _bomb(), ["s.yaml", "aliases", "100000"]),
    yaml_case("recursive alias", "module:\n  inertia: &a [1, *a]\n", ["alias", "line 2"]),
    yaml_case("nesting 3000 deep", "module: " + "[" * 3000 + "]" * 3000 + "\n",
              ["nested", "32"]),
    yaml_case("python tag", "module: !!python/object/apply:os.system ['echo hi']\n",
              ["tag", "python/object/apply:os.system", "line 1"]),
    yaml_case("custom tag", "module: !box 3\n", ["'!box'", "not used"]),
    yaml_case("two documents", "name: a\n---\nname: b\n", ["single document", "line 2"]),
    yaml_case("unclosed list", "module:\n  inertia: [1, 2\n", ["not valid YAML", "line 3"]),
    yaml_case("tab indentation", "module:\n\tmass: 1\n", ["not valid YAML", "'\\t'"]),
    yaml_case("list as a key", "? [a, b]\n: 1\n", ["unhashable key"]),
    yaml_case("number as a key", "1: 2\n", ["key '1'", "unknown key"]),
    yaml_case("section is a list", "module: [1, 2]\n", ["'module'", "mapping", "a list"]),
    Case("latin-1 file", run_args(), ["s.yaml", "not UTF-8", "0xe9"],
         {"s.yaml": "name: caf\xe9\n".encode("latin-1")}),
    Case("UTF-16 file", run_args(), ["not UTF-8"], {"s.yaml": "name: x\n".encode("utf-16")}),
    Case("NUL byte", run_args(), ["s.yaml", "not valid YAML", "#x0000"],
         {"s.yaml": b"name: a\x00b\n"}),
    Case("2 MB file", run_args(), ["s.yaml", "larger than", "1000000"],
         {"s.yaml": "# padding\n" * 200_000}),
    Case("scenario is a folder", run_args("{d}"), ["is a folder"]),
    Case("scenario missing", run_args("{d}/nope.yaml"), ["nope.yaml", "not found"]),
]

NON_FINITE = [  # numbers, lists included
    yaml_case("inf in an inertia", "module:\n  inertia: [.inf, 334000, 334000]\n",
              ["'module.inertia[0]'", "inf", "not a finite number"]),
    yaml_case("inf in a centre of mass", "module:\n  center_of_mass: [6.3, 0, .inf]\n",
              ["'module.center_of_mass[2]'", "not a finite number"]),
    yaml_case("nan in a start position",
              "initial:\n  module:\n    placement: pose\n    position: [.nan, 0, -1]\n",
              ["'initial.module.position[0]'", "nan", "not a finite number"]),
    yaml_case("-inf in the RAO origin", "ship:\n  rao_origin: [-.inf, 0, 0]\n",
              ["'ship.rao_origin[0]'", "not a finite number"]),
    yaml_case("nan in a damping list", "ship:\n  linear_damping: [1, 1, .nan, 1, 1, 1]\n",
              ["'ship.linear_damping[2]'", "nan"]),
    yaml_case("inf in an added mass", "module:\n  added_mass: [1, 1, 1, 1, 1, .inf]\n",
              ["'module.added_mass[5]'"]),
    yaml_case("'inf' as text", "module:\n  mass: inf\n", ["'module.mass'", "not a finite",
                                                       "(1, 1e+06] kg"]),
    yaml_case("1e400 seed", "seed: 1e400\n", ["'seed'", "not a finite number"]),
    yaml_case("huge integer", "contact:\n  nodes_along: 99999999999999999999999999\n",
              ["'contact.nodes_along'", "[2, 100]"]),
    yaml_case("nan scalar", "contact:\n  friction: .nan\n", ["'contact.friction'", "nan"]),
    yaml_case("words in a list", "module:\n  inertia: [a, b, c]\n",
              ["'module.inertia[0]'", "expected a number", "'a'"]),
    yaml_case("bool in a list", "module:\n  inertia: [true, 1, 1]\n",
              ["'module.inertia[0]'", "expected a number", "True"]),
    yaml_case("list in a list", "module:\n  inertia: [[1], 2, 3]\n",
              ["'module.inertia[0]'", "expected a number"]),
    yaml_case("short list", "module:\n  inertia: [1, 2]\n", ["'module.inertia'", "3 values",
                                                             "got 2"]),
    yaml_case("fraction for an integer", "seed: 1.5\n", ["'seed'", "integer"]),
]

BODIES = [  # finite values that Drake would refuse with an assertion, or that misplace
    yaml_case("inertia against the triangle inequality", "module:\n  inertia: [1, 1, 1e6]\n",
              ["'module.inertia'", "triangle inequality"]),
    yaml_case("ship radii against the triangle inequality",
              "ship:\n  radii_of_gyration: [100, 1, 1]\n",
              ["'ship.radii_of_gyration'", "triangle"]),
    yaml_case("module on the deck with its centre of mass over the ramp",
              "initial:\n  module:\n    placement: on_deck\n    station: 5\n",
              ["'initial.module.station'", "off the deck", "at most -6.3 m"]),
    yaml_case("water shallower than a floating ship's draught",
              "environment:\n  water_depth: 1\nship:\n  motion: free\n",
              ["'environment.water_depth'", "ship.draught = 6 m", "sea floor",
               "ship.motion = free"]),
    yaml_case("a time in minutes:seconds", "simulation:\n  duration: 1:30\n",
              ["'simulation.duration'", "expected a number, got '1:30'"]),
    yaml_case("an integer of 400 digits", "module:\n  mass: " + "9" * 400 + "\n",
              ["'module.mass'", "not a finite number", "allowed range (1, 1e+06] kg"]),
    yaml_case("module mass in tonnes", "module:\n  mass: 43.626\n",
              ["'module.mass'", "43.626 kg", "173.7 m^3", "0.251 kg/m^3", "[2, 8000] kg/m^3",
               "[347.5, 1e+06] kg"]),
    yaml_case("pontoon mass of a few kilograms", "pontoon:\n  mass: 5\n",
              ["'pontoon.mass'", "52.26 m^3", "[104.5, 4.181e+05] kg"]),
    yaml_case("module inertia no body in the hull can have",
              "module:\n  inertia: [1.0e+7, 1.0e+7, 1.0e+7]\n",
              ["'module.inertia[0]'", "I_xx = 1e+07", "at most 4.349e+05 kg m^2",
               "radius of gyration would be 15.14 m"]),
    yaml_case("centre of mass outside the hull", "module:\n  center_of_mass: [1e5, 0, 1]\n",
              ["'module.center_of_mass[0]'", "outside the module's hull", "[0, 12.3] m"]),
    yaml_case("start position 1e300 m away",
              "initial:\n  module:\n    placement: pose\n    position: [1e300, 0, 0]\n",
              ["'initial.module.position[0]'", "10000 m"]),
    yaml_case("module beyond the ramp's end", "initial:\n  module:\n    station: 1000\n",
              ["'initial.module.station'", "on the ramp", "18.3 m"]),
    yaml_case("module beyond the deck",
              "initial:\n  module:\n    placement: on_deck\n    station: -1000\n",
              ["'initial.module.station'", "modelled deck", "-30 m"]),
]

STRINGS = [  # the run name and the other strings
    yaml_case("name ../../x", "name: ../../x\n", ["'name'", "../../x", "one plain folder"]),
    yaml_case("absolute name", "name: /tmp/escape\n", ["'name'", "/tmp/escape"]),
    yaml_case("empty name", "name: ''\n", ["'name'", "empty"]),
    yaml_case("hidden name", "name: .x\n", ["'name'", "start with '.'"]),
    yaml_case("name of 1000 characters", f"name: {'x' * 1000}\n", ["'name'", "100 characters"]),
    yaml_case("name with a line break", 'name: "a\\nb"\n', ["'name'", "control"]),
    yaml_case("NUL in a mesh path", 'module:\n  hull_mesh: "a\\0b"\n',
              ["'module.hull_mesh'", "control characters"]),
    yaml_case("bell in the description", 'description: "ding\\a"\n',
              ["'description'", "control"]),
    yaml_case("number for a string", "name: 3\n", ["'name'", "expected a string"]),
    yaml_case("unknown choice", "simulation:\n  integrator: rk4\n",
              ["'simulation.integrator'", "'rk4'", "runge_kutta3"]),
]

OVERRIDES = [  # --set key.path=value
    Case("no '='", run_args(str(SCENARIO1), "--set", "contact.friction"),
         ["--set", "key.path=value"]),
    Case("empty key", run_args(str(SCENARIO1), "--set", "=1"), ["--set", "empty key"]),
    Case("bad key", run_args(str(SCENARIO1), "--set", "a..b=1"), ["--set", "a..b", "dots"]),
    Case("unclosed value", run_args(str(SCENARIO1), "--set", "module.inertia=[1, 2"),
         ["--set module.inertia", "not valid YAML"]),
    Case("1e999", run_args(str(SCENARIO1), "--set", "module.mass=1e999"),
         ["--set module.mass", "'module.mass'", "not a finite"]),
    Case("nan", run_args(str(SCENARIO1), "--set", "module.mass=.nan"), ["'module.mass'", "nan"]),
    Case("mapping for a string", run_args(str(SCENARIO1), "--set", "name=a: b"),
         ["'name'", "expected a string"]),
    Case("field of a list", run_args(str(SCENARIO1), "--set", "module.center_of_mass.x=1"),
         ["--set module.center_of_mass.x", "'module.center_of_mass'", "expected a list"]),
    Case("wrong length", run_args(str(SCENARIO1), "--set", "initial.module.position=[1, 2]"),
         ["'initial.module.position'", "3 values"]),
    Case("unknown key inside a mapping",
         run_args(str(SCENARIO1), "--set", "module={mass: 1000, bad: 2}"),
         ["'module.bad'", "unknown key"]),
    Case("alias bomb in a value",
         run_args(str(SCENARIO1), "--set", "module.inertia=" + "[" * 40 + "]" * 40),
         ["--set module.inertia", "nested"]),
    Case("negative duration", run_args(str(SCENARIO1), "--set", "simulation.duration=-1"),
         ["'simulation.duration'", "(0, 36000] s"]),
    Case("huge duration", run_args(str(SCENARIO1), "--set", "simulation.duration=1e12"),
         ["'simulation.duration'", "1e+12"]),
    Case("a regular wave steeper than breaking",
         run_args(str(SCENARIO1), "--set", "effects.waves=true", "--set",
                  "waves.regular.height=0.5", "--set", "waves.regular.period=0.6"),
         ["'waves.regular.height'", "Miche", "at most 0.0798 m"]),
]


def _waves(sea, name):
    return (f"effects:\n  waves: true\nwaves:\n  sea: {sea}\n  {sea}: {name}\n"
            "  ramp_time: 1.0\n")


def _record(z, t=None):
    t = np.arange(len(z)) * 0.5 if t is None else t
    return "time_s,elevation_m\n" + "".join(f"{a},{b}\n" for a, b in zip(t, z, strict=True))


GOOD_Z = [0.1, 0.5, -0.2, 0.3, -0.4, 0.2, 0.0, -0.1, 0.25, -0.3]
COMPONENTS = "amplitude_m,period_s,phase_deg,direction_deg\n"
RAO_HEADER = RAO.read_text().splitlines()[2] + "\n"
RAO_ROW = "0,8,0.1,0,0,0,0.2,0,0,0,0.2,0,0,0\n"


def record_case(id, body, expect):
    return Case(id, run_args(), ["r.csv", "'waves.record'", *expect],
                {"s.yaml": _waves("record", "r.csv"), "r.csv": body})


def table_case(id, body, expect):
    return Case(id, run_args(), ["c.csv", "'waves.table'", *expect],
                {"s.yaml": _waves("table", "c.csv"), "c.csv": body})


def rao_case(id, body, expect):
    return Case(id, run_args(), ["rao.csv", "'ship.rao_table'", *expect],
                {"s.yaml": "ship:\n  motion: rao\n  rao_table: rao.csv\n", "rao.csv": body})


TABLES = [  # wave component tables, elevation records, RAO tables
    record_case("NaN elevation", _record(GOOD_Z[:4] + ["nan"] + GOOD_Z[5:]),
                ["line 6", "'elevation_m'", "not a finite number"]),
    record_case("elevation 1e300", _record(GOOD_Z[:3] + [1e300] + GOOD_Z[4:]),
                ["line 5", "outside [-30, 30] m"]),
    record_case("time going back", _record(GOOD_Z, [0, 0.5, 1, 1.5, 1.2, 2, 2.5, 3, 3.5, 4]),
                ["line 6", "time_s", "increase"]),
    record_case("uneven sampling", _record(GOOD_Z, [0, 0.5, 1, 1.5, 2, 2.7, 3, 3.5, 4, 4.5]),
                ["uniformly sampled"]),
    record_case("three samples", _record(GOOD_Z[:3]), ["3 samples", "at least 8"]),
    record_case("constant record", _record([0.5] * 10), ["constant", "no wave"]),
    record_case("header only", "time_s,elevation_m\n", ["0 data rows"]),
    record_case("empty file", "", ["empty"]),
    record_case("words", _record(GOOD_Z[:2] + ["abc"] + GOOD_Z[3:]),
                ["line 4", "unreadable number 'abc'"]),
    record_case("short row", "time_s,elevation_m\n0,0.1\n0.5\n", ["line 3", "1 values", "2"]),
    record_case("missing column", "time,elevation_m\n0,1\n", ["lacks the columns", "time_s"]),
    record_case("duplicate column", "time_s,time_s\n0,1\n", ["'time_s' appears twice"]),
    Case("latin-1 record", run_args(), ["r.csv", "not UTF-8"],
         {"s.yaml": _waves("record", "r.csv"), "r.csv": "time_s,élévation\n".encode("latin-1")}),
    Case("record missing", run_args(), ["missing.csv", "'waves.record'", "not found"],
         {"s.yaml": _waves("record", "missing.csv")}),
    table_case("NaN period", COMPONENTS + "1.0,nan,0,0\n", ["line 2", "'period_s'",
                                                             "not a finite"]),
    table_case("period and frequency that disagree", "amplitude_m,period_s,frequency_hz,"
               "phase_deg,direction_deg\n1,8,0.125,0,0\n1,8,0.2,0,0\n",
               ["line 3", "period_s = 8 and frequency_hz = 0.2 disagree", "periods 8 s and 5 s"]),
    table_case("a misspelt column", "amplitude_m,period_s,phase_deg,direction_deg,"
               "drection_deg\n1,8,0,0,0\n", ["'drection_deg'", "'direction_deg' misspelt"]),
    table_case("a component steeper than breaking", COMPONENTS + "3.0,1.0,0,0\n",
               ["amplitude 3 m at period 1 s", "Miche's breaking limit", "0.222 m"]),
    table_case("negative amplitude", COMPONENTS + "-1.0,8,0,0\n",
               ["'amplitude_m'", "outside [0, 15] m"]),
    table_case("zero period", COMPONENTS + "1.0,0,0,0\n", ["'period_s'", "(0.5, 40] s"]),
    table_case("amplitude 1e6", COMPONENTS + "1e6,8,0,0\n", ["'amplitude_m'", "1e+06"]),
    table_case("no rows", COMPONENTS, ["0 data rows", "at least 1"]),
    table_case("frequency 1e9 Hz", "amplitude_m,frequency_hz,phase_deg,direction_deg\n"
               "1,1e9,0,0\n", ["'frequency_hz'", "Hz"]),
    table_case("trailing comma header", "amplitude_m,period_s,phase_deg,direction_deg,\n"
               "1,8,0,0,\n", ["empty column name"]),
    table_case("inf phase", COMPONENTS + "1,8,inf,0\n", ["'phase_deg'", "not a finite"]),
    rao_case("header only", RAO_HEADER, ["0 data rows"]),
    rao_case("short row", RAO_HEADER + "0,8,0.1,0\n", ["line 2", "4 values", "14 columns"]),
    rao_case("NaN amplitude", RAO_HEADER + RAO_ROW.replace("0.2", "nan", 1),
             ["'heave_amp'", "not a finite"]),
    rao_case("duplicate pair", RAO_HEADER + RAO_ROW + RAO_ROW, ["line 3", "second row"]),
    rao_case("incomplete grid", RAO_HEADER + RAO_ROW + RAO_ROW.replace("0,8", "30,9", 1),
             ["every (direction, period) pair", "2 directions x 2 periods but 2 rows"]),
    rao_case("amplitudes in mm", RAO_HEADER + RAO_ROW.replace("0.2", "200", 1),
             ["'heave_amp'", "[0, 20] m/m"]),
    rao_case("negative period", RAO_HEADER + RAO_ROW.replace("0,8", "0,-8", 1),
             ["'period_s'", "(0, 1000] s"]),
]


def _ellipsoid(extents, subdivisions):
    m = trimesh.creation.icosphere(subdivisions=subdivisions)
    m.apply_scale(np.asarray(extents) / 2.0)
    m.apply_translation([extents[0] / 2.0, 0.0, extents[2] / 2.0])
    return m


def _shells(*meshes):
    """One mesh of several closed shells."""
    return trimesh.util.concatenate(meshes)


def _inverted(mesh, offset):
    mesh = mesh.copy()
    mesh.apply_translation(offset)
    mesh.invert()
    return mesh


def _nan_vertex(obj_text: str) -> str:
    """The OBJ text with its first vertex's x made NaN."""
    lines = obj_text.splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith("v "))
    lines[i] = "v nan " + " ".join(lines[i].split()[2:])
    return "\n".join(lines) + "\n"


def _mesh_bytes(mesh, kind="stl"):
    return mesh.export(file_type=kind)


MODULE = (12.3, 5.65, 2.5)
MESHES = [  # user hull meshes
    Case("mesh in millimetres", run_args(),
         ["'module.hull_mesh'", "hull.stl", "module.length = 12.3 m", "within 10%"],
         {"s.yaml": "module:\n  hull_mesh: hull.stl\n",
          "hull.stl": _mesh_bytes(_ellipsoid(np.array(MODULE) * 1000, 2))}),
    Case("mesh with swapped axes", run_args(),
         ["'module.hull_mesh'", "along x", "within 10%"],
         {"s.yaml": "module:\n  hull_mesh: hull.stl\n",
          "hull.stl": _mesh_bytes(_ellipsoid(MODULE[::-1], 2))}),
    Case("mesh of 327,680 faces", run_args(),
         ["'module.hull_mesh'", "327680 faces", "100000", "us per face"],
         {"s.yaml": "module:\n  hull_mesh: hull.stl\n",
          "hull.stl": _mesh_bytes(_ellipsoid(MODULE, 7))}),
    Case("panel size 0.05 m", run_args(str(SCENARIO1), "--set", "module.panel_size=0.05"),
         ["'module.panel_size'", "faces", "100000"]),
    Case("garbage mesh file", run_args(),
         ["'module.hull_mesh'", "hull.stl", "neither a binary STL", "nor an ASCII STL"],
         {"s.yaml": "module:\n  hull_mesh: hull.stl\n",
          "hull.stl": b"\x00" * 80 + (1000).to_bytes(4, "little") + b"\xff" * 99}),
    Case("ASCII garbage mesh file", run_args(), ["'module.hull_mesh'", "hull.stl"],
         {"s.yaml": "module:\n  hull_mesh: hull.stl\n", "hull.stl": b"\x00\x01 not a mesh"}),
    Case("mesh with a hole", run_args(), ["'module.hull_mesh'", "not watertight"],
         {"s.yaml": "module:\n  hull_mesh: hull.obj\n",
          "hull.obj": (lambda m: (m.update_faces(np.arange(len(m.faces)) != 0),
                                  m.export(file_type="obj"))[1])(_ellipsoid(MODULE, 2))}),
    Case("mesh not STL or OBJ", run_args(), ["'module.hull_mesh'", "STL or OBJ"],
         {"s.yaml": "module:\n  hull_mesh: hull.ply\n", "hull.ply": b"ply\n"}),
    Case("hollow mesh (an inner shell inside out)", run_args(),
         ["'module.hull_mesh'", "2 closed shells", "inside out", "hollow"],
         {"s.yaml": "module:\n  hull_mesh: hull.stl\n",
          "hull.stl": _mesh_bytes(_shells(_ellipsoid(MODULE, 2),
                                          _inverted(_ellipsoid(np.array(MODULE) * 0.8, 2),
                                                    [1.23, 0, 0.25])))}),
    Case("mesh of two overlapping shells", run_args(),
         ["'module.hull_mesh'", "shells 0 and 1 overlap", "count twice"],
         {"s.yaml": "module:\n  hull_mesh: hull.stl\n",
          "hull.stl": _mesh_bytes(_shells(_ellipsoid(MODULE, 2),
                                          _ellipsoid(np.array(MODULE) * 0.5, 2)))}),
    Case("mesh with a NaN vertex", run_args(), ["'module.hull_mesh'", "non-finite vertex"],
         {"s.yaml": "module:\n  hull_mesh: hull.obj\n",
          "hull.obj": _nan_vertex(_ellipsoid(MODULE, 1).export(file_type="obj"))}),
    Case("pontoon mesh off its centred frame", run_args(),
         ["'pontoon.hull_mesh'", "origin of the pontoon's centred frame", "z = 0",
          "[49.4, 50.6] m"],
         {"s.yaml": "pontoon:\n  hull_mesh: p.stl\n",
          "p.stl": _mesh_bytes(trimesh.creation.box(extents=(6.7, 6.5, 1.2)).apply_translation(
              [0, 0, 50.0]))}),
]

ST = ["stability", str(SCENARIO1), "--out", "{d}/out", "--no-progress"]
FLAGS = [  # command-line flags through the ranges of the keys they stand for
    Case("--hinge-height 1e9", [*ST, "--hinge-height", "1e9"],
         ["--hinge-height", "'ship.hinge_height'", "1e+09", "[-5, 40] m"]),
    Case("--hinge-height nan", [*ST, "--hinge-height", "nan"],
         ["--hinge-height", "nan", "not a finite"]),
    Case("--station off the ramp", [*ST, "--station", "-3"],
         ["--station", "not on the ramp", "[0, 18.3] m"]),
    Case("--station 1e9", [*ST, "--station", "1e9"], ["--station", "[-1000, 1000] m"]),
    Case("--pontoon-volume 0", [*ST, "--pontoon-volume", "0"],
         ["--pontoon-volume", "value 0", "[4.355, 435.5] m^3", "pontoon.height's range"]),
    Case("--pontoon-volume 1e9", [*ST, "--pontoon-volume", "1e9"],
         ["--pontoon-volume", "'pontoon.height'", "[4.355, 435.5] m^3"]),
    Case("--sea-level inf", [*ST, "--sea-level", "inf"], ["--sea-level", "not a finite"]),
    Case("--sea-level 100", [*ST, "--sea-level", "100"],
         ["--sea-level 100", "'ship.hinge_height'", "-93"]),
    Case("--map with inf", [*ST, "--map", "--hinge-heights", "4:inf:1"],
         ["--hinge-heights", "inf", "not a finite"]),
    Case("--map with a NaN", [*ST, "--map", "--pontoon-volumes", "nan,40"],
         ["--pontoon-volumes", "nan", "not a finite"]),
    Case("--map step 1e-9", [*ST, "--map", "--hinge-heights", "4:10:1e-9"],
         ["--hinge-heights", "6e+09 values", "at most 200"]),
    Case("--map repeated hinge height", [*ST, "--map", "--hinge-heights", "7,7,7"],
         ["--hinge-heights", "7.0 is given twice"]),
    Case("--map repeated station", [*ST, "--map", "--stations", "none,3,none"],
         ["--stations", "none is given twice"]),
    Case("--station without a module", [*ST, "--set", "module.present=false", "--station", "3"],
         ["--station", "'module.present'", "no module to place"]),
    Case("--map stations without a module", [*ST, "--set", "module.present=false", "--map",
                                             "--stations", "none,3"],
         ["--stations", "'module.present'", "no module to place"]),
    Case("--pontoon-volume too large for the pontoon's mass",
         [*ST, "--set", "pontoon.mass=600", "--set", "pontoon.inertia=[2000, 2000, 3000]",
          "--pontoon-volume", "435"],
         ["--pontoon-volume 435 m^3", "'pontoon.mass'", "600 kg in the 435 m^3",
          "[2, 8000] kg/m^3"]),
    Case("--map step 0", [*ST, "--map", "--hinge-heights", "4:10:0"], ["step > 0"]),
    Case("--map reversed", [*ST, "--map", "--hinge-heights", "10:4:1"], ["stop >= start"]),
    Case("--map 40000 points", [*ST, "--map", "--hinge-heights", "4:10:0.031",
                                "--pontoon-volumes", "30:70:0.21"], ["points", "5000"]),
    Case("--map height out of range", [*ST, "--map", "--hinge-heights", "30:60:10"],
         ["--hinge-heights", "'ship.hinge_height'", "50"]),
    Case("--stations word", [*ST, "--map", "--stations", "none,x"],
         ["--stations", "'x'", "not a number"]),
    Case("--workers 0", [*ST, "--map", "--workers", "0"], ["--workers 0", "1 to"]),
    Case("--workers 1000", [*ST, "--map", "--workers", "1000"], ["--workers 1000"]),
    Case("--workers x", [*ST, "--workers", "x"], ["--workers", "invalid int value"]),
    Case("--port 70000", ["play", "{d}/run", "--port", "70000"],
         ["port 70000", "1024..65535"], {"run/.keep": ""}),
    Case("--port -1", ["play", "{d}", "--port", "-1"], ["port -1"]),
    Case("unknown flag", run_args(str(SCENARIO1), "--bogus"), ["unrecognized", "--bogus"]),
    Case("missing scenario argument", ["run"], ["required", "scenario"]),
    Case("bad --meshcat-host", run_args(str(SCENARIO1), "--playback", "--meshcat-host",
                                        "999.1.1.1"), ["999.1.1.1", "cannot be resolved"]),
]

OUTPUTS = [  # --out and the run folder, all found before the simulation
    Case("--out names a file", ["run", str(SCENARIO1), "--out", "{d}/f", "--no-progress"],
         ["--out", "/f", "not a folder"], {"f": "mine\n"}),
    Case("--out under a file", ["run", str(SCENARIO1), "--out", "{d}/f/x", "--no-progress"],
         ["--out", "not a folder"], {"f": "mine\n"}),
    Case("--out ''", ["run", str(SCENARIO1), "--out", "", "--no-progress"],
         ["--out", "empty path"]),
    Case("--out .", ["run", str(SCENARIO1), "--out", ".", "--no-progress"],
         ["--out", "current folder"]),
    Case("--out a folder of mine", ["run", str(SCENARIO1), "--out", "{d}/mine", "--no-progress"],
         ["--out", "notes.txt", "not a run's outputs"], {"mine/notes.txt": "keep me\n"}),
    Case("--out in /proc", ["run", str(SCENARIO1), "--out", "/proc/drake-launch-test",
                            "--no-progress"], ["--out /proc/drake-launch-test", "cannot write"]),
    Case("stability --out a file", [*ST[:2], "--out", "{d}/f"], ["--out", "not a folder"],
         {"f": "mine\n"}),
    Case("model --out a file", ["model", str(SCENARIO1), "--out", "{d}/f"],
         ["--out", "not a folder"], {"f": "mine\n"}),
]

BUDGET = [  # a run that could not hold its outputs
    Case("1e5 Hz for an hour", run_args(str(SCENARIO1), "--set", "simulation.duration=3600",
                                        "--set", "simulation.sample_rate=1e5"),
         ["'simulation.sample_rate'", "output budget", "5e+07"]),
    Case("1e-7 s steps", run_args(str(SCENARIO1), "--set", "simulation.duration=100",
                                  "--set", "simulation.max_step=1e-6"),
         ["'simulation.max_step'", "recorded steps", "1e+06"]),
]

CLASSES = {"document": DOCUMENT, "non-finite": NON_FINITE, "bodies": BODIES,
           "strings": STRINGS,
           "overrides": OVERRIDES, "tables": TABLES, "meshes": MESHES, "flags": FLAGS,
           "outputs": OUTPUTS, "budget": BUDGET}
ALL = [pytest.param(c, id=f"{k}: {c.id}") for k, cases in CLASSES.items() for c in cases]


# --------------------------------------------------------------------------- helpers


def _materialise(case: Case, d: Path) -> list[str]:
    for name, content in case.files.items():
        p = d / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
    return [a.replace("{d}", str(d)) for a in case.args]


def _tree(d: Path) -> dict:
    return {str(p.relative_to(d)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in d.rglob("*")}


def check_one_line(stderr: str, expect) -> str:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, stderr
    line = lines[0]
    assert "Traceback" not in stderr
    assert line.startswith("drake-launch"), line
    for word in expect:
        assert word in line, f"{word!r} not in: {line}"
    return line


def main_in_process(args, capsys):
    try:
        code = cli.main(args)
    except SystemExit as exc:  # argparse
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("case", ALL)
def test_bad_input_is_one_line_and_writes_nothing(case, tmp_path, capsys, monkeypatch):
    d = tmp_path / "t"
    d.mkdir()
    monkeypatch.chdir(d)
    args = _materialise(case, d)
    before = _tree(d)
    code, out, err = main_in_process(args, capsys)
    assert code == case.code, err
    check_one_line(err, case.expect)
    assert _tree(d) == before  # nothing written, no temporary folder left


def _subprocess(args, cwd, timeout=120, env=None):
    return subprocess.run([*CLI, *args], capture_output=True, text=True, cwd=cwd,
                          timeout=timeout, env=env)


REPRESENTATIVES = ["document: alias bomb", "non-finite: inf in a centre of mass",
                   "strings: name ../../x", "tables: NaN elevation",
                   "flags: --map step 1e-9", "flags: unknown flag",
                   "outputs: --out names a file"]


@pytest.mark.slow
@pytest.mark.parametrize("case", [p for p in ALL if p.id in REPRESENTATIVES])
def test_representatives_in_a_subprocess(case, tmp_path):
    """The interpreter's own exit status and stderr: no traceback, one line, nothing
    written (a few classes; ~3 s each, pydrake's import)."""
    d = tmp_path / "t"
    d.mkdir()
    args = _materialise(case, d)
    before = _tree(d)
    p = _subprocess(args, d)
    assert p.returncode == case.code, p.stderr
    check_one_line(p.stderr, case.expect)
    assert _tree(d) == before


def test_out_is_checked_before_a_long_simulation(tmp_path, capsys):
    # A 1-hour simulation (minutes of wall time) never starts: the bad path is found first.
    (tmp_path / "f").write_text("mine\n")
    t0 = time.perf_counter()
    code, _, err = main_in_process(["run", str(SCENARIO1), "--set", "simulation.duration=3600",
                                    "--out", str(tmp_path / "f" / "x"), "--no-progress"],
                                   capsys)
    assert code == 2 and time.perf_counter() - t0 < 20.0
    check_one_line(err, ["--out", "not a folder"])


@pytest.mark.slow
def test_play_with_a_bad_host_fails_within_seconds(tmp_path):
    # The default port made Drake's Meshcat try 1000 ports on the bad host: a silent hang.
    run = tmp_path / "run"
    p = _subprocess(["run", str(SCENARIO1), "--set", "simulation.duration=0.2", "--out", run,
                     "--no-progress", "--no-figures"], tmp_path)
    assert p.returncode == 0, p.stderr
    for host in ("999.1.1.1", "10.255.255.254", "no-such-host.invalid"):
        # A hang fails by the subprocess's timeout (~3 s of imports, the check itself
        # < HOST_LOOKUP_TIMEOUT; the time is measured in benchmarks, not asserted here).
        p = _subprocess(["play", run, "--host", host], tmp_path, timeout=60)
        assert p.returncode == 2, p.stderr
        check_one_line(p.stderr, [host, "Meshcat host"])


def test_a_large_mesh_is_used_with_a_one_line_warning_of_its_cost(tmp_path, capsys):
    # 20,480 faces: between the warning and the refusal; `show` loads and checks it.
    (tmp_path / "hull.stl").write_bytes(_mesh_bytes(_ellipsoid(MODULE, 5)))
    (tmp_path / "s.yaml").write_text("module:\n  hull_mesh: hull.stl\n")
    code, out, err = main_in_process(["show", str(tmp_path / "s.yaml")], capsys)
    assert code == 0, err
    line = check_one_line(err, ["warning", "20480 faces", "us per face", "x its run time"])
    assert line.startswith("drake-launch: warning:")
    assert "hull_mesh:" in out


def test_a_mesh_of_the_stated_size_within_the_tolerance_is_accepted(tmp_path):
    from drake_launch.diagram.inputs import check_inputs
    from drake_launch.scenario.load import load_scenario

    (tmp_path / "hull.stl").write_bytes(_mesh_bytes(_ellipsoid(np.array(MODULE) * 1.08, 3)))
    (tmp_path / "s.yaml").write_text("module:\n  hull_mesh: hull.stl\n")
    s = load_scenario(tmp_path / "s.yaml")
    check_inputs(s)  # 8 % larger than stated: inside the 10 % tolerance
    assert s.module.hull_mesh.endswith("hull.stl")


@pytest.mark.slow
def test_umask_is_followed(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    script = ("import os, sys; os.umask(0o027); from drake_launch.cli import main; "
              "sys.exit(main(sys.argv[1:]))")
    out = tmp_path / "o"
    p = subprocess.run([sys.executable, "-c", script, "run", str(SCENARIO1), "--set",
                        "simulation.duration=0.2", "--out", str(out), "--no-progress",
                        "--no-figures"], capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert (out.stat().st_mode & 0o777) == 0o750
    modes = {f.name: f.stat().st_mode & 0o777 for f in out.iterdir()}
    assert set(modes.values()) == {0o640}, modes  # not mkstemp's 0600


def test_classes_cover_the_issue():
    # The issue's classes, each with several inputs (the table above is the record).
    assert all(len(v) >= 2 for v in CLASSES.values())
    assert len(ALL) >= 100


def _recorded_run(d: Path) -> Path:
    from drake_launch.output.write import write_outputs
    from tests.viz.conftest import synthetic_result

    write_outputs(synthetic_result(duration=0.5), d / "run", figures=False)
    return d / "run"


def _edit_npz(path: Path, **changes):
    with np.load(path) as data:
        arrays = {k: np.array(data[k]) for k in data.files}
    for name, fn in changes.items():
        arrays[name] = fn(arrays[name])
    np.savez_compressed(path, **arrays)


def _nan_at(k):
    def f(X):
        X = X.copy()
        X[k, 0, 3] = np.nan
        return X
    return f


def _sheared(X):
    X = X.copy()
    X[3, 0, 1] += 0.5
    return X


@pytest.mark.parametrize("edit,expect", [
    (lambda r: _edit_npz(r / "trajectory.npz", X_W_module=_nan_at(7)),
     ["trajectory.npz", "'X_W_module'", "non-finite", "sample 7"]),
    (lambda r: _edit_npz(r / "trajectory.npz", X_W_ramp=_sheared),
     ["'X_W_ramp'", "sample 3", "rigid transform"]),
    (lambda r: _edit_npz(r / "trajectory.npz", time=lambda t: t[::-1].copy()),
     ["'time'", "decreases"]),
    (lambda r: _edit_npz(r / "trajectory.npz", module_x=lambda v: v.astype(str)),
     ["'module_x'", "not numbers"]),
    (lambda r: _edit_npz(r / "trajectory.npz", format_version=lambda v: np.array([1, 2])),
     ["format version"]),
    (lambda r: (r / "trajectory.npz").write_bytes(b"PK\x03\x04 broken"),
     ["trajectory.npz", "unreadable"]),
    (lambda r: (r / "summary.json").write_text("{not json"), ["summary.json", "unreadable"]),
    (lambda r: (r / "summary.json").write_text("[1, 2]"), ["summary.json", "JSON object"]),
    (lambda r: (r / "scenario_resolved.yaml").write_text("- a\n"),
     ["scenario_resolved.yaml", "mapping"]),
], ids=["NaN pose", "sheared rotation", "time backwards", "text array", "version array",
        "broken zip", "broken summary", "summary not an object", "scenario a list"])
def test_play_refuses_a_damaged_recorded_run(tmp_path, capsys, edit, expect):
    run = _recorded_run(tmp_path)
    edit(run)
    before = _tree(tmp_path)
    code, out, err = main_in_process(["play", str(run), "--port", "0"], capsys)
    assert code == 2, err
    check_one_line(err, expect)
    assert _tree(tmp_path) == before
