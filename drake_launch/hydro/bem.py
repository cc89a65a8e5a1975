"""BEM hydrodynamic coefficients of a hull at its reference floating state (Capytaine).

Linear potential flow about a hull held at its reference pose X_WB (still water z_W = 0),
solved with Capytaine (Ancellin & Dias 2019, https://github.com/capytaine/capytaine):

- radiation of the six rigid-body dofs at every requested angular frequency ω, and at
  ω = 0 and ω = ∞ (A0 and A∞): the radiation force on dof i is
  F_i = −A_ij(ω) ẍ_j − B_ij(ω) ẋ_j;
- diffraction (scattering of the incident wave by the fixed hull) and Froude–Krylov force
  for every requested wave direction β.

Conventions (CONVENTIONS.md, and Capytaine's docs/user_manual/conventions.rst).

- Capytaine works in the frame of the mesh. Here the mesh is the hull placed at X_WB, so
  Capytaine's frame is W (x aft, z up, origin on still water), and its dofs are in naval
  order (surge, sway, heave, roll, pitch, yaw) along/about the W axes, rotations about the
  rotation centre p_WoBcm_W = X_WB p_BoBcm_B (the body's centre of mass).
- :func:`coefficients_from_dataset` returns everything about the centre of mass in BODY
  axes B and in Drake's spatial order [roll, pitch, yaw; surge, sway, heave]: with
  T = blockdiag(R_WB, R_WB) (x_W = T x_B for both the rotation and the translation part),
  A_B = Tᵀ P A_W Pᵀ T and F_B = Tᵀ P F_W, where P reorders naval to Drake.
- Time: Capytaine's complex amplitudes are x(t) = Re(X e^{−iωt}) (conventions.rst "Time
  dependency"; bem/airy_waves.py: p = iωρΦ). Its incident wave of unit amplitude
  (bem/airy_waves.py, Φ0 = −i g/ω e^{kz} e^{ik(x cos β + y sin β)}) has the elevation
  η = Re(e^{i(k·x − ωt)}) = cos(k·x − ωt), k = k (cos β, sin β, 0): it travels along
  (cos β, sin β, 0), exactly the drake-launch β of CONVENTIONS.md (no conversion). So for
  a component ζ = a cos(k·x − ωt + φ) (x in W) the force is
      F(t) = Re(a e^{iφ} F̂ e^{−iωt}),
  with F̂ the stored force per unit amplitude, its phase referenced at the origin of W
  (where that component's crest passes at t = φ/ω). A body moved horizontally by Δ_W
  from its reference pose sees the wave phase-shifted: F̂ e^{i k·Δ}.

Mesh. The hull (a closed :class:`HullMesh`) is placed at X_WB, every triangle is split
into n² similar ones so that no panel's radius (Capytaine's ``faces_radiuses``: centre to
farthest vertex) exceeds ``max_panel_radius``, and Capytaine clips it at z = 0 (and at the
sea floor). Capytaine needs radius ≤ λ/8 at the shortest wavelength λ
(``problems_checks._check_wavelength_and_mesh_resolution``): :func:`panel_radius_for`
gives that bound for the top frequency. The lid (irregular-frequency removal, Capytaine's
``lid_mesh``; BEM_NOTES.md) is the actual waterplane section: the hull's section by
z = 0 (trimesh), as polygons (shapely), covered by a square grid of cells of the same
radius clipped to the section (cut cells triangulated), normals down.

Frequencies of the scenario requests. ω = 0.1, 0.2, …, 5.0 rad/s (plus 0 and ∞), waves
every 15°. The radiation fit needs B(ω) until it has decayed: for the default module
B33 peaks at 1.465e5 kg/s near 1.7 rad/s and 5.3 % of that is left at 5 rad/s (pitch
4.6 %, roll 4.3 %); surge, sway and yaw radiate from the vertical walls of a 0.61 m
draught and decay much more slowly (~72 % of their peaks at 5 rad/s), so a fit has to
extrapolate those tails. Going higher is costly: panels shrink as 1/ω², the dense BEM
system's cost grows as (number of panels)^2.5-3. The hull panels are sized for 6 rad/s
(`DEFAULT_MESH_OMEGA`), the lid for 5 rad/s.

Storage. Capytaine's own xarray Dataset (``assemble_dataset``), written as NetCDF3 with
xarray's scipy engine (scipy is a core dependency; NetCDF4/HDF5 engines are not needed).
NetCDF has no complex type: complex variables get a leading ``complex`` dimension
['re', 'im'], the layout of ``capytaine.io.xarray.separate_complex_values`` (so Capytaine
reads the files too), written here in plain xarray so that reading a stored file needs
neither Capytaine nor its compiled Green function: importing ``capytaine.io.xarray``
imports the whole of Capytaine.

Cache. A file is named ``<name>-<key[:16]>.nc`` with key the SHA-256 of the request's
content (:attr:`BemRequest.key`), stored in the file's attributes. Lookup order: the
shipped files (``models/bem/``, package data of ``drake_launch_models``), then the cache
folder (``$DRAKE_LAUNCH_CACHE/bem`` if that variable is set, else the user's cache folder,
e.g. ~/.cache/drake-launch/bem), else Capytaine solves and the result is written
atomically to the cache folder. A file whose stored key differs from its request's is
refused (:class:`BemCacheError`).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from drake_launch.errors import DrakeLaunchError
from drake_launch.geometry.hull import HullMesh

#: What to install for a BEM solve (the ``bem`` extra of pyproject.toml).
BEM_EXTRA_HINT = "pip install 'drake-launch[bem]'"

#: Capytaine's rigid-body dof names, naval order.
NAVAL_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: drake[i] = naval[NAVAL_TO_DRAKE[i]] (the same permutation as hydro.reference).
NAVAL_TO_DRAKE = np.array([3, 4, 5, 0, 1, 2])
#: Index of each dof in Drake's spatial order.
ROLL, PITCH, YAW, SURGE, SWAY, HEAVE = range(6)

#: Version of the key's content; bump it when the key or the stored layout changes.
KEY_VERSION = 2
#: Attribute names written into every stored Dataset.
KEY_ATTR = "drake_launch_bem_key"
#: Folder (in `models/`) of the precomputed files of the default scenario.
SHIPPED_SUBDIR = "bem"
#: Environment variable naming the drake-launch cache root (BEM files go to its `bem/`).
CACHE_ENV = "DRAKE_LAUNCH_CACHE"
#: NetCDF engine: xarray's scipy backend (NetCDF3), always present with scipy.
NETCDF_ENGINE = "scipy"

#: Default frequency grid of the scenario requests [rad/s] (see `scenario_bem_requests`).
DEFAULT_OMEGA_STEP = 0.1
DEFAULT_OMEGA_MAX = 5.0
#: The hull panels are sized for this frequency (radius λ/8 there, λ/5.6 at ω_max): at
#: radius λ/8 the damping in the tail came out ~25 % high (module, B33 at 5 rad/s:
#: 9.4e3 with λ(5)/8 panels, 7.5e3 with λ(6)/8 ones), because the panels that matter
#: there sit at Capytaine's resolution limit.
DEFAULT_MESH_OMEGA = 6.0
#: Default wave directions [rad]: every 15°.
DEFAULT_DIRECTIONS = tuple(np.radians(np.arange(0.0, 360.0, 15.0)).tolist())


class BemCacheError(DrakeLaunchError):
    """A stored BEM file does not belong to the request that looked it up, or is unreadable."""


# --------------------------------------------------------------------------------------
# The request
# --------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, eq=False)
class BemRequest:
    """One BEM problem set: a hull at its reference pose and what to solve.

    Attributes:
        name: label (file names, messages, the Capytaine body name).
        hull: closed hull, vertices in its body frame B [m].
        X_WB: (4, 4) reference pose of B in W (still water surface z_W = 0).
        p_BoBcm_B: (3,) centre of mass in B [m]: the rotation centre of the dofs and the
            point about which every coefficient is given.
        rho: water density [kg/m³].
        g: gravity [m/s²].
        depth: water depth [m]; ``math.inf`` = deep water.
        omegas: angular frequencies [rad/s], finite, > 0, increasing (ω = 0 and ∞ are
            always added for the radiation problems).
        directions: wave propagation directions β [rad] (CONVENTIONS.md), distinct.
        max_panel_radius: largest panel radius of the immersed hull's BEM mesh [m].
        lid: add the waterplane lid (irregular-frequency removal).
        lid_panel_radius: largest panel radius of the lid [m]; None = max_panel_radius.
    """

    name: str
    hull: HullMesh
    X_WB: np.ndarray
    p_BoBcm_B: np.ndarray
    rho: float
    g: float
    depth: float
    omegas: tuple
    directions: tuple
    max_panel_radius: float
    lid: bool = True
    lid_panel_radius: float | None = None

    def __post_init__(self):
        X = np.array(self.X_WB, dtype=float)
        p = np.array(self.p_BoBcm_B, dtype=float).reshape(-1)
        w = np.array(self.omegas, dtype=float).reshape(-1)
        b = np.array(self.directions, dtype=float).reshape(-1)
        where = f"BEM request '{self.name}'"
        if X.shape != (4, 4) or not np.all(np.isfinite(X)):
            raise DrakeLaunchError(f"{where}: X_WB must be a finite 4x4 pose")
        R = X[:3, :3]
        if (np.abs(R.T @ R - np.eye(3)).max() > 1e-9 or np.linalg.det(R) < 0
                or np.abs(X[3] - [0, 0, 0, 1]).max() > 0):
            raise DrakeLaunchError(f"{where}: X_WB is not a rigid transform")
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise DrakeLaunchError(f"{where}: p_BoBcm_B must be 3 finite numbers")
        if not (self.rho > 0 and math.isfinite(self.rho)):
            raise DrakeLaunchError(f"{where}: rho must be positive, got {self.rho}")
        if not (self.g > 0 and math.isfinite(self.g)):
            raise DrakeLaunchError(f"{where}: g must be positive, got {self.g}")
        if not self.depth > 0:
            raise DrakeLaunchError(f"{where}: depth must be > 0 (math.inf = deep), "
                                   f"got {self.depth}")
        if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0) or np.any(
                np.diff(w) <= 0):
            raise DrakeLaunchError(f"{where}: omegas must be finite, > 0 and increasing")
        if b.size == 0 or not np.all(np.isfinite(b)) or np.unique(b).size != b.size:
            raise DrakeLaunchError(f"{where}: directions must be finite and distinct")
        if not (self.max_panel_radius > 0 and math.isfinite(self.max_panel_radius)):
            raise DrakeLaunchError(f"{where}: max_panel_radius must be positive")
        lid_r = self.max_panel_radius if self.lid_panel_radius is None else \
            self.lid_panel_radius
        if not (lid_r > 0 and math.isfinite(lid_r)):
            raise DrakeLaunchError(f"{where}: lid_panel_radius must be positive")
        object.__setattr__(self, "lid_panel_radius", float(lid_r))
        X.setflags(write=False)
        p.setflags(write=False)
        object.__setattr__(self, "X_WB", X)
        object.__setattr__(self, "p_BoBcm_B", p)
        object.__setattr__(self, "omegas", tuple(w.tolist()))
        object.__setattr__(self, "directions", tuple(b.tolist()))
        object.__setattr__(self, "rho", float(self.rho))
        object.__setattr__(self, "g", float(self.g))
        object.__setattr__(self, "depth", float(self.depth))
        object.__setattr__(self, "max_panel_radius", float(self.max_panel_radius))
        object.__setattr__(self, "lid", bool(self.lid))

    @property
    def R_WB(self) -> np.ndarray:
        return self.X_WB[:3, :3]

    @property
    def vertices_W(self) -> np.ndarray:
        """(nv, 3) hull vertices at the reference pose, p_WoV_W [m]."""
        return self.hull.vertices_B @ self.R_WB.T + self.X_WB[:3, 3]

    @property
    def p_WoBcm_W(self) -> np.ndarray:
        """(3,) rotation centre (centre of mass) in W [m]."""
        return self.R_WB @ self.p_BoBcm_B + self.X_WB[:3, 3]

    @property
    def key(self) -> str:
        """SHA-256 (hex) of what determines the stored coefficients: the hull's vertices at
        the reference pose (µm), its faces, R_WB, ρ, g, depth, frequencies, directions and
        the mesh settings. Not the rotation centre: coefficients about another centre of
        mass are the stored ones shifted exactly (`shift_coefficients`), so a module
        loaded differently (at the same draught) reuses the file. Floats are rounded to a
        fixed grid first, so that the last-bit differences of another platform's
        equilibrium solve leave the key (and the shipped files) valid. The Capytaine
        version is not part of it (it is stored as an attribute)."""
        return _digest(self._key_items())

    def _key_items(self):
        q = _quantize
        return [
            ("key_version", np.array([KEY_VERSION])),
            ("vertices_W", q(self.vertices_W, 1e-6)),
            ("faces", np.asarray(self.hull.faces, dtype=np.int64)),
            ("R_WB", q(self.R_WB, 1e-9)),
            ("rho", q(self.rho, 1e-6)),
            ("g", q(self.g, 1e-9)),
            ("depth", np.array([-1]) if math.isinf(self.depth) else q(self.depth, 1e-6)),
            ("omegas", q(self.omegas, 1e-9)),
            ("directions", q(self.directions, 1e-9)),
            ("max_panel_radius", q(self.max_panel_radius, 1e-6)),
            ("lid", np.array([int(self.lid)])),
            ("lid_panel_radius", q(self.lid_panel_radius, 1e-6)),
        ]

    @property
    def file_name(self) -> str:
        safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in self.name)
        return f"{safe}-{self.key[:16]}.nc"


def _quantize(x, step: float) -> np.ndarray:
    """Integers round(x / step) (int64); −0.0 and 0.0 give the same integer."""
    return np.rint(np.asarray(x, dtype=float) / step).astype(np.int64)


def _digest(items) -> str:
    h = hashlib.sha256()
    for label, arr in items:
        a = np.ascontiguousarray(arr, dtype="<i8")
        h.update(label.encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def wavelength(omega: float, g: float, depth: float) -> float:
    """Wavelength λ = 2π/k [m] of the linear dispersion ω² = g k tanh(k h) (deep: k = ω²/g)."""
    from scipy.optimize import brentq

    k_deep = omega**2 / g
    if math.isinf(depth) or k_deep * depth > 20.0:
        return 2.0 * math.pi / k_deep
    k = brentq(lambda k: g * k * math.tanh(k * depth) - omega**2, 1e-12,
               max(k_deep, omega / math.sqrt(g * depth)) * 2.0 + 1.0)
    return 2.0 * math.pi / k


def panel_radius_for(omega_max: float, g: float, depth: float = math.inf) -> float:
    """Largest panel radius [m] Capytaine accepts at ω_max: λ(ω_max) / 8."""
    return wavelength(omega_max, g, depth) / 8.0


# --------------------------------------------------------------------------------------
# Mesh
# --------------------------------------------------------------------------------------


def _triangle_radius(tri: np.ndarray) -> np.ndarray:
    """(n,) distance from each triangle's centroid to its farthest corner [m]."""
    c = tri.mean(axis=1, keepdims=True)
    return np.linalg.norm(tri - c, axis=2).max(axis=1)


