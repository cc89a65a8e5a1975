"""BEM coefficients (hydro/bem/) against results our code did not produce: Hulme's
floating hemisphere, the analytic Froude–Krylov force of a box, the Haskind relation
(energy), exact rotations of the same mesh; storage, cache and shipped files; the module's
heave natural frequency from the shipped data.

Each solve uses a small mesh and a few frequencies (a second or two each).
"""

from __future__ import annotations

import builtins
import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest
import trimesh

from drake_launch.errors import DrakeLaunchError
from drake_launch.geometry.hull import make_box_hull, validate_hull
from drake_launch.hydro.bem import store as bem_store
from drake_launch.hydro.bem.coefficients import (
    bem_coefficients,
    coefficients_from_dataset,
    heave_pitch_stiffness,
    natural_frequency,
    shift_coefficients,
)
from drake_launch.hydro.bem.mesh import lid_panels, waterplane_section
from drake_launch.hydro.bem.request import (
    HEAVE,
    KEY_ATTR,
    PITCH,
    ROLL,
    SURGE,
    SWAY,
    BemRequest,
    panel_radius_for,
    scenario_bem_requests,
)
from drake_launch.hydro.bem.solve import compute_bem
from drake_launch.hydro.bem.store import (
    CACHE_ENV,
    BemCacheError,
    _read_kept,
    bem_dataset,
    default_cache_dir,
    find_stored,
    read_dataset,
    shipped_dir,
    write_dataset,
)
from drake_launch.model.layout import make_layout
from drake_launch.scenario.schema import Scenario
from tests.conftest import SCENARIO1, Ry

pytest.importorskip("capytaine")

G = 9.81
RHO = 1025.0


def Rz90():
    return np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def pose(R=None, p=(0.0, 0.0, 0.0)):
    X = np.eye(4)
    X[:3, :3] = np.eye(3) if R is None else R
    X[:3, 3] = p
    return X


def box_request(X_WB=None, com=(0.3, 0.1, -0.05), omegas=(0.8, 1.6, 2.4),
                directions=(0.0, math.pi / 2, math.pi), hull=None, **kw):
    """A 4 x 2 x 1 m box centred on its body origin, floating at 0.4 m draught."""
    hull = hull or make_box_hull("box", [-2, -1, -0.5], [2, 1, 0.5], 1.0)
    X_WB = pose(p=(0, 0, 0.1)) if X_WB is None else X_WB
    args = dict(name="box", hull=hull, X_WB=X_WB, p_BoBcm_B=com, rho=RHO, g=G,
                depth=math.inf, omegas=omegas, directions=directions,
                max_panel_radius=panel_radius_for(omegas[-1], G))
    args.update(kw)
    return BemRequest(**args)


# --------------------------------------------------------------------------------------
# Hulme (1982): heave of a floating hemisphere
# --------------------------------------------------------------------------------------

#: Hulme, A. (1982) The wave forces acting on a floating hemisphere undergoing forced
#: periodic oscillations, J. Fluid Mech. 121, 443-463, table of the heave coefficients
#: (added mass A / (ρ 2/3 π R³) and damping B / (ρ ω 2/3 π R³) against K R = ω² R / g),
#: as transcribed in LHEEA/Hulme_Heaving_Sphere (École Centrale de Nantes),
#: comparison/HulmeResult.dat.
HULME_HEAVE = {0.5: (0.5861, 0.3391), 1.0: (0.4284, 0.2484), 2.0: (0.3884, 0.1031),
               2.5: (0.3988, 0.0674), 3.0: (0.4111, 0.0452)}


def uv_sphere_hull(radius, n_lat, n_lon):
    """Closed UV sphere (with an equator ring, so z = 0 cuts along mesh edges) as a hull."""
    th = np.linspace(0.0, np.pi, n_lat + 1)[1:-1]
    ph = np.linspace(0.0, 2 * np.pi, n_lon, endpoint=False)
    T, P = np.meshgrid(th, ph, indexing="ij")
    pts = radius * np.column_stack([(np.sin(T) * np.cos(P)).ravel(),
                                    (np.sin(T) * np.sin(P)).ravel(), np.cos(T).ravel()])
    pts = np.vstack([pts, [[0, 0, radius], [0, 0, -radius]]])
    return validate_hull(trimesh.convex.convex_hull(pts), "hemisphere", "uv sphere")


