"""Closed, outward-oriented triangle hulls used by the panel methods.

A :class:`HullMesh` holds its triangles in its body frame B (``triangles_B``, shape
(n, 3, 3), counter-clockwise seen from outside, so that (b − a) × (c − a) is the outward
normal). Quads of a loaded file are split into triangles by trimesh; the panel methods are
exact for triangles, so nothing is lost.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import trimesh

from drake_launch.errors import MeshError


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
    if np.any(size <= 0):
        raise MeshError(f"{name}: box size must be positive, got {size.tolist()}")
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


def validate_hull(mesh: trimesh.Trimesh, name: str, source: str) -> HullMesh:
    """Check that ``mesh`` is a usable closed hull and return it as a :class:`HullMesh`.

    Refused, with a message naming the source: an empty mesh, degenerate (zero-area) faces,
    a mesh that is not watertight, inconsistent winding, and inverted normals (negative
    enclosed volume).
    """
    if len(mesh.faces) == 0:
        raise MeshError(f"{source}: mesh '{name}' has no faces")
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
    return HullMesh(
        name=name,
        vertices_B=np.array(mesh.vertices, dtype=float),
        faces=np.array(mesh.faces, dtype=np.int64),
        source=source,
    )


def load_hull_mesh(path: str | Path, name: str) -> HullMesh:
    """Load an STL or OBJ hull whose vertices are in the body frame [m] and validate it."""
    p = Path(path)
    if not p.is_file():
        raise MeshError(f"{p}: hull mesh file for '{name}' not found")
    if p.suffix.lower() not in (".stl", ".obj"):
        raise MeshError(f"{p}: hull mesh for '{name}' must be an STL or OBJ file")
    try:
        mesh = trimesh.load(str(p), force="mesh", process=True)
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise MeshError(f"{p}: cannot read hull mesh for '{name}': {exc}") from None
    if not isinstance(mesh, trimesh.Trimesh):
        raise MeshError(f"{p}: file for '{name}' holds no triangle mesh")
    return validate_hull(mesh, name=name, source=str(p))
