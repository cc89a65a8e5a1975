"""trajectory.npz and a recorded run read back for playback: what `write_outputs` saves
comes back unchanged (poses, columns, the hulls and the sea rebuilt from the scenario),
it plays the same animation as the run itself, and a folder that is not a recorded run
is refused with a message naming the file."""

from __future__ import annotations

import numpy as np
import pytest

from drake_launch.output.write import TRAJECTORY_COLUMNS, write_outputs
from drake_launch.viz.playback import PlaybackError, playback_html
from drake_launch.viz.recorded import load_recorded_run, load_trajectory
from tests.viz.conftest import animation, decode_static_html, synthetic_result

WAVES = ("effects.waves=true", "waves.regular.height=1.5", "waves.regular.period=7.0",
         "waves.ramp_time=1.0")


@pytest.fixture
def run_dir(tmp_path):
    result = synthetic_result(overrides=WAVES)
    out = tmp_path / "run"
    written = write_outputs(result, out, figures=False)
    assert "trajectory.npz" in written
    return result, out


def test_trajectory_round_trips_through_the_run_folder(run_dir):
    result, out = run_dir
    assert not [p.name for p in out.iterdir() if p.name.startswith(".")]  # atomic writes
    loaded = load_recorded_run(out)
    assert set(loaded.poses) == set(result.poses)
    for name, X in result.poses.items():
        np.testing.assert_array_equal(loaded.poses[name], X)
    for name in ("time", *TRAJECTORY_COLUMNS):
        np.testing.assert_array_equal(loaded.columns[name], result.columns[name])
    for attr in ("module_hull", "pontoon_hull", "ramp_structure", "ship_hull"):
        np.testing.assert_array_equal(getattr(loaded.layout, attr).vertices_B,
                                      getattr(result.layout, attr).vertices_B)
    assert not loaded.wave_field.is_still
    p = np.array([[0.0, 0.0, 0.0], [13.0, -4.0, 0.0]])
    for t in (0.5, 2.0):
        np.testing.assert_array_equal(loaded.wave_field.elevation(p, t),
                                      result.wave_field.elevation(p, t))
    assert loaded.scenario.name == result.scenario.name


def test_a_recorded_run_plays_the_same_animation_as_the_run(run_dir):
    result, out = run_dir
    a, _ = animation(decode_static_html(playback_html(result, show_forces=True)))
    b, _ = animation(decode_static_html(playback_html(load_recorded_run(out),
                                                      show_forces=True)))
    assert a == b


def test_not_a_run_folder_is_refused_with_the_file_named(tmp_path):
    with pytest.raises(PlaybackError, match="no such run folder"):
        load_recorded_run(tmp_path / "absent")
    (tmp_path / "afile").write_text("x")
    with pytest.raises(PlaybackError, match="afile: is a file, not a run folder"):
        load_recorded_run(tmp_path / "afile")
    with pytest.raises(PlaybackError, match="trajectory.npz: not found"):
        load_recorded_run(tmp_path)


def test_corrupt_or_foreign_trajectory_is_refused(run_dir, tmp_path):
    _, out = run_dir
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(PlaybackError, match="unreadable"):
        load_trajectory(bad)
    np.savez(bad, time=np.arange(3.0))
    with pytest.raises(PlaybackError, match="format version"):
        load_trajectory(bad)
    np.savez(bad, format_version=1, time=np.arange(3.0), X_W_module=np.zeros((2, 4, 4)))
    with pytest.raises(PlaybackError, match="X_W_module"):
        load_trajectory(bad)
    (out / "scenario_resolved.yaml").unlink()
    with pytest.raises(PlaybackError, match="scenario_resolved.yaml: not found"):
        load_recorded_run(out)