def _hemisphere(n_lat, radius_max, kR, cache):
    R = 1.0
    req = BemRequest(name=f"hemisphere{n_lat}", hull=uv_sphere_hull(R, n_lat, 2 * n_lat),
                         X_WB=np.eye(4), p_BoBcm_B=np.zeros(3), rho=1000.0, g=G,
                         depth=math.inf, omegas=tuple(np.sqrt(G * kR / R)), directions=(0.0,),
                         max_panel_radius=radius_max)
    c = bem_coefficients(req, cache_dir=cache)
    m = 1000.0 * 2.0 / 3.0 * math.pi * R**3
    return (c.A[:, HEAVE, HEAVE] / m, c.B[:, HEAVE, HEAVE] / (m * c.omega),
            c.A_inf[HEAVE, HEAVE] / m)


@pytest.mark.slow
def test_hemisphere_heave_converges_to_hulme(tmp_path):
    """Heave added mass and damping of a floating hemisphere (R = 1 m, deep water) at
    K R = 0.5 ... 3 against Hulme's multipole solution, through the whole request → mesh
    → lid → solve → body-axes path. K R = 2.5 and 3 lie above this hull's first
    irregular frequency without a lid (K R ≈ 2.55 in a scan), so they need the lid.

    Two meshes, UV spheres of 8 x 16 and 12 x 24 cells with panel radii 0.24 and 0.16 m
    (refinement ratio 1.5, 256 and 644 hull panels): the flat panels' error is second
    order (the faceted volume deficit goes as h²), so the Richardson extrapolation
    v = v₂ + (v₂ − v₁) / (1.5² − 1) removes it. The extrapolated coefficients must match
    Hulme within 0.002 (what is left is the O(h³) term and Hulme's 4 digits; observed
    ≤ 0.0007), and the finer mesh must be the closer one. Two solves (10-20 s in all)
    because one coarse mesh alone is 1-3 % off and a tolerance that wide would not see a
    wrong convention."""
    kR = np.array(sorted(HULME_HEAVE))
    ref = np.array([HULME_HEAVE[k] for k in kR])
    a1, b1, ai1 = _hemisphere(8, 0.24, kR, tmp_path)
    a2, b2, ai2 = _hemisphere(12, 0.16, kR, tmp_path)
    f = 1.0 / (1.5**2 - 1.0)
    np.testing.assert_allclose(a2 + f * (a2 - a1), ref[:, 0], atol=0.002)
    np.testing.assert_allclose(b2 + f * (b2 - b1), ref[:, 1], atol=0.002)
    assert np.all(np.abs(a2 - ref[:, 0]) < np.abs(a1 - ref[:, 0]))
    assert np.all(np.abs(b2 - ref[:, 1]) < np.abs(b1 - ref[:, 1]))
    # ω → ∞: A33 → ρ V / 2 (Hulme's K R → ∞ limit 0.5)
    assert ai2 + f * (ai2 - ai1) == pytest.approx(0.5, abs=0.002)


# --------------------------------------------------------------------------------------
# Phase and sign conventions: the analytic Froude–Krylov force of a box
# --------------------------------------------------------------------------------------


