"""The Capytaine solve of a request (the ``bem`` extra: Capytaine and shapely >= 2.1).

`capytaine_body` is the refined hull mesh (`mesh.py`) and its lid placed in W at the
reference pose, with the six rigid-body dofs about the centre of mass. `compute_bem`
solves the radiation problems at ω = 0, at every ω and at ω = ∞, and the diffraction
problems at every (ω, β), one frequency after another (so that the influence matrices and
their factors serve all 6 + n_β right-hand sides of a frequency), with Capytaine's direct
method; it returns Capytaine's Dataset with the request's description and key in its
attributes. In that Dataset everything is in W, in naval dof order, about the centre of
mass, with complex amplitudes x(t) = Re(X e^{−iωt}).
"""

from __future__ import annotations

import math
import time

import numpy as np

from drake_launch.errors import DrakeLaunchError
from drake_launch.hydro.bem.mesh import (
    lid_panels,
    pair_quads,
    split_quads,
    split_triangles,
    waterplane_section,
)
from drake_launch.hydro.bem.request import KEY_ATTR, KEY_VERSION, NAVAL_DOFS, BemRequest

#: What to install for a BEM solve (the ``bem`` extra of pyproject.toml).
BEM_EXTRA_HINT = "pip install 'drake-launch[bem]'"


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


def compute_bem(request: BemRequest, progress: bool = False):
    """Solve the request with Capytaine (direct BIE, Delhommeau Green function): radiation
    of the 6 dofs at ω = 0, every requested ω and ω = ∞, diffraction at every requested
    (ω, β). Returns Capytaine's Dataset (``assemble_dataset``) with the request's
    description and key in its attributes.

    The problems are solved one frequency after another so that Capytaine's engine reuses
    its influence matrices and their LU factors across the 6 + n_β right-hand sides of
    each frequency. The direct method is the more accurate of Capytaine's two (its user
    manual, on accuracy) at the same cost.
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