def split_triangles(tri: np.ndarray, max_radius: float) -> np.ndarray:
    """Split each triangle (n, 3, 3) into n_f² similar triangles, n_f = ⌈r_f / r_max⌉
    (r = centroid to farthest corner, which scales as 1/n_f), keeping the winding.

    Hand-written because trimesh's ``subdivide_to_size`` halves every edge (panel count
    ×4 per level), which overshoots the panel size a frequency needs by up to 2×; the
    per-face integer split tracks it. Faces split differently meet with hanging nodes,
    which a constant-panel BEM does not mind.
    """
    if len(tri) == 0:
        return tri
    n_f = np.maximum(1, np.ceil(_triangle_radius(tri) / max_radius - 1e-9)).astype(int)
    out = []
    for n in np.unique(n_f):
        t = tri[n_f == n]
        a, e1, e2 = t[:, 0], t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
        i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        up = (i + j) <= n - 1
        dn = (i + j) <= n - 2
        iu, ju = i[up], j[up]
        idn, jdn = i[dn], j[dn]
        # "up" triangles (i,j) (i+1,j) (i,j+1); "down" (i+1,j) (i+1,j+1) (i,j+1)
        bu = np.stack([np.stack([iu, ju], 1), np.stack([iu + 1, ju], 1),
                       np.stack([iu, ju + 1], 1)], 1) / n
        bd = np.stack([np.stack([idn + 1, jdn], 1), np.stack([idn + 1, jdn + 1], 1),
                       np.stack([idn, jdn + 1], 1)], 1) / n
        bary = np.concatenate([bu, bd])  # (m, 3, 2)
        pts = (a[:, None, None, :] + bary[None, ..., 0:1] * e1[:, None, None, :]
               + bary[None, ..., 1:2] * e2[:, None, None, :])
        out.append(pts.reshape(-1, 3, 3))
    return np.concatenate(out)


