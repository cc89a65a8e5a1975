"""Shared fixtures: scenarios built from the defaults with overrides, small and fast."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from drake_launch.scenario.load import scenario_from_data

REPO = __import__("pathlib").Path(__file__).resolve().parents[1]
SCENARIO1 = REPO / "scenarios" / "scenario1_still_water.yaml"


#: Test scenarios are on the paper's hydrodynamic model unless a test asks for BEM
#: (``module.hydrodynamic_model=bem``): the paper model's physics has the closed-form
#: references these tests use, and a module or pontoon changed in mass or shape on the
#: BEM model would need a Capytaine solve of minutes. The BEM tests use the shipped
#: coefficients of the default hulls.
PAPER = ("module.hydrodynamic_model=paper", "pontoon.hydrodynamic_model=paper")


def make_scenario(*overrides: str, **sections):
    """A scenario from the defaults (paper hydrodynamics, `PAPER`) with ``key.path=value``
    overrides."""
    given = {k.split("=", 1)[0] for k in overrides}
    base = [p for p in PAPER if p.split("=", 1)[0] not in given
            and "hydrodynamic_model" not in str(sections)]
    return scenario_from_data(sections or {}, source="<test>",
                              overrides=base + list(overrides))


def sliced_volume(mesh: trimesh.Trimesh):
    """Independent reference: volume [m³] and centroid [m] of the part of ``mesh`` below
    z = 0, from trimesh's plane slice with a capped section (divergence theorem)."""
    below = mesh.slice_plane([0.0, 0.0, 0.0], [0.0, 0.0, -1.0], cap=True)
    if below is None or len(below.faces) == 0:
        return 0.0, np.zeros(3)
    return float(below.volume), np.array(below.center_mass)


def box_mesh(lo, hi) -> trimesh.Trimesh:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    m = trimesh.creation.box(extents=hi - lo)
    m.apply_translation((lo + hi) / 2)
    return m


def transform(mesh: trimesh.Trimesh, R: np.ndarray, p: np.ndarray) -> trimesh.Trimesh:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    m = mesh.copy()
    m.apply_transform(T)
    return m


def Ry(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def Rz(psi: float) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def Rx(phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


def fit_sinusoid(t, y, w):
    """Amplitude and phase lag φ of y ≈ A cos(w t − φ) + c (linear least squares)."""
    M = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    c, s, _ = np.linalg.lstsq(M, y, rcond=None)[0]
    return math.hypot(c, s), math.atan2(s, c)


def box_evaluation(size, R_WB, p_WBo, w_WB=None, v_WBo=None, waves=None, panel=0.5,
                   **hydro):
    """The box hull [0, L] x [0, B] x [0, H] (``size``, in its body frame: the body origin
    at a keel corner) on body 1 at pose R_WB, p_WBo and velocity ω_WB, v_WBo, in an
    `Evaluation` built by hand (body 0 the world, no Diagram), with the `WettedSurface`
    stage evaluated in it. ``hydro``: the `HydroBody`'s displacement_fraction, C_F, C_P.
    Returns (ev, the WettedSurface, the HydroBody)."""
    from drake_launch.diagram.hull_forces import Evaluation
    from drake_launch.geometry.hull import make_box_hull
    from drake_launch.hydro.bodies import HydroBody
    from drake_launch.hydro.wetted import WettedSurface

    body = HydroBody("box", 1, make_box_hull("box", [0.0, 0.0, 0.0], size, panel), **hydro)
    stage = WettedSurface([body])
    z = np.zeros(3)
    ev = Evaluation.of_arrays([np.eye(3), R_WB], [z, p_WBo],
                              None if w_WB is None else [z, w_WB],
                              None if v_WBo is None else [z, v_WBo], waves=waves)
    ev.results[stage.NAME] = stage.calc(ev)
    return ev, stage, body

