"""The mass properties a floating body can have inside its hull: the checks of a
scenario's module and pontoon beyond each key's own range (`check_mass_properties`).

Light on imports (numpy only) so that the scenario loader refuses a box hull's mass at
once; a user mesh's hull is checked with the same function once the mesh is read
(`diagram.inputs`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_launch.errors import ScenarioError

#: Mean density of a floating body over the volume inside its closed hull [kg/m³]: from
#: an inflatable pontoon (6-10) to solid steel (7,850). Outside it the mass is in other
#: units (tonnes typed as kg gives 0.25 kg/m³ for the paper's module, at most about 1 for
#: any of these bodies) or the hull is.
MEAN_DENSITY_RANGE = (2.0, 8000.0)


def box_vertices(lo, size) -> np.ndarray:
    """(8, 3) corners of the box from ``lo`` (3,) with edges ``size`` (3,) [m]."""
    unit = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], float)
    return np.asarray(lo, float) + np.asarray(size, float) * unit


def check_mass_properties(s, name: str, vertices_B, volume: float,
                          source: str = "") -> None:
    """Refuse (ScenarioError) a floating body's mass and inertia that no body inside its
    hull can have: ``name`` ('module' or 'pontoon') with hull vertices ``vertices_B``
    (n, 3) [m] in its frame B and enclosed ``volume`` [m³].

    - mean density mass / volume within `MEAN_DENSITY_RANGE`;
    - each principal moment about the centre of mass c at most m · max_v (r_j² + r_k²)
      over the hull's vertices v, r = p_BcV_B: the moment with all the mass at the hull
      point farthest from that axis, an upper bound for any mass inside the hull (the
      farthest point of the convex hull is a vertex)."""
    sec = getattr(s, name)
    m = float(sec.mass)
    lo, hi = MEAN_DENSITY_RANGE
    rho = m / volume
    if not lo <= rho <= hi:
        k_lo, k_hi = _mass_range(sec)  # shown within the key's own
        raise ScenarioError(source, f"{name}.mass",
                            f"{m:g} kg in the {volume:.4g} m^3 inside its hull is a mean "
                            f"density of {rho:.3g} kg/m^3; allowed [{lo:g}, {hi:g}] kg/m^3, "
                            f"i.e. {name}.mass in [{max(lo * volume, k_lo):.4g}, "
                            f"{min(hi * volume, k_hi):.4g}] kg (a mass in tonnes, or a hull "
                            "in other units?)")
    com = (np.asarray(s.module.center_of_mass, float) if name == "module" else np.zeros(3))
    r2 = (np.asarray(vertices_B, float) - com) ** 2
    for i, axis in enumerate("xyz"):
        I_max = m * float(np.max(r2.sum(axis=1) - r2[:, i]))
        I = float(sec.inertia[i])
        if I > I_max * (1 + 1e-9):
            raise ScenarioError(
                source, f"{name}.inertia[{i}]",
                f"I_{axis}{axis} = {I:g} kg m^2 is more than a {m:g} kg body inside its hull "
                f"can have about its centre of mass: at most {I_max:.4g} kg m^2 (all the "
                f"mass at the hull point farthest from the {axis} axis); its radius of "
                f"gyration would be {math.sqrt(I / m):.4g} m, at most {math.sqrt(I_max / m):.4g}"
                " m for this hull")


def _mass_range(section) -> tuple[float, float]:
    """(lo, hi) [kg] of the scenario key ``<section>.mass``, from its schema field."""
    (field,) = (f for f in dataclasses.fields(section) if f.name == "mass")
    return field.metadata["range"]


def box_bounds(s, name: str) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (3,) [m] of the box hull of ``name`` ('module' or 'pontoon') in its own
    frame, as `model.layout` builds it: module M from its aft bottom edge on the centre
    line, x along its length, z up (x in [0, length]); pontoon P centred."""
    if name == "module":
        m = s.module
        return (np.array([0.0, -m.breadth / 2, 0.0]),
                np.array([m.length, m.breadth / 2, m.height]))
    p = s.pontoon
    half = np.array([p.length, p.breadth, p.height]) / 2
    return -half, half


def check_box_bodies(s, source: str = "") -> None:
    """`check_mass_properties` of the module (when present) and the pontoon that have no
    hull mesh, over their boxes (`box_bounds`)."""
    for name in ("module", "pontoon"):
        if getattr(s, name).hull_mesh or (name == "module" and not s.module.present):
            continue
        lo, hi = box_bounds(s, name)
        check_mass_properties(s, name, box_vertices(lo, hi - lo), float(np.prod(hi - lo)),
                              source)
