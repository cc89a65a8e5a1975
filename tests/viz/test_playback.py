"""The Meshcat recording of a launch, checked in the static page it exports: every hull
drawn in its colour and animated with the run's poses (against the analytic motion of a
synthetic launch), the water flat in still water and following ζ(x, y, t) in waves with
one surface shown at a time, force arrows along the forces at the stated scale, the page
self-contained and set to play, and Meshcat on localhost unless asked otherwise."""

from __future__ import annotations

import html.parser
import math
import re
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RotationMatrix

from drake_launch.viz import playback
from drake_launch.viz.playback import (
    ARROW_HEAD_LENGTH,
    ARROW_M_PER_WEIGHT,
    ARROW_MAX_LENGTH,
    COLOURS,
    PlaybackError,
    make_meshcat,
    playback_html,
    sample_poses,
)
from drake_launch.waves.field import WaveField
from tests.viz.conftest import (
    animation,
    colour_rgb,
    decode_static_html,
    key_at,
    material,
    mesh_vertices,
    module_pose,
    scene_objects,
    scene_properties,
    synthetic_forces,
    synthetic_result,
)

FPS = 20.0


@pytest.fixture(scope="module")
def still():
    result = synthetic_result()
    return result, decode_static_html(playback_html(result, frames_per_second=FPS))


def _same_rotation(q_xyzw, R: np.ndarray, tol: float) -> bool:
    q = RotationMatrix(R).ToQuaternion()
    expect = np.array([q.x(), q.y(), q.z(), q.w()])
    q_xyzw = np.asarray(q_xyzw)
    return min(np.abs(q_xyzw - expect).max(), np.abs(q_xyzw + expect).max()) < tol


def test_every_hull_is_drawn_in_its_body_frame_and_colour(still):
    result, cmds = still
    objects = scene_objects(cmds)
    for name, attr in playback.BODY_HULLS.items():
        obj = objects[f"/drake_launch/{name}"]
        hull = getattr(result.layout, attr)
        np.testing.assert_allclose(mesh_vertices(obj), hull.vertices_B, atol=1e-5)
        np.testing.assert_allclose(colour_rgb(obj), [COLOURS[name].r(), COLOURS[name].g(),
                                                     COLOURS[name].b()], atol=1.5 / 255)
    # The module is orange: red high, green about half, no blue.
    r, g, b = colour_rgb(objects["/drake_launch/module"])
    assert r > 0.9 and 0.3 < g < 0.7 and b < 0.1


def test_bodies_follow_the_run_at_every_frame(still):
    result, cmds = still
    tracks, _ = animation(cmds)
    X_WR0 = result.poses["ramp"][0]
    T = float(result.time[-1])
    n_frames = int(math.floor(T * FPS + 1e-9)) + 1
    module = tracks["/drake_launch/module"]
    assert module["fps"] == FPS
    assert [k["time"] for k in module[".position"]] == list(range(n_frames))
    for k in range(n_frames):
        X = module_pose(k / FPS, X_WR0)  # the analytic motion the samples came from
        # Linear interpolation of s = a t²/2 between 50 Hz samples: error ≤ a dt²/8.
        np.testing.assert_allclose(module[".position"][k]["value"], X[:3, 3], atol=1e-4)
        assert _same_rotation(module[".quaternion"][k]["value"], X[:3, :3], 1e-9)
    for name in ("ship", "ramp", "pontoon"):
        X = result.poses[name][0]
        for key in (tracks[f"/drake_launch/{name}"][".position"][0],
                    tracks[f"/drake_launch/{name}"][".position"][-1]):
            np.testing.assert_allclose(key["value"], X[:3, 3], atol=1e-12)


def test_sample_poses_interpolates_between_samples_and_holds_the_ends():
    t = np.array([0.0, 1.0])
    X = np.tile(np.eye(4), (2, 1, 1))
    X[1, :3, :3] = RotationMatrix.MakeZRotation(1.0).matrix()
    X[1, :3, 3] = [2.0, 0.0, -4.0]
    out = sample_poses(t, X, np.array([-1.0, 0.25, 2.0]))
    np.testing.assert_allclose(out[0], X[0], atol=1e-12)
    np.testing.assert_allclose(out[1, :3, 3], [0.5, 0.0, -1.0], atol=1e-12)
    np.testing.assert_allclose(out[1, :3, :3], RotationMatrix.MakeZRotation(0.25).matrix(),
                               atol=1e-12)
    np.testing.assert_allclose(out[2], X[1], atol=1e-12)