def test_froude_krylov_force_of_a_box_matches_the_analytic_integral(tmp_path):
    """A box (L x B, draught T) centred at x_c = 3 m in W, deep water: the incident-wave
    pressure p = ρ g e^{kz} e^{ik x} (β = 0, unit amplitude, ζ = cos(k x − ωt)) on its
    bottom and ends gives, per unit amplitude (the side walls carry neither),

        f_z = ρ g e^{−kT} B (2/k) sin(kL/2) e^{ik x_c},
        m_y (about the centre of mass, on the box's axis at height c_z) =
            −ρ g e^{−kT} B e^{ik x_c} 2i (sin(kL/2)/k² − (L/2) cos(kL/2)/k)   (bottom)
            − 2i ρ g B I_z e^{ik x_c} sin(kL/2)                                 (ends),
        I_z = ∫_{−T}^0 (z − c_z) e^{kz} dz,

    and for β = π the same with k → −k. This checks the stored phase convention
    (CONVENTIONS.md: F(t) = Re(a e^{iφ} F̂ e^{−iωt}), phase at the origin of W), the
    direction convention and the Drake order and sign of pitch, in body axes of a body
    turned 180° about z (body x = −W x: f_z unchanged, m_y flips).
    The one-point panel quadrature of Capytaine integrates e^{ikx} over panels of length
    h with relative error (kh)²/24 < 1e-3 here."""
    L, B, T, xc, cz = 4.0, 2.0, 0.4, 3.0, 0.05
    Rz180 = np.diag([-1.0, -1.0, 1.0])
    req = box_request(X_WB=pose(Rz180, (xc, 0, 0.1)), com=(0.0, 0.0, -0.05),
                      omegas=(0.8, 1.6), directions=(0.0, math.pi), max_panel_radius=0.25)
    c = bem_coefficients(req, cache_dir=tmp_path)
    k = c.wavenumber
    for i_beta, sgn in ((0, 1.0), (1, -1.0)):
        kk = sgn * k
        fz = RHO * G * np.exp(-k * T) * B * 2 / kk * np.sin(kk * L / 2) * np.exp(1j * kk * xc)
        my_bottom = (-RHO * G * np.exp(-k * T) * B * np.exp(1j * kk * xc) * 2j
                     * (np.sin(kk * L / 2) / kk**2 - L / 2 * np.cos(kk * L / 2) / kk))
        Iz = -1 / k**2 + np.exp(-k * T) * (T / k + 1 / k**2) - cz * (1 - np.exp(-k * T)) / k
        my_ends = -2j * RHO * G * B * Iz * np.exp(1j * kk * xc) * np.sin(kk * L / 2)
        my_W = my_bottom + my_ends
        F = c.F_froude_krylov[i_beta]
        np.testing.assert_allclose(F[:, HEAVE], fz, rtol=2e-3)
        np.testing.assert_allclose(F[:, PITCH], -my_W, rtol=2e-3,
                                   atol=2e-3 * np.abs(fz).max())


# --------------------------------------------------------------------------------------
# Frames: the same mesh turned gives the same body-axes coefficients
# --------------------------------------------------------------------------------------


def _assert_same_coefficients(c1, c2, A1=None, B1=None, A01=None, Ainf1=None, F1=None):
    scale = np.abs(c2.A_inf).max()
    np.testing.assert_allclose(c1.A if A1 is None else A1, c2.A, atol=1e-7 * scale)
    np.testing.assert_allclose(c1.B if B1 is None else B1, c2.B, atol=1e-7 * scale)
    np.testing.assert_allclose(c1.A_0 if A01 is None else A01, c2.A_0, atol=1e-7 * scale)
    np.testing.assert_allclose(c1.A_inf if Ainf1 is None else Ainf1, c2.A_inf,
                               atol=1e-7 * scale)
    if F1 is not None:
        np.testing.assert_allclose(F1, c2.F_diffraction,
                                   atol=1e-7 * np.abs(c2.F_diffraction).max())


def test_yaw_by_90_degrees_gives_the_same_body_axes_coefficients(tmp_path):
    """A 4 x 2 m box (not square, so W sway and surge differ) with an off-centre centre of
    mass, at the identity pose and turned 90° about z (exact matrix: the W mesh is the
    same mesh turned, panel for panel): in body axes every coefficient agrees to round-off,
    while in W the surge and sway terms trade places. Waves: β_W = β_B + 90°.
    The identity pose also pins the order: A[HEAVE, PITCH] is Capytaine's
    (Heave, Pitch) entry and A[ROLL, SWAY] its (Roll, Sway)."""
    c0 = bem_coefficients(box_request(), cache_dir=tmp_path)
    ds0, _, _ = bem_dataset(box_request(), cache_dir=tmp_path)
    am = ds0["added_mass"].sel(omega=1.6)
    assert c0.A[1, HEAVE, PITCH] == am.sel(influenced_dof="Heave",
                                                   radiating_dof="Pitch").item()
    assert c0.A[1, ROLL, SWAY] == am.sel(influenced_dof="Roll",
                                                 radiating_dof="Sway").item()
    assert c0.A_inf[SURGE, SURGE] != pytest.approx(c0.A_inf[SWAY, SWAY],
                                                           rel=0.2)
    req90 = box_request(X_WB=pose(Rz90(), (0, 0, 0.1)),
                        directions=(math.pi / 2, math.pi, 3 * math.pi / 2))
    c90 = bem_coefficients(req90, cache_dir=tmp_path)
    _assert_same_coefficients(c0, c90, F1=c0.F_diffraction)
    ds90, _, _ = bem_dataset(req90, cache_dir=tmp_path)
    a90 = ds90["added_mass"].sel(omega=math.inf)
    assert a90.sel(influenced_dof="Sway", radiating_dof="Sway").item() == pytest.approx(
        c0.A_inf[SURGE, SURGE], rel=1e-7)


