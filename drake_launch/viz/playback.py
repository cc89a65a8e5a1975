"""A launch drawn and animated in Drake's Meshcat, and its self-contained HTML export.

Scene tree, all under ``/drake_launch`` (frames as in CONVENTIONS.md): ``ship``, ``ramp``,
``pontoon``, ``module``, each body's hull drawn in its own frame B and animated with X_WB
from the run; ``water``, a flat rectangle at z_W = 0 in still water or one grid surface
ζ(x, y, t) per water frame, each visible only in its own frame interval; optionally
``forces/contact`` and ``forces/hydrodynamic``, arrows from the module's centre of mass.
The animation is a `MeshcatAnimation` at integer frame numbers (frame k at time k / fps).
Theory: docs/playback.md.
"""

from __future__ import annotations

import contextlib
import logging
import math

import numpy as np
from pydrake.geometry import (
    Cylinder,
    Meshcat,
    MeshcatAnimation,
    MeshcatCone,
    MeshcatParams,
    Rgba,
)
from pydrake.math import RigidTransform, RotationMatrix
from scipy.spatial.transform import Rotation, Slerp

from drake_launch.errors import DrakeLaunchError

ROOT = "/drake_launch"

COLOURS = {
    "module": Rgba(1.0, 0.5, 0.0, 1.0),  # orange, as a lifesaving module is
    "ramp": Rgba(0.35, 0.42, 0.55, 1.0),  # slate blue-grey steel
    "pontoon": Rgba(0.95, 0.85, 0.15, 1.0),  # yellow
    "ship": Rgba(0.6, 0.6, 0.6, 1.0),  # grey
    "water": Rgba(0.1, 0.35, 0.8, 0.35),  # translucent blue
    "contact": Rgba(0.85, 0.1, 0.75, 1.0),  # magenta arrow
    "hydrodynamic": Rgba(0.1, 0.75, 0.25, 1.0),  # green arrow
}

#: body name in `LaunchResult.poses` → the `Layout` attribute holding its hull (in B).
BODY_HULLS = {"ship": "ship_hull", "ramp": "ramp_structure", "pontoon": "pontoon_hull",
              "module": "module_hull"}

ARROW_M_PER_WEIGHT = 4.0  # arrow length for a force equal to the module's weight [m]
ARROW_MAX_LENGTH = 20.0  # longer arrows are drawn at this length [m]
ARROW_MIN_LENGTH = 0.05  # shorter arrows are hidden [m]
ARROW_SHAFT_RADIUS = 0.12  # [m]
ARROW_HEAD_LENGTH = 0.8  # [m]
ARROW_HEAD_RADIUS = 0.35  # [m]

WATER_MARGIN = 10.0  # water beyond the moving bodies' extent [m]
WATER_MAX_VERTICES = 600  # per wave surface: about 30 kB of HTML each


class PlaybackError(DrakeLaunchError):
    """Playback cannot be made or served (Meshcat host/port, a recorded run's files)."""


#: How long resolving a host name may take before it is refused [s].
HOST_LOOKUP_TIMEOUT = 5.0