def _snap_points(p: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """``p`` (..., 2) with points closer than ``tol`` [m] replaced by one representative
    (clusters from scipy's cKDTree pairs and connected components). The two faces that
    share a cut edge compute its crossing point separately, a few ulps apart, and shapely's
    polygonize joins only exactly equal end points."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    flat = p.reshape(-1, 2)
    pairs = cKDTree(flat).query_pairs(tol, output_type="ndarray")
    n = flat.shape[0]
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    first = np.full(label.max() + 1, -1)
    first[label[::-1]] = np.arange(n)[::-1]  # smallest index of each cluster
    return flat[first[label]].reshape(p.shape)


def pair_quads(vertices: np.ndarray, faces: np.ndarray):
    """(quads (q, 4, 3), triangles (t, 3, 3)): pairs of coplanar triangles that share the
    longest edge of both (a quad split along its diagonal, as in the generated box hulls)
    joined back into quads, the rest left as triangles; windings kept.

    Hand-written (no library in our dependencies recombines triangles; gmsh would): a quad
    panel of radius r covers 2 r² against 0.9 r² for a right triangle, so at a given
    frequency limit the BEM system is half the size (a quarter of the factorisation
    cost). The two triangles' largest angles face the shared longest edge, so the joined
    quad is convex.
    """
    import trimesh

    mesh = trimesh.Trimesh(vertices, faces, process=False)
    tri = vertices[faces]
    if len(mesh.face_adjacency) == 0:
        return np.zeros((0, 4, 3)), tri
    adj = mesh.face_adjacency
    edges = mesh.face_adjacency_edges
    flat = mesh.face_adjacency_angles < 1e-9
    elen = np.linalg.norm(tri - np.roll(tri, -1, axis=1), axis=2)  # edge k: corner k → k+1
    shared_len = np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1)
    longest = ((shared_len >= elen[adj[:, 0]].max(axis=1) * (1 - 1e-12))
               & (shared_len >= elen[adj[:, 1]].max(axis=1) * (1 - 1e-12)))
    used = np.zeros(len(faces), bool)
    quads = []
    for k in np.flatnonzero(flat & longest):
        i, j = adj[k]
        if used[i] or used[j]:
            continue
        used[i] = used[j] = True
        fi, fj = faces[i], faces[j]
        ui = int(np.setdiff1d(fi, edges[k])[0])
        uj = int(np.setdiff1d(fj, edges[k])[0])
        r = int(np.flatnonzero(fi == ui)[0])
        _, p, q = np.roll(fi, -r)  # triangle i = (u_i, p, q); its partner runs q → p
        quads.append([ui, p, uj, q])
    quads = vertices[np.asarray(quads, dtype=np.int64).reshape(-1, 4)]
    return quads, tri[~used]


def split_quads(quads: np.ndarray, max_radius: float) -> np.ndarray:
    """Split each planar quad (q, 4, 3) bilinearly into n_u × n_v quads of sides at most
    √2 r (radius, half the diagonal, at most r for a rectangle), keeping the winding."""
    if len(quads) == 0:
        return quads
    a = math.sqrt(2.0) * max_radius
    lu = np.maximum(np.linalg.norm(quads[:, 1] - quads[:, 0], axis=1),
                    np.linalg.norm(quads[:, 2] - quads[:, 3], axis=1))
    lv = np.maximum(np.linalg.norm(quads[:, 3] - quads[:, 0], axis=1),
                    np.linalg.norm(quads[:, 2] - quads[:, 1], axis=1))
    nu = np.maximum(1, np.ceil(lu / a - 1e-9)).astype(int)
    nv = np.maximum(1, np.ceil(lv / a - 1e-9)).astype(int)
    out = []
    for m, n in np.unique(np.stack([nu, nv], axis=1), axis=0):
        Q = quads[(nu == m) & (nv == n)]
        i, j = np.meshgrid(np.arange(m), np.arange(n), indexing="ij")
        i, j = i.ravel(), j.ravel()
        s = np.stack([i, i + 1, i + 1, i], 1) / m  # corners of sub-quad (i, j)
        t = np.stack([j, j, j + 1, j + 1], 1) / n
        w = np.stack([(1 - s) * (1 - t), s * (1 - t), s * t, (1 - s) * t], -1)  # (k, 4, 4)
        out.append(np.einsum("kcv,qvx->qkcx", w, Q).reshape(-1, 4, 3))
    return np.concatenate(out)


def waterplane_section(request: BemRequest):
    """The hull's section by z_W = 0 at the reference pose as a shapely (Multi)Polygon in
    (x_W, y_W), or None if the hull does not cross the surface. Even–odd rule over the
    section's closed rings, so an opening (a moonpool) is a hole."""
    import shapely
    import shapely.ops
    import trimesh

    mesh = trimesh.Trimesh(request.vertices_W, request.hull.faces, process=False)
    segs = trimesh.intersections.mesh_plane(mesh, [0.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    if len(segs) == 0:
        return None
    lines = shapely.linestrings(_snap_points(np.asarray(segs)[:, :, :2]))
    polys = list(shapely.get_parts(shapely.polygonize(lines)))
    if not polys:
        return None
    region = polys[0]
    for p in polys[1:]:
        region = region.symmetric_difference(p)
    return None if region.is_empty or region.area <= 0 else region


def lid_panels(region, max_radius: float):
    """(vertices (nv, 3), faces list) of a lid at z = 0 over ``region``: square cells of
    radius ``max_radius`` (side √2 r) on a grid fitted to the region's bounds, cut to it;
    whole cells stay quads, cut ones are triangulated (constrained Delaunay). Normals
    point down (−z), as Capytaine's lid wants."""
    import shapely

    a = math.sqrt(2.0) * max_radius
    x0, y0, x1, y1 = region.bounds
    nx = max(1, math.ceil((x1 - x0) / a - 1e-9))
    ny = max(1, math.ceil((y1 - y0) / a - 1e-9))
    xs, ys = np.linspace(x0, x1, nx + 1), np.linspace(y0, y1, ny + 1)
    X0, Y0 = np.meshgrid(xs[:-1], ys[:-1], indexing="ij")
    X1, Y1 = np.meshgrid(xs[1:], ys[1:], indexing="ij")
    cells = shapely.box(X0.ravel(), Y0.ravel(), X1.ravel(), Y1.ravel())
    cell_area = shapely.area(cells)
    pieces = shapely.intersection(cells, region)
    area = shapely.area(pieces)
    keep = area > 1e-6 * cell_area
    whole = keep & (np.abs(area - cell_area) <= 1e-9 * cell_area)
    polys = [cells[whole]]
    for p in pieces[keep & ~whole]:
        polys.append(np.asarray(shapely.get_parts(shapely.constrained_delaunay_triangles(p))))
    polys = shapely.orient_polygons(np.concatenate(polys))  # exteriors counter-clockwise
    verts, faces = [], []
    n = 0
    for p in polys:
        xy = np.asarray(p.exterior.coords)[:-1][::-1]  # clockwise seen from above: normal −z
        verts.append(np.column_stack([xy, np.zeros(len(xy))]))
        faces.append(list(range(n, n + len(xy))))
        n += len(xy)
    return np.concatenate(verts), faces


def _import_capytaine():
    try:
        import capytaine
        import shapely

        if not hasattr(shapely, "constrained_delaunay_triangles"):
            raise ImportError(f"shapely {shapely.__version__} < 2.1")
    except ImportError as exc:
        raise DrakeLaunchError(
            f"a BEM solve needs Capytaine and shapely >= 2.1 ({exc}); install the extra: "
            f"{BEM_EXTRA_HINT}") from None
    return capytaine


def capytaine_body(request: BemRequest):
    """The Capytaine FloatingBody of a request: immersed hull mesh in W (refined to the
    panel radius), lid, rigid-body dofs about the centre of mass."""
    cpt = _import_capytaine()
    quads, tri = pair_quads(request.vertices_W, np.asarray(request.hull.faces))
    r_target = request.max_panel_radius
    for _ in range(8):
        fq, ft = split_quads(quads, r_target), split_triangles(tri, r_target)
        n4 = 4 * len(fq)
        faces = ([list(range(4 * k, 4 * k + 4)) for k in range(len(fq))]
                 + [list(range(n4 + 3 * k, n4 + 3 * k + 3)) for k in range(len(ft))])
        mesh = cpt.Mesh(vertices=np.concatenate([fq.reshape(-1, 3), ft.reshape(-1, 3)]),
                        faces=faces, name=f"{request.name}_hull", auto_check=False)
        depth = None if math.isinf(request.depth) else request.depth
        mesh = mesh.immersed_part(water_depth=depth)
        # Cut panels at the waterline can be a little wider than the triangle they come
        # from (centre moved): refine further until Capytaine's own radius is within.
        if mesh.nb_faces == 0 or mesh.faces_radiuses.max() <= request.max_panel_radius:
            break
        r_target *= 0.9
    if mesh.nb_faces == 0:
        raise DrakeLaunchError(f"BEM request '{request.name}': the hull is dry at its "
                               "reference pose (nothing below z = 0)")
    if request.depth < math.inf and request.vertices_W[:, 2].min() < -request.depth:
        raise DrakeLaunchError(f"BEM request '{request.name}': the hull reaches below the "
                               f"sea floor (depth {request.depth:g} m)")
    lid = None
    if request.lid:
        region = waterplane_section(request)
        z = request.vertices_W[:, 2]
        if region is None and z.min() < 0.0 < z.max():
            raise DrakeLaunchError(f"BEM request '{request.name}': the hull crosses the "
                                   "surface but its section by z = 0 is not a closed "
                                   "polygon (faces lying on the waterline?); cannot make "
                                   "the lid (lid=False to go without)")
        if region is not None:
            lv, lf = lid_panels(region, request.lid_panel_radius)
            lid = cpt.Mesh(vertices=lv, faces=lf, name=f"{request.name}_lid",
                           auto_check=False)
    c = request.p_WoBcm_W
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid,
                            dofs=cpt.rigid_body_dofs(rotation_center=c),
                            center_of_mass=c, name=request.name)


# --------------------------------------------------------------------------------------
# Solve
# --------------------------------------------------------------------------------------


def compute_bem(request: BemRequest, progress: bool = False):
    """Solve the request with Capytaine (direct BIE, Delhommeau Green function): radiation
    of the 6 dofs at ω = 0, every requested ω and ω = ∞, diffraction at every requested
    (ω, β). Returns Capytaine's Dataset (``assemble_dataset``) with the request's
    description and key in its attributes.

    The problems are solved one frequency after another so that Capytaine's engine reuses
    its influence matrices and their LU factors across the 6 + n_β right-hand sides of
    each frequency. The direct method is Capytaine's more accurate one
    (docs/user_manual/accuracy.rst) at the same cost.
    """
    cpt = _import_capytaine()
    from tqdm import tqdm

    body = capytaine_body(request)
    depth = request.depth
    env = dict(water_depth=depth, rho=request.rho, g=request.g)
    problems = []
    for w in (0.0, *request.omegas, math.inf):
        problems += [cpt.RadiationProblem(body=body, radiating_dof=d, omega=w, **env)
                     for d in NAVAL_DOFS]
        if 0.0 < w < math.inf:
            problems += [cpt.DiffractionProblem(body=body, omega=w, wave_direction=b, **env)
                         for b in request.directions]
    solver = cpt.BEMSolver(method="direct")
    t0 = time.perf_counter()
    results = [solver.solve(pb, keep_details=False)
               for pb in tqdm(problems, desc=f"BEM {request.name}", unit="problem",
                              disable=not progress, leave=False)]
    wall = time.perf_counter() - t0
    ds = cpt.assemble_dataset(results, hydrostatics=False)
    n_lid = 0 if body.lid_mesh is None else body.lid_mesh.nb_faces
    ds.attrs.update({
        KEY_ATTR: request.key,
        "drake_launch_key_version": KEY_VERSION,
        "body_name": request.name,
        "hull_source": request.hull.source,
        "X_WB": request.X_WB.reshape(-1).astype(float),
        "p_BoBcm_B": request.p_BoBcm_B.astype(float),
        "rotation_center_W": request.p_WoBcm_W.astype(float),
        "water_density": request.rho,
        "gravity": request.g,
        "water_depth_m": request.depth,
        "max_panel_radius": request.max_panel_radius,
        "lid": int(request.lid),
        "lid_panel_radius": request.lid_panel_radius,
        "hull_panels": int(body.mesh.nb_faces),
        "lid_panels": int(n_lid),
        "largest_panel_radius": float(body.mesh_including_lid.faces_radiuses.max()),
        "bem_method": "direct",
        "bem_problems": len(problems),
        "bem_wall_time_s": wall,
        "frame": "W (mesh frame = world at the reference pose); naval dof order; rotations "
                 "about rotation_center_W",
        "phase_convention": "x(t) = Re(X exp(-i omega t)); unit incident wave "
                            "eta = cos(k.x - omega t), k along (cos beta, sin beta), phase "
                            "referenced at the origin of W",
    })
    return ds


# --------------------------------------------------------------------------------------
# Storage (NetCDF3, plain xarray)
# --------------------------------------------------------------------------------------


def separate_complex(ds):
    """Complex variables → real with a leading ``complex`` dimension ['re', 'im']: the
    layout of ``capytaine.io.xarray.separate_complex_values``, in plain xarray."""
    import xarray as xr

    out = ds.copy()
    for name in list(out.data_vars):
        da = out[name]
        if np.iscomplexobj(da.values):
            out[name] = xr.concat([da.real, da.imag], dim="complex").transpose(
                "complex", *da.dims)
    if any("complex" in out[v].dims for v in out.data_vars):
        out = out.assign_coords(complex=["re", "im"])
    return out


def merge_complex(ds):
    """Inverse of :func:`separate_complex` (also reads Capytaine's own NetCDF files)."""
    if "complex" not in ds.dims:
        return ds
    out = ds.copy()
    for name in list(out.data_vars):
        da = out[name]
        if "complex" in da.dims:
            out[name] = da.sel(complex="re", drop=True) + 1j * da.sel(complex="im", drop=True)
    return out.drop_vars("complex")


def _netcdf_ready(ds):
    """Separate complex values and make the dof labels plain strings (Capytaine's own
    workaround, io/xarray.py ``save_dataset_as_netcdf``: they are pandas categoricals)."""
    out = separate_complex(ds)
    for c in ("radiating_dof", "influenced_dof"):
        if c in out.coords:
            out = out.assign_coords({c: np.asarray(out[c].values).astype(str)})
    attrs = {}
    for k, v in out.attrs.items():  # NetCDF3 attributes: numbers, strings, 1-D arrays
        if isinstance(v, (bool, np.bool_)):
            v = int(v)
        attrs[k] = v
    out.attrs = attrs
    return out


def write_dataset(ds, path) -> Path:
    """Write ``ds`` (complex values allowed) to ``path`` atomically: temporary file in the
    same folder, then ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        _netcdf_ready(ds).to_netcdf(tmp, engine=NETCDF_ENGINE, format="NETCDF3_64BIT")
        os.chmod(tmp, 0o644)  # mkstemp makes it private; a cache or shipped file is not
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


READ_MEMO_SETTLE = 2.0  # [s] a file modified more recently than this is always read


def read_dataset(path, expected_key: str | None = None):
    """Read a stored Dataset (complex values merged, fully loaded, file closed). With
    ``expected_key``, a file whose stored key differs is refused. A file read before and
    unchanged since is not read again (a deep copy of what was read is returned)."""
    path = Path(path)
    try:
        st = path.stat()
    except OSError:
        st = None
    if st is None or time.time() - st.st_mtime < READ_MEMO_SETTLE:
        return _read_dataset(path, expected_key)  # changed moments ago: times tick coarsely
    return _read_kept(str(path.resolve()), st.st_ino, st.st_mtime_ns, st.st_ctime_ns,
                      st.st_size, expected_key, str(path)).copy(deep=True)


@functools.lru_cache(maxsize=16)
def _read_kept(path: str, ino: int, mtime_ns: int, ctime_ns: int, size: int,
               expected_key: str | None, shown: str):
    """`_read_dataset`, kept by the file's resolved path, inode, times and size and the key
    asked for (as `geometry.hull` keeps meshes): a sweep's worker reads the same files for
    launch after launch (~0.06 s each). A file rewritten in place has new times, one
    replaced (`write_dataset` renames a temporary file over it) a new inode: either is
    read again."""
    return _read_dataset(Path(shown), expected_key)


def _read_dataset(path: Path, expected_key: str | None):
    """`read_dataset`, from the file."""
    import xarray as xr

    try:
        with xr.open_dataset(path, engine=NETCDF_ENGINE) as f:
            ds = f.load()
    except Exception as exc:  # unreadable or truncated file
        raise BemCacheError(f"{path}: not a readable BEM dataset ({exc})") from None
    ds = merge_complex(ds)
    for c in ("radiating_dof", "influenced_dof"):
        if c in ds.coords:
            ds = ds.assign_coords({c: np.asarray(ds[c].values).astype(str)})
    if expected_key is not None:
        stored = ds.attrs.get(KEY_ATTR)
        if stored != expected_key:
            raise BemCacheError(
                f"{path}: stored key {str(stored)[:16]}... does not match the request's "
                f"{expected_key[:16]}... (a different hull, pose, water or mesh); delete "
                "the file or recompute")
    return ds


# --------------------------------------------------------------------------------------
# Coefficients in the project's convention
# --------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, eq=False)
class BemCoefficients:
    """BEM coefficients of one hull about its centre of mass, BODY axes B, Drake spatial
    order [roll, pitch, yaw; surge, sway, heave] (units kg, kg m, kg m² for A; per second
    for B; N, N m per metre of wave amplitude for the forces).

    Attributes:
        name: the hull.
        omega: (n,) angular frequencies [rad/s] (finite, > 0).
        wavenumber: (n,) k(ω) [1/m] of the request's depth.
        A, B: (n, 6, 6) added mass and radiation damping: F_rad,B = −A v̇_B − B v_B
            with v_B = [ω_WB_B; v_WBcm_B] (the body's spatial velocity in B at Bcm).
        A_inf, A_0: (6, 6) added mass at ω = ∞ and ω = 0.
        directions: (m,) wave propagation directions β [rad] (CONVENTIONS.md).
        F_diffraction, F_froude_krylov: (m, n, 6) complex, [m_Bcm_B; f_B] per unit wave
            amplitude; for ζ = a cos(k·x − ωt + φ) the force is Re(a e^{iφ} F̂ e^{−iωt}),
            phase referenced at the origin of W (module docstring).
        X_WB: (4, 4) the reference pose; p_BoBcm_B: (3,) the centre of mass in B.
        rho, g, depth: the water.
        key: the request's key; path: the file they were read from (None if not stored).
        capytaine_version: the Capytaine that computed them.
        hull_panels, lid_panels: the BEM mesh; wall_time_s: the solve's wall-clock time.
    """

    name: str
    omega: np.ndarray
    wavenumber: np.ndarray
    A: np.ndarray
    B: np.ndarray
    A_inf: np.ndarray
    A_0: np.ndarray
    directions: np.ndarray
    F_diffraction: np.ndarray
    F_froude_krylov: np.ndarray
    X_WB: np.ndarray
    p_BoBcm_B: np.ndarray
    rho: float
    g: float
    depth: float
    key: str
    path: Path | None
    capytaine_version: str
    hull_panels: int
    lid_panels: int
    wall_time_s: float


def naval_W_to_drake_B(M: np.ndarray, R_WB: np.ndarray) -> np.ndarray:
    """A (..., 6, 6) matrix in naval order, W axes → Drake order, body axes:
    Tᵀ P M Pᵀ T with T = blockdiag(R_WB, R_WB)."""
    Md = M[..., NAVAL_TO_DRAKE, :][..., :, NAVAL_TO_DRAKE]
    T = np.zeros((6, 6))
    T[:3, :3] = T[3:, 3:] = R_WB
    return T.T @ Md @ T


def naval_W_vector_to_drake_B(F: np.ndarray, R_WB: np.ndarray) -> np.ndarray:
    """A (..., 6) generalized force in naval order, W axes → Drake order, body axes."""
    Fd = F[..., NAVAL_TO_DRAKE]
    return np.concatenate([Fd[..., :3] @ R_WB, Fd[..., 3:] @ R_WB], axis=-1)


def shift_coefficients(c: BemCoefficients, p_BoBcm_B) -> BemCoefficients:
    """The coefficients about another body point P = ``p_BoBcm_B`` (body axes): with
    r = p_PQ from P to the stored centre Q, V_Q = Φ V_P, Φ = [[I, 0], [−[r]×, I]], so
    A_P = Φᵀ A_Q Φ (and B, A∞, A0 alike), and a force [m_Q; f] becomes
    [m_Q + r × f; f] (= Φᵀ [m; f]). Exact: the BEM's potentials do not depend on the
    rotation centre."""
    p_new = np.asarray(p_BoBcm_B, float)
    r = np.asarray(c.p_BoBcm_B, float) - p_new
    if not np.any(r):
        return c
    rx = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    Phi = np.eye(6)
    Phi[3:, :3] = -rx

    def mat(M):
        return Phi.T @ M @ Phi

    def force(F):
        out = F.copy()
        out[..., :3] = F[..., :3] + np.cross(r, F[..., 3:])
        return out

    return dataclasses.replace(c, A=mat(c.A), B=mat(c.B), A_inf=mat(c.A_inf),
                               A_0=mat(c.A_0), F_diffraction=force(c.F_diffraction),
                               F_froude_krylov=force(c.F_froude_krylov), p_BoBcm_B=p_new)


def coefficients_from_dataset(ds, path: Path | None = None,
                              p_BoBcm_B=None) -> BemCoefficients:
    """The coefficients of a stored or freshly computed Dataset, in the project's
    convention (:class:`BemCoefficients`); the pose comes from the Dataset's attributes,
    the coefficients are about its stored rotation centre or, given ``p_BoBcm_B``, shifted
    to that point (`shift_coefficients`)."""
    ds = merge_complex(ds)
    X_WB = np.asarray(ds.attrs["X_WB"], float).reshape(4, 4)
    R = X_WB[:3, :3]
    dofs = list(NAVAL_DOFS)
    w = np.asarray(ds["omega"].values, float)
    am = ds["added_mass"].sel(influenced_dof=dofs, radiating_dof=dofs).transpose(
        "omega", "influenced_dof", "radiating_dof")
    bd = ds["radiation_damping"].sel(influenced_dof=dofs, radiating_dof=dofs).transpose(
        "omega", "influenced_dof", "radiating_dof")
    finite = (w > 0) & np.isfinite(w)
    i0, iinf = np.flatnonzero(w == 0), np.flatnonzero(np.isinf(w))
    if i0.size != 1 or iinf.size != 1 or not finite.any():
        raise BemCacheError("BEM dataset lacks omega = 0, omega = inf or finite frequencies")
    A_all = naval_W_to_drake_B(np.asarray(am.values, float), R)
    B_all = naval_W_to_drake_B(np.asarray(bd.values, float), R)
    order = np.argsort(w[finite])
    dif = ds["diffraction_force"].sel(influenced_dof=dofs).transpose(
        "wave_direction", "omega", "influenced_dof")
    fk = ds["Froude_Krylov_force"].sel(influenced_dof=dofs).transpose(
        "wave_direction", "omega", "influenced_dof")
    Fd = naval_W_vector_to_drake_B(np.asarray(dif.values)[:, finite][:, order], R)
    Ff = naval_W_vector_to_drake_B(np.asarray(fk.values)[:, finite][:, order], R)
    for label, arr in (("added_mass", A_all), ("radiation_damping", B_all[finite]),
                       ("diffraction_force", Fd), ("Froude_Krylov_force", Ff)):
        if not np.all(np.isfinite(arr)):
            raise BemCacheError(f"BEM dataset has non-finite {label} values")
    k = np.asarray(ds["wavenumber"].values, float)[finite][order]
    depth = float(ds.attrs.get("water_depth_m", np.inf))
    coeffs = BemCoefficients(
        name=str(ds.attrs.get("body_name", "")),
        omega=w[finite][order], wavenumber=k,
        A=A_all[finite][order], B=B_all[finite][order],
        A_inf=A_all[iinf[0]], A_0=A_all[i0[0]],
        directions=np.asarray(ds["wave_direction"].values, float),
        F_diffraction=Fd, F_froude_krylov=Ff,
        X_WB=X_WB, p_BoBcm_B=np.asarray(ds.attrs["p_BoBcm_B"], float),
        rho=float(ds.attrs["water_density"]), g=float(ds.attrs["gravity"]), depth=depth,
        key=str(ds.attrs.get(KEY_ATTR, "")), path=path,
        capytaine_version=str(ds.attrs.get("capytaine_version", "")),
        hull_panels=int(ds.attrs.get("hull_panels", 0)),
        lid_panels=int(ds.attrs.get("lid_panels", 0)),
        wall_time_s=float(ds.attrs.get("bem_wall_time_s", float("nan"))),
    )
    return coeffs if p_BoBcm_B is None else shift_coefficients(coeffs, p_BoBcm_B)


# --------------------------------------------------------------------------------------
# Cache
# --------------------------------------------------------------------------------------


def shipped_dir() -> Path:
    """`models/bem/`: next to the package in a checkout, or the installed data package."""
    from drake_launch.model.sdf import models_dir

    return models_dir() / SHIPPED_SUBDIR


def default_cache_dir() -> Path:
    """$DRAKE_LAUNCH_CACHE/bem if set, else the user's cache folder (platformdirs:
    ~/.cache/drake-launch/bem on Linux, ~/Library/Caches/drake-launch/bem on macOS)."""
    root = os.environ.get(CACHE_ENV)
    if root:
        return Path(root).expanduser() / "bem"
    import platformdirs

    return Path(platformdirs.user_cache_dir("drake-launch", appauthor=False)) / "bem"


def find_stored(request: BemRequest, cache: Path | None = None) -> Path | None:
    """The stored file of ``request`` (shipped first, then the cache), or None."""
    for folder in (shipped_dir(), Path(cache) if cache is not None else default_cache_dir()):
        p = folder / request.file_name
        if p.is_file():
            return p
    return None


def bem_dataset(request: BemRequest, cache_dir: Path | None = None, progress: bool = False):
    """(Dataset, path, computed): the stored Dataset of ``request``, or a new solve written
    to the cache folder (module docstring)."""
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    found = find_stored(request, folder)
    if found is not None:
        return read_dataset(found, request.key), found, False
    ds = compute_bem(request, progress=progress)
    path = write_dataset(ds, folder / request.file_name)
    return ds, path, True


def bem_coefficients(request: BemRequest, cache_dir: Path | None = None,
                     progress: bool = False) -> BemCoefficients:
    """The coefficients of ``request`` from its stored file, or computed and stored."""
    ds, path, _ = bem_dataset(request, cache_dir, progress)
    return coefficients_from_dataset(ds, path, request.p_BoBcm_B)


# --------------------------------------------------------------------------------------
# The scenario's hulls
# --------------------------------------------------------------------------------------


def default_frequencies(step: float = DEFAULT_OMEGA_STEP,
                        omega_max: float = DEFAULT_OMEGA_MAX) -> tuple:
    """step, 2 step, …, ω_max [rad/s]."""
    n = int(round(omega_max / step))
    return tuple(np.round(step * np.arange(1, n + 1), 12).tolist())


def scenario_bem_requests(s, layout) -> dict:
    """{"module": request, "pontoon": request} for the hulls present in scenario ``s``, at
    the reference states of `hydro.reference` (the module floating level at its draught,
    the pontoon under the ramp at its equilibrium angle, or the dry-hull fallback of
    `hull_reference`); centres of mass: the module's `center_of_mass`, the pontoon's frame
    origin. The flooded ramp structure is a girder grid, not a closed hull: it stays on
    strip theory and has no request."""
    from drake_launch.hydro.reference import hull_reference, reference_poses

    env = s.environment
    depth = math.inf if env.water_depth is None else float(env.water_depth)
    omegas = default_frequencies()
    radius = panel_radius_for(DEFAULT_MESH_OMEGA, env.gravity, depth)
    # The lid only has to carry the interior free surface (irregular frequencies), not
    # resolve the outer flow: Capytaine's λ/8 at the top frequency is enough there.
    lid_radius = panel_radius_for(omegas[-1], env.gravity, depth)
    poses = reference_poses(s, layout)
    hulls = []
    if s.module.present:
        hulls.append(("module", layout.module_hull, np.asarray(s.module.center_of_mass)))
    hulls.append(("pontoon", layout.pontoon_hull, np.zeros(3)))
    out = {}
    for name, hull, com in hulls:
        X = hull_reference(hull, poses[name]).X_WB
        out[name] = BemRequest(name=name, hull=hull, X_WB=X, p_BoBcm_B=com,
                               rho=env.water_density, g=env.gravity, depth=depth,
                               omegas=omegas, directions=DEFAULT_DIRECTIONS,
                               max_panel_radius=radius, lid=True,
                               lid_panel_radius=lid_radius)
    return out


# --------------------------------------------------------------------------------------
# Natural frequency of one dof
# --------------------------------------------------------------------------------------


def heave_pitch_stiffness(request: BemRequest) -> tuple[float, float]:
    """(C_heave [N/m], C_pitch [N m/rad]) of the hull at its reference pose, from the
    project's exact still-water hydrostatics (`hydro.reference.still_water_wrench`) by
    central differences: C_heave = −∂f_z/∂z_W, C_pitch = −∂m_y/∂θ with the hull turned by
    θ about the body's y axis through its centre of mass and m_y the buoyancy moment about
    that point along that axis (the weight acts at the centre of mass: no moment). For a
    level box these are ρ g A_wp and ρ g ∇ (KB + BM_L − KG)."""
    from drake_launch.hydro.reference import still_water_wrench

    hull, X, rho, g = request.hull, request.X_WB, request.rho, request.g
    dz, dth = 1e-4, 1e-5
    f = []
    for s in (1.0, -1.0):
        Xs = X.copy()
        Xs[2, 3] += s * dz
        f.append(still_water_wrench(hull, Xs, rho, g)[0][2])
    c_heave = -(f[0] - f[1]) / (2 * dz)
    c = request.p_BoBcm_B
    y_W = request.R_WB[:, 1]
    m = []
    for s in (1.0, -1.0):
        a = s * dth
        ca, sa = math.cos(a), math.sin(a)
        Ry = np.array([[ca, 0, sa], [0, 1, 0], [-sa, 0, ca]])
        Xs = X.copy()
        Xs[:3, :3] = X[:3, :3] @ Ry
        Xs[:3, 3] = X[:3, :3] @ c + X[:3, 3] - Xs[:3, :3] @ c  # centre of mass stays put
        fW, mO, _ = still_water_wrench(hull, Xs, rho, g)
        p = X[:3, :3] @ c + X[:3, 3]
        m.append(float((mO - np.cross(p, fW)) @ y_W))
    c_pitch = -(m[0] - m[1]) / (2 * dth)
    return float(c_heave), float(c_pitch)


def natural_frequency(coeffs: BemCoefficients, dof: int, inertia: float, stiffness: float):
    """(ω_n [rad/s], A(ω_n), B(ω_n), damping ratio) of one uncoupled dof (Drake index):
    the root of ω² (M + A(ω)) = C with A interpolated linearly in ω over the stored
    frequencies, and ζ = B(ω_n) / (2 ω_n (M + A(ω_n))). None if there is no root in the
    stored range."""
    from scipy.optimize import brentq

    w = coeffs.omega
    a = coeffs.A[:, dof, dof]
    b = coeffs.B[:, dof, dof]
    f = w**2 * (inertia + a) - stiffness
    sign = np.flatnonzero(np.sign(f[:-1]) != np.sign(f[1:]))
    if stiffness <= 0 or sign.size == 0:
        return None
    i = sign[0]

    def resid(x):
        return x**2 * (inertia + np.interp(x, w, a)) - stiffness

    wn = brentq(resid, w[i], w[i + 1], xtol=1e-12)
    an, bn = float(np.interp(wn, w, a)), float(np.interp(wn, w, b))
    return wn, an, bn, bn / (2.0 * wn * (inertia + an))