def test_coefficients_about_another_centre_of_mass_are_an_exact_shift(tmp_path):
    """Capytaine solved about a second rotation centre (its own dofs, its own moments)
    against the first solve's coefficients shifted there by `shift_coefficients`: the same
    to round-off of the solver (1e-6 relative), so a module loaded differently reuses the
    shipped file."""
    a = box_request(com=(0.3, 0.1, -0.05))
    b_com = np.array([-0.7, 0.0, 0.2])
    ds_b = compute_bem(box_request(com=b_com))
    direct = coefficients_from_dataset(ds_b)
    shifted = bem_coefficients(a, cache_dir=tmp_path)  # about a's centre
    shifted = shift_coefficients(shifted, b_com)
    for name in ("A", "B", "A_inf", "A_0", "F_diffraction", "F_froude_krylov"):
        x, y = getattr(shifted, name), getattr(direct, name)
        np.testing.assert_allclose(x, y, rtol=1e-6, atol=1e-6 * np.abs(y).max(), err_msg=name)


def test_tilted_body_frame_gives_the_rotated_tensors(tmp_path):
    """The pontoon's case: a body frame pitched by α = 21.7° (R_WB = Ry(α)) whose hull is
    the level box expressed in that frame, so that its W mesh is the level box's mesh.
    Its body-axes coefficients must be the level ones turned into B,
    A_B = Tᵀ A_level T, F_B = Tᵀ F_level with T = blockdiag(Ry(α), Ry(α)) (built here
    from the rotation, independently of the module's transform), and the centre of
    mass must be the same point."""
    level = box_request()
    c_lev = bem_coefficients(level, cache_dir=tmp_path)
    a = math.radians(21.7)
    R = Ry(a)
    p = np.array([0.0, 0.0, 0.1])
    com_W = level.p_WoBcm_W
    box = level.hull
    X = pose(R, (0.0, 0.0, 0.0))
    hull_B = dataclasses.replace(box, vertices_B=(box.vertices_B + p) @ R)  # Rᵀ p_W
    tilted = box_request(X_WB=X, hull=hull_B, com=R.T @ com_W)
    np.testing.assert_allclose(tilted.vertices_W, level.vertices_W, atol=1e-12)
    c_t = bem_coefficients(tilted, cache_dir=tmp_path)
    T = np.zeros((6, 6))
    T[:3, :3] = T[3:, 3:] = R
    rot = lambda M: T.T @ M @ T  # noqa: E731
    _assert_same_coefficients(
        c_t, c_t, A1=rot(c_lev.A), B1=rot(c_lev.B), A01=rot(c_lev.A_0),
        Ainf1=rot(c_lev.A_inf), F1=c_lev.F_diffraction @ T)
    # and the heave-surge coupling that the tilt creates is really there
    assert abs(c_t.A_inf[HEAVE, SURGE]) > 0.1 * c_t.A_inf[HEAVE, HEAVE]


# --------------------------------------------------------------------------------------
# Energy: radiation damping against the Haskind relation
# --------------------------------------------------------------------------------------