def check_host(host: str) -> None:
    """Refuse (PlaybackError, within HOST_LOOKUP_TIMEOUT seconds) a host Meshcat could not
    listen on: not a string, not resolvable, or not an interface of this machine (a test
    bind on an ephemeral port). '*' means all interfaces. Without this check Drake's
    Meshcat, when it picks its own port, tries the 1000 ports 7000-7999 in turn on the
    bad host and seems to hang."""
    import socket
    import threading

    if not isinstance(host, str) or not host.strip() or len(host) > 255 \
            or any(c.isspace() or ord(c) < 32 for c in host):
        raise PlaybackError(f"Meshcat host {host!r}: expected a host name, an address or '*'")
    if host == "*":
        return
    found: dict = {}

    def lookup():
        try:
            found["addr"] = socket.getaddrinfo(host, 0, type=socket.SOCK_STREAM,
                                               flags=socket.AI_PASSIVE)
        except (OSError, UnicodeError) as exc:
            found["error"] = exc

    worker = threading.Thread(target=lookup, daemon=True)
    worker.start()
    worker.join(HOST_LOOKUP_TIMEOUT)
    if worker.is_alive():
        raise PlaybackError(f"Meshcat host {host!r}: no answer from the name lookup within "
                            f"{HOST_LOOKUP_TIMEOUT:g} s")
    if "error" in found:
        raise PlaybackError(f"Meshcat host {host!r}: cannot be resolved "
                            f"({found['error']}); give an address of this machine, "
                            "'localhost' or '*'")
    errors = []
    for family, kind, proto, _, addr in found["addr"]:
        try:
            with socket.socket(family, kind, proto) as sock:
                sock.bind(addr[:2] if family == socket.AF_INET else addr)
            return
        except OSError as exc:
            errors.append(exc.strerror or str(exc))
    raise PlaybackError(f"Meshcat host {host!r}: not an interface of this machine "
                        f"({'; '.join(sorted(set(errors)))}); give one of its addresses, "
                        "'localhost' or '*'")


def check_port(port) -> None:
    """Refuse (PlaybackError) a port other than None, 0 or 1024..65535."""
    if port is not None and (isinstance(port, bool) or not isinstance(port, int)
                             or not (port == 0 or 1024 <= port <= 65535)):
        raise PlaybackError(f"Meshcat port {port!r}: must be 0 (any free port) or in "
                            "1024..65535")


def make_meshcat(host: str = "localhost", port: int | None = None) -> Meshcat:
    """Drake's Meshcat server listening on ``host`` (localhost unless asked otherwise).

    Args:
        host: interface to listen on ("localhost", an address, or "*" for all); checked
            first (`check_host`), so a bad one fails within seconds.
        port: TCP port; None takes the first free one from 7000, 0 an ephemeral one.
    """
    check_port(port)
    check_host(host)
    params = MeshcatParams()
    params.host = host
    params.port = port
    params.show_stats_plot = False
    try:
        return Meshcat(params)
    except RuntimeError as exc:
        where = f"{host}:{port}" if port is not None else f"{host} (ports 7000-7999)"
        raise PlaybackError(f"cannot start Meshcat on {where}: {exc}") from None


def frame_times(duration: float, frames_per_second: float) -> np.ndarray:
    """Times k / fps [s] of the animation frames k = 0, 1, ... within [0, duration]."""
    n = int(math.floor(duration * frames_per_second + 1e-9)) + 1
    return np.arange(n) / frames_per_second


def sample_poses(t: np.ndarray, X: np.ndarray, t_new: np.ndarray) -> np.ndarray:
    """Poses (n, 4, 4) at times t resampled at t_new: positions linearly, rotations by
    spherical linear interpolation (times outside [t0, tn] take the end poses)."""
    keep = np.concatenate([[True], np.diff(t) > 0.0])
    t, X = t[keep], X[keep]
    tq = np.clip(t_new, t[0], t[-1])
    out = np.tile(np.eye(4), (tq.size, 1, 1))
    for j in range(3):
        out[:, j, 3] = np.interp(tq, t, X[:, j, 3])
    if t.size == 1:
        out[:, :3, :3] = X[0, :3, :3]
    else:
        out[:, :3, :3] = Slerp(t, Rotation.from_matrix(X[:, :3, :3]))(tq).as_matrix()
    return out


def _corners(hull) -> np.ndarray:
    """(8, 3) corners of a hull's bounding box in its body frame."""
    b = hull.bounds_B
    return np.array([[b[i, 0], b[j, 1], b[k, 2]] for i in (0, 1) for j in (0, 1)
                     for k in (0, 1)])


