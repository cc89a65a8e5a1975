"""The numbers of the shipped scenarios against goldens stored before a refactoring.

`tests/data/goldens/make_goldens.py` wrote them (every timeseries column, every summary
entry, two ramp-stability points). A change of the force pipeline's structure must leave
them where they were: each column within 1e-9 of its own largest magnitude, each summary
number within 1e-9 relative (a floor of 1e-9 absolute for entries that are zero). An
adaptive integrator amplifies any change in the last bits of a derivative into a change of
its step sequence, so agreement at that level means the derivatives are the same numbers.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

GOLDENS = Path(__file__).resolve().parents[1] / "data" / "goldens"
sys.path.insert(0, str(GOLDENS))

from make_goldens import LAUNCHES, STABILITY, launch, stability  # noqa: E402

RTOL = 1e-9


def _compare_summary(got: dict, want: dict, what: str):
    assert sorted(got) == sorted(want), f"{what}: summary keys differ: " \
        f"{sorted(set(got) ^ set(want))}"
    bad = []
    for k, w in want.items():
        g = got[k]
        if isinstance(w, bool) or w is None or isinstance(w, str):
            if g != w:
                bad.append((k, g, w))
        elif isinstance(w, (int, float)):
            if not (isinstance(g, (int, float)) and
                    (g == w or (math.isfinite(w) and abs(g - w) <= RTOL * abs(w) + 1e-9))):
                bad.append((k, g, w))
        else:
            raise AssertionError(f"{what}: unexpected golden type at {k}: {w!r}")
    assert not bad, f"{what}: {len(bad)} summary entries moved, e.g. {bad[:5]}"


@pytest.mark.slow
@pytest.mark.parametrize("name", LAUNCHES)
def test_launch_matches_golden(name):
    cols, summary = launch(name)
    want = np.load(GOLDENS / f"{name}.npz")
    assert sorted(cols) == sorted(want.files), f"columns differ: " \
        f"{sorted(set(cols) ^ set(want.files))}"
    for c in want.files:
        w, g = want[c], cols[c]
        assert g.shape == w.shape, c
        scale = float(np.max(np.abs(w))) if w.size else 0.0
        np.testing.assert_allclose(g, w, rtol=0.0, atol=RTOL * max(scale, 1e-12),
                                   err_msg=f"{name}: column {c}")
    _compare_summary(summary, json.loads((GOLDENS / f"{name}.json").read_text()), name)


@pytest.mark.slow
@pytest.mark.parametrize("name", STABILITY)
def test_stability_matches_golden(name):
    want = json.loads((GOLDENS / f"stability_{name}.json").read_text())
    got = json.loads(json.dumps(stability(name)))  # the same types as the stored file
    # The central-difference linearisation's error estimate and the modes carry the
    # rounding of differences of nearly equal derivatives: compared at 1e-6 relative.
    loose = {k: v for k, v in want.items() if k.startswith(("eigenvalues", "modes",
                                                             "linearisation", "pitch_"))}
    _compare_summary({k: v for k, v in got.items() if k not in loose},
                     {k: v for k, v in want.items() if k not in loose}, name)
    for k, w in loose.items():
        g = got[k]
        if isinstance(w, float):
            assert abs(g - w) <= 1e-6 * abs(w) + 1e-9, (k, g, w)
        else:
            assert g == w, (k, g, w)
