"""Hull geometry: box hulls made with trimesh, user meshes loaded and checked, panel arrays.

Everything here is pure geometry in a body frame (CONVENTIONS.md); nothing depends on Drake.
"""

from drake_launch.geometry.hull import HullMesh, load_hull_mesh, make_box_hull, validate_hull

__all__ = ["HullMesh", "load_hull_mesh", "make_box_hull", "validate_hull"]
