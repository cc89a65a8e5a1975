"""The Python API never takes the interpreter down. Bad arguments to
`run_launch`, `load_scenario`, `scenario_from_data`, `ramp_stability`, `stability_map`,
`make_meshcat` and `write_outputs` raise a DrakeLaunchError (ScenarioError for scenario
values) or ValueError with one line, before anything reaches Drake (a Drake assertion
aborts the process: a notebook kernel dies and the caller's ``except`` never runs).

The calls run in one child interpreter, so that a regression (an abort) fails this test
instead of ending the test run; the child reports each call's outcome as JSON.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import REPO, SCENARIO1

CHILD = r'''
import json, math, sys, tempfile
import numpy as np
from pathlib import Path
from drake_launch import load_scenario, run_launch
from drake_launch.errors import DrakeLaunchError
from drake_launch.scenario.load import scenario_from_data
from drake_launch.scenario.schema import Scenario

S1 = sys.argv[1]
s = load_scenario(S1)

def changed(path, value):
    t = load_scenario(S1)
    node = t
    *parts, last = path.split(".")
    for p in parts:
        node = getattr(node, p)
    setattr(node, last, value)
    return t

def stability(**kw):
    from drake_launch.stability.study import ramp_stability
    return ramp_stability(s, **kw)

def smap(*args, **kw):
    from drake_launch.stability.maps import stability_map
    return stability_map(s, *args, **kw)

def meshcat(**kw):
    from drake_launch.viz.playback import make_meshcat
    return make_meshcat(**kw)

def write(out):
    from drake_launch.output.write import write_outputs
    from tests.viz.conftest import synthetic_result
    return write_outputs(synthetic_result(duration=0.2), out, figures=False)

tmp = Path(tempfile.mkdtemp())
(tmp / "file").write_text("mine")
CALLS = {
    "run_launch duration nan": lambda: run_launch(s, duration=float("nan")),
    "run_launch duration -1": lambda: run_launch(s, duration=-1.0),
    "run_launch duration 0": lambda: run_launch(s, duration=0),
    "run_launch duration inf": lambda: run_launch(s, duration=math.inf),
    "run_launch duration '3'": lambda: run_launch(s, duration="3"),
    "run_launch duration True": lambda: run_launch(s, duration=True),
    "run_launch duration [1]": lambda: run_launch(s, duration=[1.0]),
    "run_launch duration 1e9": lambda: run_launch(s, duration=1e9),
    "run_launch no scenario": lambda: run_launch(),
    "run_launch a dict": lambda: run_launch({"name": "x"}),
    "run_launch launch='x'": lambda: run_launch(launch="x"),
    "run_launch max_step nan": lambda: run_launch(changed("simulation.max_step", math.nan)),
    "run_launch max_step -1": lambda: run_launch(changed("simulation.max_step", -1.0)),
    "run_launch accuracy 0": lambda: run_launch(changed("simulation.accuracy", 0.0)),
    "run_launch integrator rk4": lambda: run_launch(changed("simulation.integrator", "rk4")),
    "run_launch inertia inf": lambda: run_launch(changed("module.inertia", [math.inf, 1, 1])),
    "run_launch com nan": lambda: run_launch(changed("module.center_of_mass", [math.nan, 0, 1])),
    "run_launch mass '1'": lambda: run_launch(changed("module.mass", "1")),
    "run_launch section None": lambda: run_launch(changed("simulation", None)),
    "run_launch sample_rate 1e5": lambda: run_launch(changed("simulation.sample_rate", 1e5),
                                                     duration=3600.0),
    "load_scenario None": lambda: load_scenario(None),
    "load_scenario 123": lambda: load_scenario(123),
    "load_scenario bytes": lambda: load_scenario(b"x.yaml"),
    "load_scenario ''": lambda: load_scenario(""),
    "load_scenario overrides str": lambda: load_scenario(S1, "seed=1"),
    "load_scenario overrides [1]": lambda: load_scenario(S1, [1]),
    "load_scenario overrides None item": lambda: load_scenario(S1, [None]),
    "scenario_from_data list": lambda: scenario_from_data([1, 2]),
    "scenario_from_data str": lambda: scenario_from_data("name: x"),
    "scenario_from_data Scenario": lambda: scenario_from_data(Scenario()),
    "scenario_from_data int key": lambda: scenario_from_data({1: 2}),
    "scenario_from_data section list": lambda: scenario_from_data({"module": [1]}),
    "scenario_from_data object": lambda: scenario_from_data({"module": {"mass": object()}}),
    "scenario_from_data np.nan": lambda: scenario_from_data({"module": {"mass": np.nan}}),
    "ramp_stability station nan": lambda: stability(station=math.nan),
    "ramp_stability hinge 1e9": lambda: stability(hinge_height=1e9),
    "ramp_stability volume -1": lambda: stability(pontoon_volume=-1.0),
    "ramp_stability sea_level inf": lambda: stability(sea_level=math.inf),
    "stability_map hinge 1e9": lambda: smap([1e9], [None], [50.0]),
    "stability_map no points": lambda: smap([], [None], [50.0]),
    "stability_map workers 0": lambda: smap([7.0], [None], [50.0], workers=0),
    "parse_range 4:inf:1": lambda: __import__("drake_launch.stability.maps",
                                              fromlist=["x"]).parse_range("4:inf:1"),
    "parse_range 4:10:1e-9": lambda: __import__("drake_launch.stability.maps",
                                                fromlist=["x"]).parse_range("4:10:1e-9"),
    "make_meshcat port 'x'": lambda: meshcat(port="x"),
    "make_meshcat host 999.1.1.1": lambda: meshcat(host="999.1.1.1"),
    "make_meshcat host None": lambda: meshcat(host=None, port=0),
    "write_outputs ''": lambda: write(""),
    "write_outputs a file": lambda: write(tmp / "file"),
    "write_outputs under a file": lambda: write(tmp / "file" / "x"),
}
out = {}
for name, call in CALLS.items():
    try:
        call()
        out[name] = ["returned", ""]
    except (DrakeLaunchError, ValueError) as exc:
        out[name] = [type(exc).__name__, str(exc)]
    except Exception as exc:
        out[name] = ["OTHER " + type(exc).__name__, str(exc)]
print(json.dumps(out))
'''

EXPECT = {  # call → words its one-line message names
    "run_launch duration nan": ["duration", "'simulation.duration'", "nan", "(0, 36000] s"],
    "run_launch duration -1": ["duration", "-1", "(0, 36000] s"],
    "run_launch duration 0": ["duration", "(0, 36000] s"],
    "run_launch duration inf": ["duration", "inf"],
    "run_launch duration '3'": ["duration", "expected a number"],
    "run_launch duration True": ["duration", "expected a number"],
    "run_launch duration [1]": ["duration", "expected a number"],
    "run_launch duration 1e9": ["duration", "1e+09"],
    "run_launch no scenario": ["scenario", "launch="],
    "run_launch a dict": ["expected a drake_launch Scenario"],
    "run_launch launch='x'": ["launch", "LaunchDiagram"],
    "run_launch max_step nan": ["'simulation.max_step'", "nan"],
    "run_launch max_step -1": ["'simulation.max_step'", "(1e-07, 10] s"],
    "run_launch accuracy 0": ["'simulation.accuracy'"],
    "run_launch integrator rk4": ["'simulation.integrator'", "runge_kutta3"],
    "run_launch inertia inf": ["'module.inertia[0]'", "not a finite"],
    "run_launch com nan": ["'module.center_of_mass[0]'", "nan"],
    "run_launch mass '1'": ["'module.mass'"],
    "run_launch section None": ["'simulation'"],
    "run_launch sample_rate 1e5": ["output budget"],
    "load_scenario None": ["path", "expected a file path"],
    "load_scenario 123": ["path", "123"],
    "load_scenario bytes": ["path"],
    "load_scenario ''": ["not a usable file path"],
    "load_scenario overrides str": ["overrides", "list"],
    "load_scenario overrides [1]": ["override must be a string"],
    "load_scenario overrides None item": ["override must be a string"],
    "scenario_from_data list": ["<top level>", "a list"],
    "scenario_from_data str": ["<top level>", "the text"],
    "scenario_from_data Scenario": ["<top level>", "Scenario"],
    "scenario_from_data int key": ["key '1'", "unknown key"],
    "scenario_from_data section list": ["'module'", "mapping"],
    "scenario_from_data object": ["'module.mass'", "expected a number"],
    "scenario_from_data np.nan": ["'module.mass'", "nan"],
    "ramp_stability station nan": ["station", "nan"],
    "ramp_stability hinge 1e9": ["hinge_height", "'ship.hinge_height'", "[-5, 40] m"],
    "ramp_stability volume -1": ["pontoon_volume", "-1"],
    "ramp_stability sea_level inf": ["sea_level", "inf"],
    "stability_map hinge 1e9": ["hinge heights", "'ship.hinge_height'"],
    "stability_map no points": ["0 points"],
    "stability_map workers 0": ["workers", "1..64"],
    "parse_range 4:inf:1": ["not a finite number"],
    "parse_range 4:10:1e-9": ["at most 200"],
    "make_meshcat port 'x'": ["port 'x'"],
    "make_meshcat host 999.1.1.1": ["999.1.1.1", "cannot be resolved"],
    "make_meshcat host None": ["host None"],
    "write_outputs ''": ["out_dir", "empty path"],
    "write_outputs a file": ["out_dir", "not a folder"],
    "write_outputs under a file": ["out_dir", "not a folder"],
}


@pytest.fixture(scope="module")
def outcomes():
    p = subprocess.run([sys.executable, "-c", CHILD, str(SCENARIO1)], capture_output=True,
                       text=True, cwd=REPO, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]  # an abort (Drake assertion) ends here
    return json.loads(p.stdout.strip().splitlines()[-1])


@pytest.mark.slow
@pytest.mark.parametrize("name", list(EXPECT))
def test_bad_argument_raises_one_line(outcomes, name):
    kind, message = outcomes[name]
    assert kind in ("ScenarioError", "PlaybackError", "OutputError", "ValueError"), \
        (kind, message)
    assert "\n" not in message
    for word in EXPECT[name]:
        assert word in message, f"{word!r} not in: {message}"
