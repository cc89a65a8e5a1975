"""Closed, outward-oriented triangle hulls used by the panel methods.

A :class:`HullMesh` holds its triangles in its body frame B (``triangles_B``, shape
(n, 3, 3), counter-clockwise seen from outside, so that (b − a) × (c − a) is the outward
normal). Quads of a loaded file are split into triangles by trimesh; the panel methods are
exact for triangles, so nothing is lost.
"""

from __future__ import annotations

import dataclasses
import functools
import io
import warnings
from pathlib import Path

import numpy as np
import trimesh

from drake_launch.errors import MeshError

#: Cost of a face (the clip kernel, pressure, drag, wind and slamming loops are all linear
#: in the faces): 0.08 us per face per derivative evaluation, measured with the module's
#: box hull at 540, 7,520 and 46,044 faces partly immersed (0.39, 0.87, 4.04 ms per
#: evaluation of the whole Diagram, 2-core machine of the benchmarks); the default model
#: (all hulls, ~1,000 faces) costs ~0.4 ms per evaluation.
FACE_COST_S = 0.08e-6
DEFAULT_EVALUATION_S = 0.4e-3
#: Above this many faces a hull is used with a one-line warning of its cost (about 5x the
#: default run time), above MAX_FACES it is refused (about 21x).
WARN_FACES = 20_000
MAX_FACES = 100_000
#: A user mesh's extent along each axis must match the scenario's stated dimension within
#: this fraction (a mesh in millimetres, inches or with swapped axes is far outside).
SIZE_TOLERANCE = 0.10


class MeshCostWarning(UserWarning):
    """A hull mesh is fine but large: the simulation will be slower by the stated factor."""


def face_cost_text(n: int) -> str:
    extra = n * FACE_COST_S
    return (f"expected cost {extra * 1e3:.2g} ms per derivative evaluation on top of the "
            f"default model's {DEFAULT_EVALUATION_S * 1e3:.1g} ms, about "
            f"{(DEFAULT_EVALUATION_S + extra) / DEFAULT_EVALUATION_S:.0f}x its run time "
            f"({FACE_COST_S * 1e6:.2g} us per face, linear)")


def check_face_count(n: int, name: str, source: str, remedy: str) -> None:
    """Refuse (MeshError) more than MAX_FACES faces, warn (MeshCostWarning) above
    WARN_FACES; both messages state the expected cost."""
    if n > MAX_FACES:
        raise MeshError(f"{source}: mesh '{name}' has {n} faces, more than the {MAX_FACES} "
                        f"allowed: {face_cost_text(n)}; {remedy}")
    if n > WARN_FACES:
        warnings.warn(MeshCostWarning(f"{source}: mesh '{name}' has {n} faces: "
                                      f"{face_cost_text(n)}"), stacklevel=3)


def box_face_count(size, max_panel_size: float) -> int:
    """Faces of `make_box_hull` for a box of ``size`` (3,) [m] and that panel size."""
    n = np.maximum(1, np.ceil(np.asarray(size, float) / max_panel_size - 1e-9)).astype(int)
    return int(4 * (n[0] * n[1] + n[1] * n[2] + n[0] * n[2]))


@dataclasses.dataclass(frozen=True)
class HullMesh:
    """A validated closed hull in its body frame B.

    Attributes:
        name: label used in messages and outputs.
        vertices_B: (nv, 3) vertex positions p_BoV_B [m].
        faces: (nf, 3) vertex indices, outward (counter-clockwise) winding.
        source: where the mesh came from (file path or "generated box ...").
    """

    name: str
    vertices_B: np.ndarray
    faces: np.ndarray
    source: str

    @property
    def triangles_B(self) -> np.ndarray:
        """(nf, 3, 3) triangle corners in B [m]."""
        return self.vertices_B[self.faces]

    def to_trimesh(self) -> trimesh.Trimesh:
        return trimesh.Trimesh(self.vertices_B, self.faces, process=False)

    @property
    def volume(self) -> float:
        """Enclosed volume [m³] (divergence theorem, via trimesh)."""
        return float(self.to_trimesh().volume)

    @property
    def area(self) -> float:
        return float(self.to_trimesh().area)

    @property
    def bounds_B(self) -> np.ndarray:
        """(2, 3) axis-aligned bounds in B [m]."""
        return np.array([self.vertices_B.min(axis=0), self.vertices_B.max(axis=0)])


