"""Hull meshes: generated boxes are closed and exact; bad user meshes are refused with a
message that names the file and the problem."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from drake_launch.errors import MeshError
from drake_launch.geometry.hull import load_hull_mesh, make_box_hull


def test_generated_box_is_closed_outward_and_near_square():
    h = make_box_hull("m", [0, -2.825, 0], [12.3, 2.825, 2.5], 1.0)
    tm = h.to_trimesh()
    assert tm.is_watertight and tm.is_winding_consistent
    assert h.volume == pytest.approx(12.3 * 5.65 * 2.5, rel=1e-12)
    np.testing.assert_allclose(tm.center_mass, [6.15, 0, 1.25], atol=1e-12)
    edges = np.linalg.norm(np.diff(h.triangles_B[:, [0, 1, 2, 0]], axis=1), axis=2)
    assert edges.max() <= np.sqrt(2) * 1.0 + 1e-9  # diagonal of a ≤ 1 m square


def _write(tmp_path, mesh, name):
    path = tmp_path / name
    mesh.export(path)
    return path


def test_user_mesh_round_trip_stl_and_obj(tmp_path):
    box = trimesh.creation.box(extents=[4.0, 2.0, 1.0])
    for name in ("hull.stl", "hull.obj"):
        h = load_hull_mesh(_write(tmp_path, box, name), "module")
        assert h.volume == pytest.approx(8.0, rel=1e-9)


def test_open_mesh_is_refused(tmp_path):
    box = trimesh.creation.box(extents=[4.0, 2.0, 1.0])
    box.update_faces(np.arange(len(box.faces)) != 0)
    path = _write(tmp_path, box, "open.obj")
    with pytest.raises(MeshError, match=r"open\.obj.*not watertight"):
        load_hull_mesh(path, "module")


def test_inverted_mesh_is_refused(tmp_path):
    box = trimesh.creation.box(extents=[4.0, 2.0, 1.0])
    box.invert()
    path = _write(tmp_path, box, "inside_out.stl")
    with pytest.raises(MeshError, match=r"inside_out\.stl.*inverted normals"):
        load_hull_mesh(path, "module")


def test_degenerate_faces_are_refused(tmp_path):
    box = trimesh.creation.box(extents=[4.0, 2.0, 1.0])
    v = np.vstack([box.vertices, box.vertices[:1]])
    f = np.vstack([box.faces, [[0, 1, 8]]])  # vertex 8 duplicates vertex 0: zero area
    path = tmp_path / "degenerate.obj"
    path.write_text("".join(f"v {a} {b} {c}\n" for a, b, c in v)
                    + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f))
    with pytest.raises(MeshError, match=r"degenerate\.obj.*degenerate"):
        load_hull_mesh(path, "module")


def test_missing_and_unknown_files(tmp_path):
    with pytest.raises(MeshError, match="not found"):
        load_hull_mesh(tmp_path / "nope.stl", "module")
    bad = tmp_path / "hull.ply"
    bad.write_text("x")
    with pytest.raises(MeshError, match="STL or OBJ"):
        load_hull_mesh(bad, "module")


def test_separate_solids_are_one_hull_and_their_volumes_add(tmp_path):
    """A catamaran's two demi-hulls (closed shells apart from each other) are accepted:
    the hull's volume is the sum of trimesh's volumes of the two boxes."""
    a = trimesh.creation.box(extents=(12.0, 1.5, 2.0)).apply_translation([6.0, -2.0, 1.0])
    b = trimesh.creation.box(extents=(12.0, 1.5, 2.0)).apply_translation([6.0, 2.0, 1.0])
    path = tmp_path / "cat.stl"
    trimesh.util.concatenate([a, b]).export(path)
    hull = load_hull_mesh(path, "module")
    assert hull.volume == pytest.approx(a.volume + b.volume, rel=1e-12)
    assert a.volume == pytest.approx(36.0)


def _box(extents, centre):
    return trimesh.creation.box(extents=extents).apply_translation(centre)


def test_winding_numbers_against_trimesh_s_inside_test():
    """The compiled winding number is 1 inside and 0 outside a closed mesh: against
    trimesh's ray-based `contains` on 300 random points around an icosphere (none within
    1e-3 of its surface, where either may round)."""
    from drake_launch.geometry.kernels import winding_numbers

    m = trimesh.creation.icosphere(subdivisions=2)
    pts = np.random.default_rng(3).uniform(-1.5, 1.5, (300, 3))
    pts = pts[np.abs(m.nearest.signed_distance(pts)) > 1e-3]
    w = winding_numbers(pts, np.ascontiguousarray(m.triangles))
    assert np.all((np.abs(w - 1) < 1e-9) | (np.abs(w) < 1e-9))
    assert np.array_equal(w > 0.5, m.contains(pts))


def test_shells_that_touch_are_one_hull_shells_that_cross_are_refused(tmp_path):
    """A hull with two runner skids touching its bottom is one hull of three solids; two
    bars crossing like a plus sign share 1 m³ by hand (neither has a vertex inside the
    other), estimated within 5 % (4,000 points: the estimate's own spread is about 1 %),
    and are refused."""
    from drake_launch.geometry.hull import shared_volume

    hull = _box((12.0, 5.0, 2.0), (6.0, 0.0, 1.2))
    skids = [_box((10.0, 0.3, 0.2), (6.0, y, 0.1)) for y in (-1.5, 1.5)]
    path = tmp_path / "skids.stl"
    trimesh.util.concatenate([hull, *skids]).export(path)
    h = load_hull_mesh(path, "module")
    assert h.volume == pytest.approx(120.0 + 2 * 0.6, rel=1e-6)  # STL's float32 vertices

    a, b = _box((12.0, 1.0, 1.0), (0, 0, 0)), _box((1.0, 12.0, 1.0), (0, 0, 0))
    assert not a.contains(b.vertices).any() and not b.contains(a.vertices).any()
    assert shared_volume(a, b) == pytest.approx(1.0, rel=0.05)
    path = tmp_path / "plus.stl"
    trimesh.util.concatenate([a, b]).export(path)
    with pytest.raises(MeshError, match=r"shells 0 and 1 overlap \(about 1 m\^3"):
        load_hull_mesh(path, "module")


def test_an_ascii_stl_with_a_latin_1_name_loads(tmp_path):
    """CAD tools write the solid's name in their own encoding: an ASCII STL of a 12.3 x
    5.65 x 2.5 m box named 'Ångström' in Latin-1 loads, with the box's volume by hand."""
    m = trimesh.creation.box(extents=(12.3, 5.65, 2.5)).apply_translation([6.15, 0, 1.25])
    text = trimesh.exchange.stl.export_stl_ascii(m).replace("solid", "solid Ångström", 1)
    path = tmp_path / "latin1.stl"
    path.write_bytes(text.encode("latin-1"))
    assert load_hull_mesh(path, "module").volume == pytest.approx(12.3 * 5.65 * 2.5, rel=1e-9)
