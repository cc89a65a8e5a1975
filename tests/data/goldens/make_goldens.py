"""Write the golden outputs that `tests/diagram/test_goldens.py` compares against.

    python tests/data/goldens/make_goldens.py

For each shipped launch scenario: every timeseries column (``<name>.npz``) and every
numeric summary entry (``<name>.json``, flattened to dotted keys; wall-clock entries left
out); and two ramp-stability points (the paper's and the BEM model's). Run it only to
accept a deliberate change of the numbers, and say so in the commit.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SCENARIOS = HERE.parents[2] / "scenarios"
LAUNCHES = ("scenario1_still_water", "scenario1_bem", "rough_head_seas_hs3",
            "rough_following_seas_hs2", "rough_quartering_seas_hs4")
STABILITY = ("scenario1_still_water", "scenario1_bem")
#: Summary entries that measure the machine, not the launch.
CLOCK = ("wall_time_s", "startup_time_s", "simulated_to_wall_time_ratio")


def flatten(d, prefix="") -> dict:
    """Dotted key → number (or None, bool, text) of a nested summary."""
    out = {}
    if isinstance(d, dict):
        for k, v in d.items():
            if k.startswith("_") or k in CLOCK:
                continue
            out.update(flatten(v, f"{prefix}{k}."))
    elif isinstance(d, (list, tuple)):
        for i, v in enumerate(d):
            out.update(flatten(v, f"{prefix}{i}."))
    else:
        if isinstance(d, (np.floating, np.integer)):
            d = d.item()
        if isinstance(d, complex):
            return {prefix + "re": d.real, prefix + "im": d.imag}
        out[prefix[:-1]] = d
    return out


def launch(name: str):
    from drake_launch.scenario.load import load_scenario
    from drake_launch.sim.run import run_launch

    r = run_launch(load_scenario(SCENARIOS / f"{name}.yaml"))
    cols = {k: np.asarray(v, float) for k, v in r.columns.items()}
    return cols, flatten(r.summary)


def stability(name: str) -> dict:
    from drake_launch.scenario.load import load_scenario
    from drake_launch.stability.study import ramp_stability

    return flatten(ramp_stability(load_scenario(SCENARIOS / f"{name}.yaml")))


def main(names=None) -> int:
    for name in LAUNCHES:
        if names and name not in names:
            continue
        cols, summary = launch(name)
        np.savez_compressed(HERE / f"{name}.npz", **cols)
        (HERE / f"{name}.json").write_text(json.dumps(summary, indent=0, sort_keys=True))
        print("wrote", name, len(cols), "columns", len(summary), "summary entries")
    for name in STABILITY:
        if names and f"stability_{name}" not in names:
            continue
        (HERE / f"stability_{name}.json").write_text(
            json.dumps(stability(name), indent=0, sort_keys=True))
        print("wrote stability", name)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