def moving_extent(result) -> np.ndarray:
    """(2, 3) bounds in W of the ramp, pontoon and module over the whole run [m]."""
    pts = []
    for name in ("ramp", "pontoon", "module"):
        if name not in result.poses:
            continue
        X = result.poses[name]
        c = _corners(getattr(result.layout, BODY_HULLS[name]))
        pts.append((np.einsum("nij,kj->nki", X[:, :3, :3], c) + X[:, None, :3, 3])
                   .reshape(-1, 3))
    p = np.concatenate(pts)
    return np.array([p.min(axis=0), p.max(axis=0)])


def water_grid(x_lo: float, x_hi: float, y_half: float, spacing: float):
    """A rectangular grid on z = 0: vertices (N, 3) and triangles (M, 3), counter-clockwise
    seen from above (normals up)."""
    nx = max(2, int(math.ceil((x_hi - x_lo) / spacing)) + 1)
    ny = max(2, int(math.ceil(2 * y_half / spacing)) + 1)
    X, Y = np.meshgrid(np.linspace(x_lo, x_hi, nx), np.linspace(-y_half, y_half, ny),
                       indexing="ij")
    V = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    idx = np.arange(nx * ny).reshape(nx, ny)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return V, F


def water_region(result) -> tuple[float, float, float]:
    """(x_lo, x_hi, y_half) of the drawn water: the moving bodies' extent, part of the
    ship's stern, and WATER_MARGIN around them [m]."""
    ext = moving_extent(result)
    s = result.scenario
    x_lo = min(ext[0, 0], -min(s.ship.stern_length, 20.0)) - WATER_MARGIN
    x_hi = ext[1, 0] + WATER_MARGIN
    y_half = max(abs(ext[0, 1]), abs(ext[1, 1]), s.ship.beam / 2) + WATER_MARGIN
    return float(x_lo), float(x_hi), float(y_half)


def wave_grid_spacing(wave_field, area: float) -> float:
    """Grid spacing of a wave surface [m]: an eighth of the shortest wave length, but
    coarse enough that the surface has at most WATER_MAX_VERTICES vertices."""
    k = np.asarray(wave_field.k)[np.asarray(wave_field.amplitude) != 0]
    shortest = 2 * math.pi / float(k.max()) if k.size and k.max() > 0 else math.inf
    return max(shortest / 8, math.sqrt(area / WATER_MAX_VERTICES))


def _set_mesh(meshcat: Meshcat, path: str, V: np.ndarray, F: np.ndarray, rgba: Rgba):
    meshcat.SetTriangleMesh(path, np.asfortranarray(V.T, dtype=float),
                            np.asfortranarray(F.T, dtype=np.int32), rgba)


def _record_water(meshcat, anim, result, t_frames, fps, water_fps, max_surfaces):
    """Draw the water: a flat plane in still water, one surface per water frame in waves
    (``t_frames`` the times of the animation frames [s]).

    Returns the number of surfaces drawn."""
    x_lo, x_hi, y_half = water_region(result)
    path = f"{ROOT}/water"
    field = result.wave_field
    if field is None or field.is_still:
        V, F = water_grid(x_lo, x_hi, y_half, max(x_hi - x_lo, 2 * y_half))
        _set_mesh(meshcat, path, V, F, COLOURS["water"])
        return 1
    t0, T = float(t_frames[0]), float(t_frames[-1] - t_frames[0])
    rate = min(water_fps, fps, (max_surfaces - 1) / T if T > 0 else fps)
    # Each surface starts on an animation frame; duplicates (rate ≈ fps) are dropped.
    frames = np.unique(np.round(frame_times(T, rate) * fps).astype(int))
    V0, F = water_grid(x_lo, x_hi, y_half,
                       wave_grid_spacing(field, (x_hi - x_lo) * 2 * y_half))
    for i, f in enumerate(frames):
        p = f"{path}/k{i:04d}"
        V = V0.copy()
        V[:, 2] = field.elevation(V0, t0 + f / fps)
        _set_mesh(meshcat, p, V, F, COLOURS["water"])
        meshcat.SetProperty(p, "visible", i == 0)
        anim.SetProperty(0, p, "visible", i == 0)
        if i > 0:
            anim.SetProperty(int(f), p, "visible", True)
        if i + 1 < frames.size:
            anim.SetProperty(int(frames[i + 1]), p, "visible", False)
    return int(frames.size)