def _grid_face(origin, u, v, nu, nv):
    """Triangles of one box face as an nu × nv grid spanned by edge vectors u, v.

    Written by hand because trimesh's box has no subdivision and its generic
    ``subdivide_to_size`` halves every edge, which over-refines the short side of a long
    face; a structured grid keeps panels near-square. The winding (u × v) is the outward
    normal of the face.
    """
    i, j = np.meshgrid(np.arange(nu + 1), np.arange(nv + 1), indexing="ij")
    pts = origin + (i[..., None] / nu) * u + (j[..., None] / nv) * v
    pts = pts.reshape(-1, 3)
    idx = np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
    a = idx[:-1, :-1].ravel()
    b = idx[1:, :-1].ravel()
    c = idx[1:, 1:].ravel()
    d = idx[:-1, 1:].ravel()
    faces = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return pts, faces


def make_box_hull(
    name: str,
    lower_B: np.ndarray,
    upper_B: np.ndarray,
    max_panel_size: float = 1.0,
) -> HullMesh:
    """A closed box hull from ``lower_B`` to ``upper_B`` (corners in B), with near-square
    panels no longer than ``max_panel_size`` [m] on a side."""
    lo = np.asarray(lower_B, float)
    hi = np.asarray(upper_B, float)
    size = hi - lo
    if not (np.all(np.isfinite(size)) and np.all(size > 0)):
        raise MeshError(f"{name}: box size must be positive and finite, got {size.tolist()}")
    if not (np.isfinite(max_panel_size) and max_panel_size > 0):
        raise MeshError(f"{name}: panel size must be positive, got {max_panel_size!r}")
    check_face_count(box_face_count(size, max_panel_size), name,
                     f"generated box {size[0]:g} x {size[1]:g} x {size[2]:g} m",
                     "use a larger panel_size")
    n = np.maximum(1, np.ceil(size / max_panel_size - 1e-9).astype(int))
    ex, ey, ez = np.diag(size)
    faces_spec = [
        # origin, u, v, nu, nv  (u × v points outward)
        (lo, ey, ex, n[1], n[0]),  # bottom z = lo: ey × ex = -z
        (lo + ez, ex, ey, n[0], n[1]),  # top: ex × ey = +z
        (lo, ex, ez, n[0], n[2]),  # y = lo: ex × ez = -y
        (lo + ey, ez, ex, n[2], n[0]),  # y = hi: ez × ex = +y
        (lo, ez, ey, n[2], n[1]),  # x = lo: ez × ey = -x
        (lo + ex, ey, ez, n[1], n[2]),  # x = hi: ey × ez = +x
    ]
    verts, faces, off = [], [], 0
    for origin, u, v, nu, nv in faces_spec:
        p, f = _grid_face(origin, u, v, nu, nv)
        verts.append(p)
        faces.append(f + off)
        off += len(p)
    mesh = trimesh.Trimesh(np.concatenate(verts), np.concatenate(faces), process=True)
    source = f"generated box {size[0]:g} x {size[1]:g} x {size[2]:g} m"
    return validate_hull(mesh, name=name, source=source)


#: Points of the Monte Carlo estimate of the volume two shells share (fixed seed: the
#: same mesh is judged the same way every time) and the share of the smaller shell's
#: volume above which they overlap: the estimate's resolution is 1/4000 of the box where
#: their bounds meet.
OVERLAP_SAMPLES = 4000
OVERLAP_FRACTION = 1e-3


