"""No kernel is compiled or loaded inside the timed simulation (the compilation
is its own announced step, excluded from the simulated/wall ratio).

Checked in a fresh interpreter, where no other test has loaded a kernel: every numba
dispatcher of the package is counted after the build and `warm_up`, and again when the
simulation has ended (at the start of `build_result`); a kernel whose first call comes
later in the run (after the waves' start-up ramp, the release, the water entry) would
add a signature in between. The kernels come from the on-disk cache the other tests
filled, so this costs seconds, not a compilation.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import REPO

SCRIPT = r"""
import json, sys
from numba.core.registry import CPUDispatcher
from drake_launch.diagram.launch_diagram import make_launch_diagram
from drake_launch.scenario.load import load_scenario
import drake_launch.sim.run as R

def signatures():
    out = {}
    for name, mod in list(sys.modules.items()):
        if name.startswith("drake_launch"):
            for k, v in list(vars(mod).items()):
                if isinstance(v, CPUDispatcher):
                    out[f"{name}.{k}"] = len(v.overloads)
    return out

ld = make_launch_diagram(load_scenario(sys.argv[1], sys.argv[2:]))
R.warm_up(ld)
before = signatures()
after = {}
build_result = R.build_result
def spy(*args, **kwargs):
    after.update(signatures())
    return build_result(*args, **kwargs)
R.build_result = spy
R.run_launch(launch=ld)
new = sorted(k for k, n in after.items() if n > before.get(k, 0))
print(json.dumps({"kernels": len(before), "new": new}))
"""


@pytest.mark.parametrize("overrides", [
    # sailing RAO ship, waves and wind, BEM hulls (diffraction, radiation), the hook
    ["simulation.duration=0.3"],
    # the same, released at once: the slide, leaving the ramp and the water entry
    ["initial.module.release_time=0.05", "simulation.duration=4.0"],
])
@pytest.mark.slow
def test_no_kernel_is_compiled_inside_the_simulation(overrides):
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(REPO / "scenarios" / "rough_head_seas_hs3.yaml"),
         *overrides], cwd=REPO, capture_output=True, text=True, timeout=600, check=True)
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["kernels"] > 10  # the package's kernels were seen at all
    assert got["new"] == []