def module_forces(result) -> dict:
    """name → (n, 3) forces on the module [N, W]: ``contact`` (net contact force) and
    ``hydrodynamic`` (hydrostatic + drag + slamming)."""
    c = result.columns

    def vec(prefix):
        return np.stack([np.asarray(c[f"{prefix}_{ax}"], float) for ax in "xyz"], axis=1)

    hydro = sum(vec(f"module_{k}_force") for k in ("hydrostatic", "drag", "slamming"))
    return {"contact": vec("contact_force"), "hydrodynamic": hydro}


def _add_arrow(meshcat: Meshcat, path: str, rgba: Rgba):
    """An arrow along +z of ``path``: a unit shaft scaled by ``path/shaft``'s z scale and
    a head at ``path/head`` (moved to the shaft's end)."""
    meshcat.SetObject(f"{path}/shaft/body", Cylinder(ARROW_SHAFT_RADIUS, 1.0), rgba)
    meshcat.SetTransform(f"{path}/shaft/body", RigidTransform([0.0, 0.0, 0.5]))
    meshcat.SetObject(f"{path}/head/cone",
                      MeshcatCone(ARROW_HEAD_LENGTH, ARROW_HEAD_RADIUS, ARROW_HEAD_RADIUS),
                      rgba)
    # The cone's apex is at its origin, opening along +z: flip it to point along +z.
    meshcat.SetTransform(f"{path}/head/cone",
                         RigidTransform(RotationMatrix.MakeXRotation(math.pi),
                                        [0.0, 0.0, ARROW_HEAD_LENGTH]))


def _record_arrow(anim, path, p_W, F_W, m_per_N):
    """Animate the arrow at ``path`` from points p_W (n, 3) along forces F_W (n, 3)."""
    for k in range(p_W.shape[0]):
        f = float(np.linalg.norm(F_W[k]))
        length = min(f * m_per_N, ARROW_MAX_LENGTH)
        show = length >= ARROW_MIN_LENGTH
        R = RotationMatrix.MakeFromOneVector(F_W[k], 2) if show else RotationMatrix()
        anim.SetTransform(k, path, RigidTransform(R, p_W[k]))
        anim.SetProperty(k, path, "visible", show)
        anim.SetProperty(k, f"{path}/shaft", "scale", [1.0, 1.0, max(length, 1e-3)])
        anim.SetTransform(k, f"{path}/head", RigidTransform([0.0, 0.0, length]))


def _record_forces(meshcat, anim, result, t_frames):
    s = result.scenario
    m_per_N = ARROW_M_PER_WEIGHT / (s.module.mass * s.environment.gravity)
    c = result.columns
    t = np.asarray(c["time"], float)
    p = np.stack([np.interp(t_frames, t, c[f"module_{ax}"]) for ax in "xyz"], axis=1)
    for name, F in module_forces(result).items():
        path = f"{ROOT}/forces/{name}"
        _add_arrow(meshcat, path, COLOURS[name])
        F_f = np.stack([np.interp(t_frames, t, F[:, j]) for j in range(3)], axis=1)
        _record_arrow(anim, path, p, F_f, m_per_N)
        meshcat.SetProperty(path, "visible", False)