def shared_volume(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    """The volume [m³] inside both closed shells ``a`` and ``b``, estimated from
    `OVERLAP_SAMPLES` points spread uniformly (seed 0) over the box where their bounds
    meet, each inside both when its winding number (`kernels.winding_numbers`) with
    respect to each exceeds ½; 0 when the boxes do not meet. Shells that only touch (a
    skid under a hull) share none. (An exact intersection needs a boolean-mesh engine the
    package does not otherwise use.)"""
    from drake_launch.geometry.kernels import winding_numbers

    lo = np.maximum(a.bounds[0], b.bounds[0])
    hi = np.minimum(a.bounds[1], b.bounds[1])
    if np.any(hi <= lo):
        return 0.0
    pts = lo + (hi - lo) * np.random.default_rng(0).random((OVERLAP_SAMPLES, 3))
    inside = winding_numbers(pts, np.ascontiguousarray(a.triangles)) > 0.5
    if inside.any():
        inside[inside] = winding_numbers(pts[inside], np.ascontiguousarray(b.triangles)) > 0.5
    return float(np.prod(hi - lo) * inside.mean())


def _check_shells(shells, name: str, source: str) -> None:
    """Refuse (MeshError) a hull of several closed shells unless they are separate solids
    (a catamaran's demi-hulls, skids touching a hull): a shell inside out (a hollow hull's
    inner surface, or a shell with its faces the wrong way round) would take its volume
    off the buoyancy, and overlapping shells (`shared_volume` above `OVERLAP_FRACTION` of
    the smaller) would count the volume they share twice."""
    for i, sh in enumerate(shells):
        if sh.volume <= 0:
            raise MeshError(
                f"{source}: mesh '{name}' has {len(shells)} closed shells, one of them inside "
                f"out (shell {i}, volume {sh.volume:.4g} m^3): a hollow hull's inner surface "
                "or a shell whose faces wind the wrong way; give outer surfaces alone, wound "
                "counter-clockwise seen from outside")
    for i in range(len(shells)):
        for j in range(i + 1, len(shells)):
            shared = shared_volume(shells[i], shells[j])  # 0 at once when bounds do not meet
            if shared > OVERLAP_FRACTION * min(shells[i].volume, shells[j].volume):
                raise MeshError(
                    f"{source}: mesh '{name}' has {len(shells)} closed shells, and shells {i} "
                    f"and {j} overlap (about {shared:.3g} m^3 inside both): that volume "
                    "would count twice; join them into one closed surface (a boolean union)")


def validate_hull(mesh: trimesh.Trimesh, name: str, source: str) -> HullMesh:
    """Check that ``mesh`` is a usable closed hull and return it as a :class:`HullMesh`.

    Refused, with a message naming the source: an empty mesh, degenerate (zero-area) faces,
    a mesh that is not watertight, inconsistent winding, and inverted normals (negative
    enclosed volume).
    """
    if len(mesh.faces) == 0:
        raise MeshError(f"{source}: mesh '{name}' has no faces")
    if not source.startswith("generated box"):  # the box checked its count before
        check_face_count(len(mesh.faces), name, source,
                         "decimate it (e.g. trimesh's simplify_quadric_decimation)")
    if not np.all(np.isfinite(mesh.vertices)):
        raise MeshError(f"{source}: mesh '{name}' has non-finite vertex coordinates")
    scale = float(np.max(mesh.extents)) if len(mesh.vertices) else 0.0
    areas = mesh.area_faces
    degenerate = np.flatnonzero(areas <= 1e-12 * max(scale, 1e-9) ** 2)
    if degenerate.size:
        raise MeshError(
            f"{source}: mesh '{name}' has {degenerate.size} degenerate (zero-area) face(s), "
            f"first at face index {int(degenerate[0])}; remove them before use"
        )
    if not mesh.is_watertight:
        open_edges = trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1)
        raise MeshError(
            f"{source}: mesh '{name}' is not watertight ({len(open_edges)} open edge(s)); "
            "the panel hydrostatics need a closed hull"
        )
    if not mesh.is_winding_consistent:
        raise MeshError(f"{source}: mesh '{name}' has inconsistent face winding")
    if mesh.volume <= 0:
        raise MeshError(
            f"{source}: mesh '{name}' has inverted normals (enclosed volume "
            f"{mesh.volume:.4g} m^3 <= 0); faces must wind counter-clockwise seen from outside"
        )
    if mesh.body_count > 1:
        _check_shells(mesh.split(only_watertight=False), name, source)
    return HullMesh(
        name=name,
        vertices_B=np.array(mesh.vertices, dtype=float),
        faces=np.array(mesh.faces, dtype=np.int64),
        source=source,
    )


