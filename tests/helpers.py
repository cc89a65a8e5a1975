"""Helpers several test modules share (no test module imports another): independent
references computed by hand, and the playback server of the CLI tests."""

from __future__ import annotations

import contextlib
import re
import select
import signal
import subprocess
import time

import numpy as np

from tests.conftest import Ry, box_mesh, sliced_volume, transform


def hinge_moment(theta: float, s) -> float:
    """Moment about +y at the hinge [N m] (positive lowers the free end)."""
    r, p, env = s.ramp, s.pontoon, s.environment
    rho, g = env.water_density, env.gravity
    R = Ry(theta)
    o = np.array([0.0, 0.0, s.ship.hinge_height])
    x_p = r.length - p.end_offset - p.length / 2
    c_p = np.array([x_p, 0.0, -r.structure_depth - p.height / 2])
    pontoon = transform(box_mesh([-p.length / 2, -p.breadth / 2, -p.height / 2],
                                 [p.length / 2, p.breadth / 2, p.height / 2]), R, R @ c_p + o)
    structure = transform(box_mesh([0, -r.breadth / 2, -r.structure_depth],
                                   [r.length, r.breadth / 2, 0.0]), R, o)
    fraction = (r.mass / r.steel_density) / (r.length * r.breadth * r.structure_depth)

    def my(point, f):  # y-moment about the hinge of a vertical force f at point
        return -(point[0] - o[0]) * f  # (r × F)_y = r_z F_x − r_x F_z with F = (0, 0, f)

    m = my(R @ np.array([r.length / 2, 0, -r.structure_depth / 2]) + o, -r.mass * g)
    m += my(R @ c_p + o, -p.mass * g)
    v, c = sliced_volume(pontoon)
    m += my(c, rho * g * v)
    v, c = sliced_volume(structure)
    m += my(c, rho * g * v * fraction)
    return m


def hinge_inertia(ld, s) -> tuple[float, float]:
    """(I, A) about the hinge axis [kg m²]: the rigid inertia of ramp and pontoon (parallel
    axes from the scenario's inertias and the layout's centres of mass) and the added
    inertia of pontoon and structure, A0 of each (body axes = ramp axes, about its centre
    of mass) seen by the hinge rotation V = [e_y; e_y × r]."""
    lay = ld.layout
    r_cm, p_cm = lay.ramp_com_R, lay.X_RP.translation()
    I = (s.ramp.inertia[1] + s.ramp.mass * (r_cm[0] ** 2 + r_cm[2] ** 2)
         + s.pontoon.inertia[1] + s.pontoon.mass * (p_cm[0] ** 2 + p_cm[2] ** 2))
    A = 0.0
    ey = np.array([0.0, 1.0, 0.0])
    for h in ld.effects["added_mass"].hulls:
        rc = r_cm if h.name == "ramp_structure" else p_cm
        V = np.concatenate([ey, np.cross(ey, rc)])
        A += V @ h.A0 @ V
    return I, A


@contextlib.contextmanager
def serving(run_dir, *extra, timeout=90.0):
    """`drake-launch play run_dir --port 0` running; yields the URL it prints. On exit it
    is stopped with SIGINT (Ctrl-C) and must end with status 0."""
    proc = subprocess.Popen([*_cli(), "play", str(run_dir), "--port", "0", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + timeout
        url, seen = None, ""
        while url is None and time.monotonic() < deadline and proc.poll() is None:
            ready, _, _ = select.select([proc.stdout], [], [], 0.5)
            if ready:
                line = proc.stdout.readline()
                seen += line
                m = re.search(r"(http://\S+)", line)
                url = m.group(1) if m else None
        assert url, f"no URL printed; stdout {seen!r}, exit {proc.poll()}"
        yield url
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        assert proc.returncode == 0, err
        assert "Traceback" not in err and "stopped" in out
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()


def _cli():
    from tests.viz.conftest import CLI

    return CLI