def test_still_water_is_one_translucent_flat_plane_around_the_launch(still):
    result, cmds = still
    objects = scene_objects(cmds)
    water = [p for p in objects if p.startswith("/drake_launch/water")]
    assert water == ["/drake_launch/water"]
    V = mesh_vertices(objects["/drake_launch/water"])
    assert np.all(V[:, 2] == 0.0)
    m = material(objects["/drake_launch/water"])
    assert m["transparent"] and 0.0 < m["opacity"] < 1.0
    # It covers the module's whole path and the ship's stern.
    x_m = result.poses["module"][:, 0, 3]
    assert V[:, 0].min() < min(-10.0, x_m.min()) and V[:, 0].max() > x_m.max() + 12.3


def test_wave_surfaces_follow_the_elevation_one_at_a_time():
    a, period = 1.0, 6.0
    omega = 2 * math.pi / period
    field = WaveField(amplitude=[a], omega=[omega], phase=[0.3], direction=[0.0])
    result = synthetic_result(duration=3.0, wave_field=field)
    cmds = decode_static_html(playback_html(result, frames_per_second=FPS,
                                            water_frames_per_second=5.0))
    objects = scene_objects(cmds)
    tracks, _ = animation(cmds)
    props = scene_properties(cmds)
    paths = sorted(p for p in objects if p.startswith("/drake_launch/water/"))
    assert len(paths) == 16  # 3 s at 5 surfaces per second, both ends included
    n_frames = int(3.0 * FPS) + 1
    k = omega**2 / 9.81  # deep water
    shown_at = {}
    for i, path in enumerate(paths):
        vis = tracks[path][".visible"]
        starts = [f for f in range(n_frames) if key_at(vis, f)]
        assert starts == list(range(starts[0], starts[-1] + 1))  # one interval
        shown_at[path] = starts
        assert starts[0] == round(i / 5.0 * FPS)
        V = mesh_vertices(objects[path])
        t = starts[0] / FPS
        zeta = a * np.cos(k * V[:, 0] - omega * t + 0.3)  # eq. 22, independent of the code
        np.testing.assert_allclose(V[:, 2], zeta, atol=1e-5)
        assert props[(path, "visible")] is (i == 0)  # the page before playing
    for f in range(n_frames):
        assert sum(f in s for s in shown_at.values()) == 1, f"frame {f}"
    # The surface changes shape: two surfaces half a period apart differ by ~2a.
    z0 = mesh_vertices(objects[paths[0]])[:, 2]
    z_half = mesh_vertices(objects[paths[15]])[:, 2]
    assert np.abs(z0 - z_half).max() > a


def test_wave_surfaces_are_capped_for_long_runs():
    field = WaveField(amplitude=[0.5], omega=[1.0], phase=[0.0], direction=[0.5])
    result = synthetic_result(duration=40.0, rate=10.0, wave_field=field)
    html = playback_html(result, frames_per_second=10.0, max_water_surfaces=30)
    objects = scene_objects(decode_static_html(html))
    assert len([p for p in objects if p.startswith("/drake_launch/water/")]) <= 30
    assert len(html) < 4e6