def load_hull_mesh(path: str | Path, name: str) -> HullMesh:
    """Load an STL or OBJ hull whose vertices are in the body frame [m] and validate it
    (`validate_hull`). The result is cached by path, modification time and size (its
    arrays are read-only), so checking a scenario and building its Diagram read a mesh
    once."""
    p = Path(path)
    try:
        if not p.is_file():
            raise MeshError(f"{p}: hull mesh file for '{name}' not found")
        st = p.stat()
    except (OSError, ValueError) as exc:
        raise MeshError(f"{p}: cannot read hull mesh for '{name}': {exc}") from None
    if p.suffix.lower() not in (".stl", ".obj"):
        raise MeshError(f"{p}: hull mesh for '{name}' must be an STL or OBJ file")
    return _load_cached(str(p.resolve()), st.st_mtime_ns, st.st_size, name, str(p))


def _stl_kind(path: str) -> str | None:
    """'binary' when the file's size is that of a binary STL with the triangle count in
    its header (84 + 50 n bytes), 'ascii' when it starts with 'solid' or is UTF-8 text
    (of which ASCII is a part), else None. (trimesh
    reads anything that is not a binary STL as text, with an optional encoding detector
    whose absence it reports as an ImportError: this says what the file is instead.)"""
    with open(path, "rb") as f:
        head = f.read(84)
        size = f.seek(0, 2)
    if len(head) == 84 and size == 84 + 50 * int.from_bytes(head[80:84], "little"):
        return "binary"
    if head.lstrip().startswith(b"solid"):
        return "ascii"
    with open(path, "rb") as f:
        try:
            f.read().decode("utf-8")
        except UnicodeDecodeError:
            return None
    return "ascii"


@functools.lru_cache(maxsize=8)
def _load_cached(path: str, mtime_ns: int, size: int, name: str, shown: str) -> HullMesh:
    if path.lower().endswith(".stl") and not _stl_kind(path):
        raise MeshError(f"{shown}: cannot read hull mesh for '{name}': neither a binary STL "
                        "(its size does not match its triangle count) nor an ASCII STL")
    try:
        try:
            mesh = trimesh.load(path, force="mesh", process=False)
        except ImportError:
            # Text that is not UTF-8 (an ASCII STL with a Latin-1 name): trimesh asks an
            # optional encoding detector; Latin-1 reads any bytes, and the numbers are ASCII.
            with open(path, "rb") as f:
                text = f.read().decode("latin-1").encode("utf-8")
            mesh = trimesh.load(io.BytesIO(text), file_type="stl", force="mesh",
                                process=False)
    except Exception as exc:  # trimesh raises many types for unreadable files
        text = " ".join(str(exc).split())[:200]
        raise MeshError(f"{shown}: cannot read hull mesh for '{name}': {text}") from None
    if not isinstance(mesh, trimesh.Trimesh):
        raise MeshError(f"{shown}: file for '{name}' holds no triangle mesh")
    if not np.all(np.isfinite(mesh.vertices)):  # before processing drops them
        raise MeshError(f"{shown}: mesh '{name}' has non-finite vertex coordinates")
    mesh.process()  # merge duplicate vertices (as trimesh.load(process=True) does)
    hull = validate_hull(mesh, name=name, source=shown)
    hull.vertices_B.setflags(write=False)
    hull.faces.setflags(write=False)
    return hull


def check_hull_size(hull: HullMesh, stated, keys, tolerance: float = SIZE_TOLERANCE) -> None:
    """Refuse (MeshError) a hull whose extent along x, y or z differs from the scenario's
    stated dimension ``stated[i]`` (named by ``keys[i]``) by more than ``tolerance`` of it.

    The scenario's dimensions place the contact nodes, the pontoon and the ship's deck and
    enter the checks of other keys; a mesh that disagrees with them is a mesh in other
    units or axes, or a scenario that was not updated."""
    ext = hull.bounds_B[1] - hull.bounds_B[0]
    stated = np.asarray(stated, float)
    rel = np.abs(ext - stated) / stated
    bad = np.flatnonzero(rel > tolerance)
    if bad.size:
        i = int(bad[0])
        axis = "xyz"[i]
        raise MeshError(
            f"{hull.source}: mesh '{hull.name}' measures {ext[0]:.4g} x {ext[1]:.4g} x "
            f"{ext[2]:.4g} m, but along {axis} the scenario states {keys[i]} = "
            f"{stated[i]:.4g} m (allowed: within {tolerance:.0%}); a mesh in other units "
            "or axes, or set the scenario's dimensions to the mesh's")