def test_radiation_damping_satisfies_the_haskind_relation(tmp_path):
    """Energy conservation (Newman 1962; Newman, Marine Hydrodynamics §6.19), deep water:
    B_ij = k / (8π ρ g c_g) ∫₀^{2π} Re(X_i X_j*) dβ, c_g = g / (2ω), with X the excitation
    (diffraction + Froude–Krylov) force of the diffraction problems: a relation between
    two different sets of BEM solutions, checked on the tilted box in body axes (so it
    also ties the stored forces' transform to the matrices'). 24 directions (trapezoidal
    rule, spectrally accurate for the periodic integrand). Tolerance 2 % of the largest
    diagonal term: the two sides differ by 0.1-0.5 % on this mesh (0.4 m panels; 1-5 %
    with the box's 1 m panels), and a force rotated the wrong way misses by ~80 %."""
    a = math.radians(21.7)
    R = Ry(a)
    box = make_box_hull("box", [-2, -1, -0.5], [2, 1, 0.5], 1.0)
    hull = dataclasses.replace(box, vertices_B=box.vertices_B @ R)  # level in W
    betas = tuple(np.linspace(0.0, 2 * math.pi, 24, endpoint=False))
    req = box_request(X_WB=pose(R, (0, 0, 0.1)), hull=hull, com=(0.2, 0.0, 0.1),
                      omegas=(1.2, 2.0), directions=betas, max_panel_radius=0.4)
    c = bem_coefficients(req, cache_dir=tmp_path)
    X = c.F_diffraction + c.F_froude_krylov  # (m, n, 6)
    cg = G / (2 * c.omega)
    H = np.einsum("mni,mnj->nij", X, X.conj()).real * (2 * math.pi / len(betas))
    B_h = (c.wavenumber / (8 * math.pi * RHO * G * cg))[:, None, None] * H
    for n in range(c.omega.size):
        d = np.abs(np.diag(c.B[n])).max()
        np.testing.assert_allclose(B_h[n], c.B[n], atol=0.02 * d)


# --------------------------------------------------------------------------------------
# Lid
# --------------------------------------------------------------------------------------


def test_lid_is_the_waterplane_section_of_a_tilted_box():
    """The default pontoon at its reference angle (a 6.7 x 6.5 x 1.2 m box pitched by the
    ramp angle θ): the section by z = 0 is the rectangle between the crossings of its
    top and bottom faces, B wide and (z_top(x) and z_bottom(x) = 0) long, computed here
    from the box's corners; the lid covers it exactly, its normals point down and no
    panel is wider than asked."""
    s = Scenario()
    req = scenario_bem_requests(s, make_layout(s))["pontoon"]
    V = req.vertices_W
    R = req.R_WB
    c = req.X_WB[:3, 3]
    n_top = R[:, 2]  # top face normal (z_P) in W; the plane z_P = +h/2 crosses z = 0 at
    h = s.pontoon.height
    x_top = (c + n_top * h / 2) @ n_top / n_top[0]   # n·(x, 0, 0) = n·p_face
    x_bot = (c - n_top * h / 2) @ n_top / n_top[0]
    x_lo, x_hi = sorted((x_top, x_bot))
    x_lo = max(x_lo, V[:, 0].min())
    region = waterplane_section(req)
    assert region.area == pytest.approx((x_hi - x_lo) * s.pontoon.breadth, rel=1e-9)
    assert region.bounds[0] == pytest.approx(x_lo, abs=1e-9)
    assert region.bounds[2] == pytest.approx(x_hi, abs=1e-9)
    lv, lf = lid_panels(region, 0.3)
    tri = np.concatenate([lv[f][[0, k, k + 1]][None] for f in lf for k in range(1, len(f) - 1)])
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert np.all(n[:, 2] < 0)
    assert 0.5 * np.abs(n[:, 2]).sum() == pytest.approx(region.area, rel=1e-9)
    radius = max(np.linalg.norm(lv[f] - lv[f].mean(0), axis=1).max() for f in lf)
    assert radius <= 0.3 + 1e-12


