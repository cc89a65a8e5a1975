"""The BEM mesh of a request: the hull refined to a panel size, and the waterplane lid.

Capytaine wants panels whose radius (centre to farthest corner) is at most λ/8 at the
highest frequency. The hull's coplanar triangle pairs are joined back into quads
(`pair_quads`), quads are split bilinearly (`split_quads`) and triangles into n² similar
ones (`split_triangles`) until no panel is wider than the radius asked. The lid that
removes the irregular frequencies is the hull's section by z_W = 0 at its reference pose
(`waterplane_section`), covered by square cells cut to it (`lid_panels`), normals down.
All coordinates are in the world frame W at the reference pose [m].
"""

from __future__ import annotations

import math

import numpy as np

from drake_launch.hydro.bem.request import BemRequest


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