def set_camera(meshcat: Meshcat, result) -> None:
    """Look at the launch from the port side (−y_W), x_W (aft) to the right, from a little
    above, framing the ramp, the module's whole path and the ship's stern."""
    ext = moving_extent(result)
    h = result.scenario.ship.hinge_height
    x0, x1 = min(ext[0, 0], -8.0), ext[1, 0]
    z0, z1 = min(ext[0, 2], 0.0), max(ext[1, 2], h)
    target = np.array([(x0 + x1) / 2, 0.0, (z0 + z1) / 2])
    d = 0.95 * max(x1 - x0, 1.6 * (z1 - z0), 10.0)
    meshcat.SetCameraPose(target + np.array([0.0, -d, 0.25 * d]), target)


def record_launch(meshcat: Meshcat, result, frames_per_second: float = 30.0,
                  show_forces: bool = False, water_frames_per_second: float = 10.0,
                  max_water_surfaces: int = 120) -> MeshcatAnimation:
    """Draw a launch in ``meshcat`` and publish it as an animation set to play (looping).

    Args:
        meshcat: the Meshcat to draw into (its ``/drake_launch`` subtree is replaced).
        result: a `LaunchResult` (from `run_launch` or `load_recorded_run`): poses, force
            columns, layout, wave field and scenario.
        frames_per_second: animation frame rate; poses are interpolated to the frames.
        show_forces: draw the contact and hydrodynamic force arrows on the module.
        water_frames_per_second: rate of the wave surfaces in a rough sea (the HTML grows
            by about 30 kB per surface).
        max_water_surfaces: at most this many wave surfaces (lowers the rate of long runs).

    Returns:
        The published `MeshcatAnimation`.
    """
    if frames_per_second <= 0 or water_frames_per_second <= 0 or max_water_surfaces < 2:
        raise PlaybackError("frame rates must be > 0 and max_water_surfaces >= 2")
    t = np.asarray(result.columns["time"], float)
    t_frames = frame_times(float(t[-1] - t[0]), frames_per_second) + t[0]
    meshcat.Delete(ROOT)
    meshcat.SetProperty("/Grid", "visible", False)  # it would fight the water at z = 0
    anim = MeshcatAnimation(frames_per_second)
    for name, X in result.poses.items():
        hull = getattr(result.layout, BODY_HULLS.get(name, ""), None)
        if hull is None:
            continue
        path = f"{ROOT}/{name}"
        _set_mesh(meshcat, path, hull.vertices_B, hull.faces, COLOURS[name])
        X_f = sample_poses(t, X, t_frames)
        meshcat.SetTransform(path, RigidTransform(X_f[0]))
        for k in range(t_frames.size):
            anim.SetTransform(k, path, RigidTransform(X_f[k]))
    _record_water(meshcat, anim, result, t_frames, frames_per_second,
                  water_frames_per_second, max_water_surfaces)
    if show_forces and "module" in result.poses:
        _record_forces(meshcat, anim, result, t_frames)
    anim.set_autoplay(True)
    anim.set_loop_mode(MeshcatAnimation.LoopMode.kLoopRepeat)
    anim.set_repetitions(1_000_000)
    anim.set_clamp_when_finished(True)
    meshcat.SetAnimation(anim)
    set_camera(meshcat, result)
    return anim


@contextlib.contextmanager
def quiet_drake_log():
    """Hide Drake's 'Meshcat listening at ...' line for a server that lives a moment."""
    logger = logging.getLogger("drake")
    level = logger.level
    logger.setLevel(logging.WARNING)
    try:
        yield
    finally:
        logger.setLevel(level)


def playback_html(result, frames_per_second: float = 30.0, show_forces: bool = False,
                  host: str = "localhost", **kwargs) -> str:
    """The launch as a self-contained HTML page (Meshcat's static export): it opens in
    any browser without a server and plays the recording.

    A Meshcat server is started on ``host`` (an ephemeral port) just long enough to build
    the scene. ``kwargs`` go to `record_launch`.
    """
    with quiet_drake_log():
        meshcat = make_meshcat(host=host, port=0)
    record_launch(meshcat, result, frames_per_second=frames_per_second,
                  show_forces=show_forces, **kwargs)
    html = meshcat.StaticHtml()
    del meshcat
    return html