def test_circular_waterline_lid_covers_the_polygon():
    """A sphere's waterline (a 32-gon): cut cells are triangulated, whole ones stay quads;
    the lid's area equals the polygon's and every panel lies inside it."""
    req = BemRequest(name="s", hull=uv_sphere_hull(1.0, 8, 32), X_WB=np.eye(4),
                         p_BoBcm_B=np.zeros(3), rho=1000.0, g=G, depth=math.inf,
                         omegas=(1.0,), directions=(0.0,), max_panel_radius=0.2)
    region = waterplane_section(req)
    assert region.area == pytest.approx(0.5 * 32 * math.sin(2 * math.pi / 32), rel=1e-9)
    lv, lf = lid_panels(region, 0.2)
    sizes = {len(f) for f in lf}
    assert sizes == {3, 4}
    import shapely

    polys = shapely.polygons([lv[f][:, :2] for f in lf if len(f) == 3])
    assert np.all(shapely.covered_by(polys, region.buffer(1e-9)))
    area = sum(shapely.area(shapely.polygons(lv[f][:, :2])) for f in lf)
    assert area == pytest.approx(region.area, rel=1e-9)


# --------------------------------------------------------------------------------------
# Request, key, storage, cache
# --------------------------------------------------------------------------------------


def test_key_ignores_last_bits_and_sees_real_changes():
    r = box_request()
    X = r.X_WB.copy()
    X[2, 3] += 1e-12
    assert box_request(X_WB=X).key == r.key
    X[2, 3] += 1e-3
    assert box_request(X_WB=X).key != r.key
    assert box_request(rho=1000.0).key != r.key
    assert box_request(omegas=(0.8, 1.6, 2.5)).key != r.key
    # The centre of mass is not part of the key: coefficients about another one are the
    # stored ones shifted exactly (test_coefficients_about_another_centre_of_mass...).
    assert box_request(com=(0.3, 0.1, 0.0)).key == r.key
    assert box_request(lid=False).key != r.key


@pytest.mark.parametrize("change,words", [
    (dict(omegas=(1.0, 0.5)), "increasing"),
    (dict(omegas=(0.0, 1.0)), "omegas"),
    (dict(directions=(0.0, 0.0)), "distinct"),
    (dict(depth=-1.0), "depth"),
    (dict(X_WB=np.diag([1.0, 1.0, -1.0, 1.0])), "rigid"),
    (dict(max_panel_radius=0.0), "max_panel_radius"),
])
def test_bad_request_is_refused_in_one_line(change, words):
    with pytest.raises(DrakeLaunchError, match=words) as e:
        box_request(**change)
    assert "\n" not in str(e.value)


def test_a_file_read_again_is_the_file_as_it_is_now(tmp_path):
    """`read_dataset` keeps what it read from a file not modified in the last seconds: a
    second read of the unchanged file gives the same values, as an independent copy
    (changing it changes nothing read later); the file replaced by `write_dataset` with
    other values, or rewritten in place, is read anew."""
    import os
    import shutil
    import time

    def settle(path, age):  # the file's times set `age` seconds into the past
        t = time.time() - age
        os.utime(path, (t, t))

    req = box_request(omegas=(1.0,), directions=(0.0,))
    ds = compute_bem(req)
    p = write_dataset(ds, tmp_path / "a.nc")
    settle(p, 3600)
    _read_kept.cache_clear()
    first = read_dataset(p, req.key)
    assert _read_kept.cache_info().currsize == 1  # kept
    first["added_mass"].values[...] = 0.0  # the caller's copy
    again = read_dataset(p, req.key)
    np.testing.assert_array_equal(again["added_mass"].values, ds["added_mass"].values)
    doubled = ds.copy(deep=True)
    doubled["added_mass"] = 2.0 * ds["added_mass"]
    write_dataset(doubled, p)  # same size, a new file renamed over the old
    settle(p, 3600)
    np.testing.assert_array_equal(read_dataset(p, req.key)["added_mass"].values,
                                  2.0 * ds["added_mass"].values)
    other = write_dataset(ds, tmp_path / "b.nc")
    with open(p, "r+b") as dst, open(other, "rb") as src:  # in place: the same inode
        shutil.copyfileobj(src, dst)
    settle(p, 1800)
    np.testing.assert_array_equal(read_dataset(p, req.key)["added_mass"].values,
                                  ds["added_mass"].values)