def test_force_arrows_point_along_the_forces_at_the_stated_scale():
    result = synthetic_result()
    cmds = decode_static_html(playback_html(result, frames_per_second=FPS, show_forces=True))
    tracks, _ = animation(cmds)
    objects = scene_objects(cmds)
    s = result.scenario
    m_per_N = ARROW_M_PER_WEIGHT / (s.module.mass * s.environment.gravity)
    f = synthetic_forces(np.asarray(result.time))
    expect = {
        "contact": np.stack(f["contact_force"], 1),
        "hydrodynamic": sum(np.stack(f[k], 1) for k in (
            "module_hydrostatic_force", "module_drag_force", "module_slamming_force")),
    }
    c = result.columns
    for name, F in expect.items():
        root = f"/drake_launch/forces/{name}"
        assert f"{root}/shaft/body" in objects and f"{root}/head/cone" in objects
        np.testing.assert_allclose(colour_rgb(objects[f"{root}/shaft/body"]),
                                   [COLOURS[name].r(), COLOURS[name].g(), COLOURS[name].b()],
                                   atol=1.5 / 255)
        # Frames 0, 0.5 s, 2 s (the 50 Hz samples coincide); no hydrodynamic force at 0.
        for k in (0, 10, 40) if name == "contact" else (10, 40):
            i = int(round(k / FPS * 50))
            length = min(np.linalg.norm(F[i]) * m_per_N, ARROW_MAX_LENGTH)
            np.testing.assert_allclose(tracks[root][".position"][k]["value"],
                                       [c["module_x"][i], c["module_y"][i], c["module_z"][i]],
                                       atol=1e-9)
            q = tracks[root][".quaternion"][k]["value"]
            z_arrow = RotationMatrix(_quaternion(q)).matrix()[:, 2]
            np.testing.assert_allclose(z_arrow, F[i] / np.linalg.norm(F[i]), atol=1e-9)
            assert tracks[f"{root}/shaft"][".scale"][k]["value"] == pytest.approx(
                [1.0, 1.0, length])
            assert tracks[f"{root}/head"][".position"][k]["value"] == pytest.approx(
                [0.0, 0.0, length])
            assert key_at(tracks[root][".visible"], k) is True
    # The hydrodynamic force is zero at t = 0: its arrow is hidden then, shown later.
    hydro = tracks["/drake_launch/forces/hydrodynamic"][".visible"]
    assert key_at(hydro, 0) is False and key_at(hydro, 40) is True
    # 1 module weight draws 4 m of shaft plus the head.
    assert ARROW_M_PER_WEIGHT + ARROW_HEAD_LENGTH == pytest.approx(4.8)


def _quaternion(q_xyzw):
    from pydrake.common.eigen_geometry import Quaternion

    x, y, z, w = q_xyzw
    return Quaternion(w=w, x=x, y=y, z=z)


def test_no_arrows_unless_asked(still):
    _, cmds = still
    assert not [p for p in scene_objects(cmds) if "/forces/" in p]


class _Tags(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def test_page_is_self_contained_and_set_to_play(still):
    result, _ = still
    page = playback_html(result, frames_per_second=FPS)
    parser = _Tags()
    parser.feed(page)
    scripts = [a for t, a in parser.tags if t == "script"]
    assert scripts and not [a for a in scripts if "src" in a]
    assert not [a for t, a in parser.tags if t in ("link", "img", "iframe") and
                ("href" in a or "src" in a)]
    # Every scene command is inline (data: URL); nothing is fetched from a server.
    fetched = re.findall(r'fetch\("([^"]*)"', page)
    assert fetched and all(u.startswith("data:") for u in fetched)
    assert "viewer.connect(" not in page
    _, options = animation(decode_static_html(page))
    assert options["play"] is True
    assert options["loopMode"] == 2201  # THREE.LoopRepeat
    assert options["repetitions"] >= 1000


def _listening_addresses(port: int) -> list[str]:
    """Local addresses (hex, as in /proc/net/tcp*) of the sockets listening on port."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        path = Path(table)
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            fields = line.split()
            addr, hex_port = fields[1].rsplit(":", 1)
            if int(hex_port, 16) == port and fields[3] == "0A":  # LISTEN
                found.append(addr)
    return found


LOOPBACK = {"0100007F", "00000000000000000000000001000000"}  # 127.0.0.1, ::1


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="needs Linux /proc/net")
def test_meshcat_listens_on_localhost_only_by_default():
    meshcat = make_meshcat(port=0)
    assert "localhost" in meshcat.web_url()
    addresses = _listening_addresses(meshcat.port())
    assert addresses and set(addresses) <= LOOPBACK, addresses
    del meshcat
    anywhere = make_meshcat(host="*", port=0)
    addresses = _listening_addresses(anywhere.port())
    assert addresses and not set(addresses) <= LOOPBACK  # the other host is honoured


@pytest.mark.parametrize("port", [80, 70000, -1])
def test_bad_port_is_refused_with_a_message(port):
    with pytest.raises(PlaybackError, match=f"port {port}"):
        make_meshcat(port=port)


def test_unusable_host_is_refused_with_a_message():
    with pytest.raises(PlaybackError, match="999.0.0.1"):
        make_meshcat(host="999.0.0.1", port=0)
