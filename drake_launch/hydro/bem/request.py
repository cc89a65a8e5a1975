"""What is asked of Capytaine: one hull at its reference floating pose (`BemRequest`).

A request holds a closed hull mesh in its body frame B, its reference pose X_WB in the
world frame W (x aft, z up, still water at z_W = 0), its centre of mass Bcm (the rotation
centre of the six dofs and the point every coefficient is given about), the water (ρ, g,
depth), the frequencies ω and wave directions β, and the panel sizes of the mesh. Its
`key`, the SHA-256 of that content rounded to a fixed grid, names the stored file
(`store.py`). `scenario_bem_requests` makes the requests of a scenario's closed hulls at
their reference states (`hydro.reference`). Dof orders: Capytaine's naval (surge, sway,
heave, roll, pitch, yaw) and Drake's spatial [roll, pitch, yaw, surge, sway, heave].
The choice of frequencies and panel sizes: docs/bem.md.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math

import numpy as np

from drake_launch.errors import DrakeLaunchError
from drake_launch.geometry.hull import HullMesh
from drake_launch.hydro.reference import hull_reference, reference_poses

#: Capytaine's rigid-body dof names, naval order (drake[i] = naval[NAVAL_TO_DRAKE[i]]).
NAVAL_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: Index of each dof in Drake's spatial order.
ROLL, PITCH, YAW, SURGE, SWAY, HEAVE = range(6)

#: Version of the key's content; bump it when the key or the stored layout changes.
KEY_VERSION = 2
#: Attribute names written into every stored Dataset.
KEY_ATTR = "drake_launch_bem_key"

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