def test_storage_round_trip_keeps_complex_values_and_reads_capytaines_files(tmp_path):
    """Our NetCDF3 file round-trips every variable bit for bit (complex ones included),
    Capytaine's own merge reads it, and we read a file Capytaine itself exported."""
    import capytaine as cpt
    import xarray as xr
    from capytaine.io.xarray import merge_complex_values

    req = box_request(omegas=(1.0,), directions=(0.0, 1.0))
    ds = compute_bem(req)
    p = write_dataset(ds, tmp_path / "a.nc")
    back = read_dataset(p, req.key)
    for v in ds.data_vars:
        assert back[v].dtype == ds[v].dtype
        np.testing.assert_array_equal(back[v].values, ds[v].values)
    assert np.iscomplexobj(back["diffraction_force"].values)
    assert back.attrs[KEY_ATTR] == req.key
    with xr.open_dataset(p, engine="scipy") as raw:
        theirs = merge_complex_values(raw.load())
    np.testing.assert_array_equal(theirs["diffraction_force"].values,
                                  ds["diffraction_force"].values)
    cpt.export_dataset(str(tmp_path / "cpt.nc"), ds)
    np.testing.assert_array_equal(
        read_dataset(tmp_path / "cpt.nc")["excitation_force"].values,
        ds["excitation_force"].values)
    assert not [f for f in tmp_path.iterdir() if f.name.startswith(".")]  # no temp left


def test_cache_hit_does_not_solve_again_and_a_foreign_file_is_refused(tmp_path, monkeypatch):
    req = box_request(omegas=(1.0,), directions=(0.0,))
    first = bem_coefficients(req, cache_dir=tmp_path)
    assert first.path == tmp_path / req.file_name

    def no_solve(*a, **k):
        raise AssertionError("solved again")

    monkeypatch.setattr(bem_store, "compute_bem", no_solve)  # where bem_dataset looks
    again = bem_coefficients(req, cache_dir=tmp_path)
    np.testing.assert_array_equal(again.A, first.A)
    # another request's file under this request's name: refused, not used
    other = box_request(omegas=(1.0,), directions=(0.0,), rho=1000.0)
    (tmp_path / other.file_name).write_bytes((tmp_path / req.file_name).read_bytes())
    with pytest.raises(BemCacheError, match="does not match"):
        bem_coefficients(other, cache_dir=tmp_path)
    # a truncated file: a clear error too
    (tmp_path / other.file_name).write_bytes(b"CDF\x02 truncated")
    with pytest.raises(BemCacheError, match="not a readable"):
        bem_coefficients(other, cache_dir=tmp_path)


def test_cache_folder_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "c"))
    assert default_cache_dir() == tmp_path / "c" / "bem"
    monkeypatch.delenv(CACHE_ENV)
    assert default_cache_dir().parts[-2:] == ("drake-launch", "bem")


# --------------------------------------------------------------------------------------
# Shipped files, missing Capytaine
# --------------------------------------------------------------------------------------


def _default_requests():
    s = Scenario()
    return s, scenario_bem_requests(s, make_layout(s))


def test_shipped_files_are_the_default_requests():
    """models/bem/ holds one file per hull of the default scenario, under the name and
    key that the default requests compute today (so a run needs no BEM solve), with the
    request's frequencies, directions and water."""
    s, reqs = _default_requests()
    assert set(reqs) == {"module", "pontoon"}
    for req in reqs.values():
        path = shipped_dir() / req.file_name
        assert path.is_file(), f"{path} missing: regenerate models/bem (README.md there)"
        ds = read_dataset(path, req.key)
        c = coefficients_from_dataset(ds, path)
        np.testing.assert_allclose(c.omega, req.omegas, rtol=1e-12)
        np.testing.assert_allclose(c.directions, req.directions, rtol=1e-12)
        np.testing.assert_allclose(c.X_WB, req.X_WB, atol=1e-12)
        assert (c.rho, c.g, c.depth) == (req.rho, req.g, req.depth)
        assert find_stored(req) == path
        assert path.stat().st_size < 1_000_000
    shipped = {p.name for p in shipped_dir().glob("*.nc")}
    assert shipped == {r.file_name for r in reqs.values()}  # no stale files


@pytest.fixture
def no_capytaine(monkeypatch):
    """`import capytaine` fails, as on an install without the [bem] extra."""
    real = builtins.__import__

    def fake(name, *args, **kwargs):
        if name == "capytaine" or name.startswith("capytaine."):
            raise ImportError("No module named 'capytaine'")
        return real(name, *args, **kwargs)

    for m in [m for m in sys.modules if m == "capytaine" or m.startswith("capytaine.")]:
        monkeypatch.delitem(sys.modules, m)
    monkeypatch.setattr(builtins, "__import__", fake)


def test_shipped_files_read_without_capytaine(no_capytaine):
    _, reqs = _default_requests()
    c = bem_coefficients(reqs["module"])
    assert c.path.parent == shipped_dir()
    assert "capytaine" not in sys.modules


def test_a_solve_without_capytaine_names_the_extra(tmp_path, no_capytaine):
    with pytest.raises(DrakeLaunchError, match=r"pip install 'drake-launch\[bem\]'") as e:
        bem_coefficients(box_request(), cache_dir=tmp_path)
    assert "\n" not in str(e.value)


@pytest.mark.slow
def test_cli_bem_without_capytaine_exits_2_in_one_line(tmp_path):
    """A scenario whose module is not the shipped one needs a solve: without Capytaine
    (blocked in the child interpreter) the command exits 2 with one line naming the
    extra."""
    code = ("import sys; sys.modules['capytaine'] = None; "
            "from drake_launch.cli import main; "
            f"sys.exit(main(['bem', {str(SCENARIO1)!r}, '--set', 'module.length=10', "
            "'--no-progress']))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env={**__import__("os").environ, CACHE_ENV: str(tmp_path)})
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "drake-launch[bem]" in lines[0], p.stderr


@pytest.mark.slow
def test_cli_bem_prints_the_shipped_files_and_the_table(tmp_path):
    p = subprocess.run([sys.executable, "-m", "drake_launch.cli", "bem", str(SCENARIO1),
                        "--no-progress"], capture_output=True, text=True,
                       env={**__import__("os").environ, CACHE_ENV: str(tmp_path)})
    assert p.returncode == 0, p.stderr
    out = p.stdout
    for word in ("module: shipped", "pontoon: shipped", "heave", "pitch", "A_inf"):
        assert word in out
    assert not (tmp_path / "bem").exists()  # nothing solved, nothing cached
    # Scenario 1 keeps the paper's model: the command says its runs do not use these.
    assert "module.hydrodynamic_model and pontoon.hydrodynamic_model = paper" in p.stderr


# --------------------------------------------------------------------------------------
# The default module's heave from the shipped coefficients
# --------------------------------------------------------------------------------------


def test_module_heave_natural_frequency_from_the_shipped_data():
    """ω_n from ω² (M + A33(ω)) = C33, C33 = ρ g L B (the waterplane of the 12.3 x 5.65 m
    box; `heave_pitch_stiffness` gives it from the exact hydrostatics), damping ratio
    ζ = B33 / (2 ω_n (M + A33)). A Capytaine solve of the same box
    without a lid: A33 ≈ 1.24e5 kg, T ≈ 3.08 s, ζ ≈ 0.2. Measured with the lid and the
    shipped mesh: see the asserted values (periods within 2 %, A33 within 3 %, ζ within
    10 % of that solve's, which had a coarser 504-panel mesh)."""
    s, reqs = _default_requests()
    c = bem_coefficients(reqs["module"])
    C33 = RHO * G * s.module.length * s.module.breadth
    assert heave_pitch_stiffness(reqs["module"])[0] == pytest.approx(C33, rel=1e-6)
    wn, a33, b33, zeta = natural_frequency(c, HEAVE, s.module.mass, C33)
    assert 2 * math.pi / wn == pytest.approx(3.08, rel=0.02)
    assert a33 == pytest.approx(1.24e5, rel=0.03)
    assert zeta == pytest.approx(0.2, rel=0.10)
    # the identity it came from, and damping that has decayed at the top frequency
    assert wn**2 * (s.module.mass + a33) == pytest.approx(C33, rel=1e-9)
    b = c.B[:, HEAVE, HEAVE]
    assert b[-1] < 0.08 * b.max()
