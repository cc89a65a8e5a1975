"""`Diffraction`: the wave diffraction force on a BEM hull (the `bem` hydrodynamic model).

The Froude–Krylov pressure is integrated on the wetted panels (`hydrostatics.py`); this adds
the scattered wave's force from the BEM solution (`BemCoefficients.F_diffraction`: per unit
amplitude, body axes at the centre of mass, phase at the origin of W, reference pose). For
the components ζ_i = a_i r(t) cos(k_i·x − ω_i t + φ_i) (r the start-up ramp):

    F_B(t) = (S/S0) Σ_i Re[ a_i r(t) e^{iφ_i} F̂(ω_i, β_i − ψ) e^{i k_i·Δ} e^{−iω_i t} ]

with ψ the hull's yaw from its reference heading, Δ the horizontal displacement of its
centre of mass and S/S0 the eq. 18 wetted-area scaling. The body-axes wrench is turned to W
and its moment shifted to the body origin for the plant.
Theory: docs/bem.md.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
from numba import njit

from drake_launch.forces.effect import Effect
from drake_launch.forces.kernels import cross3
from drake_launch.forces.records import module_force_record
from drake_launch.hydro.assembly import HullModels
from drake_launch.waves.field import WaveField


@dataclasses.dataclass(frozen=True)
class DiffractionHull:
    """One hull's diffraction coefficients: its body, centre of mass p_BoBcm_B, reference
    wetted area S0 and index in `wetted_area`, the reference pose X_WB (4×4), and the BEM's
    frequencies ω (n,), directions β (m,) and forces F̂ (m, n, 6) complex (body axes at
    Bcm, per metre of amplitude, phase at the origin of W)."""

    name: str
    body_index: int
    p_BoBcm_B: np.ndarray
    S0: float
    area_index: int
    X_WB: np.ndarray
    omega: np.ndarray
    directions: np.ndarray
    F: np.ndarray


@dataclasses.dataclass(frozen=True)
class DiffractionSpec:
    hulls: tuple


def component_coefficients(hull: DiffractionHull, omega_i: np.ndarray) -> np.ndarray:
    """(n_comp, m, 6) complex F̂ at the components' frequencies, for every BEM direction:
    linear in ω, from zero at ω = 0, held beyond the last frequency."""
    w = np.concatenate([[0.0], hull.omega])
    F = np.concatenate([np.zeros((hull.F.shape[0], 1, 6), complex), hull.F], axis=1)
    wi = np.clip(omega_i, 0.0, w[-1])
    j = np.clip(np.searchsorted(w, wi, side="right") - 1, 0, w.size - 2)
    t = (wi - w[j]) / (w[j + 1] - w[j])
    out = F[:, j] * (1.0 - t)[None, :, None] + F[:, j + 1] * t[None, :, None]
    return np.transpose(out, (1, 0, 2))


#: Share of the sea's variance above a hull's highest BEM frequency that is worth a word.
BEYOND_BEM_WARN = 0.01


class BemRangeWarning(UserWarning):
    """A sea has a sizeable part of its energy beyond the frequencies of a hull's BEM data."""


def warn_beyond_bem_frequencies(hull: DiffractionHull, field: WaveField) -> None:
    """Warn (`BemRangeWarning`) when more than BEYOND_BEM_WARN of the sea's variance Σ a²/2
    lies above the hull's highest BEM frequency, where `component_coefficients` holds F̂ at
    its last value."""
    a2 = np.asarray(field.amplitude, float) ** 2
    w_max = float(hull.omega[-1])
    share = float(a2[np.asarray(field.omega) > w_max].sum() / a2.sum()) if a2.sum() > 0 else 0.0
    if share > BEYOND_BEM_WARN:
        warnings.warn(BemRangeWarning(
            f"diffraction of the {hull.name} hull: {share:.0%} of the sea's variance lies "
            f"above its BEM data's highest frequency, {w_max:.3g} rad/s (periods below "
            f"{2 * math.pi / w_max:.3g} s), where the BEM diffraction force is held at its "
            "last value"), stacklevel=3)


@njit(cache=True)
def diffraction_sum(c, kx, ky, omega, beta, t, d0, d1, psi, dirs, G):
    """Re Σ_i c_i e^{i(kx_i Δx + ky_i Δy − ω_i t)} F̂_i(β_i − ψ), (6,) (module docstring).

    c: (n,) complex a_i e^{iφ_i}; kx, ky, omega, beta: (n,) the components' wave-number
    components, frequencies and directions; t [s]; (d0, d1) = Δ [m]; psi [rad];
    dirs: (m,) the BEM directions sorted in [0, 2π); G: (n, m, 6) complex F̂ at the
    components' frequencies and those directions. F̂ is interpolated linearly and
    periodically in the angle (numpy.interp with period 2π does the same per entry).
    Compiled: one pass over the components, no (n, m) temporaries.
    """
    n = c.shape[0]
    m = dirs.shape[0]
    two_pi = 2.0 * math.pi
    out = np.zeros(6)
    for i in range(n):
        b = (beta[i] - psi) % two_pi
        if b < dirs[0]:
            b += two_pi
        k = m - 1
        for q in range(m - 1):
            if dirs[q + 1] > b:
                k = q
                break
        k1 = k + 1 if k + 1 < m else 0
        hi = dirs[k + 1] if k + 1 < m else dirs[0] + two_pi
        w1 = (b - dirs[k]) / (hi - dirs[k])
        ph = kx[i] * d0 + ky[i] * d1 - omega[i] * t
        e = c[i] * complex(math.cos(ph), math.sin(ph))
        for j in range(6):
            out[j] += (e * (G[i, k, j] * (1.0 - w1) + G[i, k1, j] * w1)).real
    return out


class Diffraction(Effect):
    """Diffraction force of the waves on each BEM hull (module docstring).

    Reads: the time, the hulls' poses and the `WettedSurface` result's wetted areas.
    Wrenches: the force on each hull's body, [m_Bo; f] in W.

    Records: ``module_diffraction_force_x, _y, _z`` [N] (W).
    """

    NAME = "diffraction"
    UPSTREAM = ("wetted_surface",)
    uses_time = True

    def __init__(self, hulls, n_areas: int, field: WaveField):
        self.hulls = list(hulls)
        self.field = field
        self.body_indices = tuple(h.body_index for h in self.hulls)
        self._bodies = np.array(self.body_indices, np.int64)
        nh = len(self.hulls)
        # F̂ at the components' frequencies, directions sorted into [0, 2π) for the kernel.
        self._dirs, self._G = [], []
        for h in self.hulls:
            d = np.asarray(h.directions, float) % (2 * math.pi)
            order = np.argsort(d)
            self._dirs.append(np.ascontiguousarray(d[order]))
            self._G.append(np.ascontiguousarray(
                component_coefficients(h, field.omega)[:, order, :]))
        self._beta = np.ascontiguousarray(field.direction, dtype=float)
        # e^{iφ_i} a_i folded in: F_B = Re Σ_i r(t) c_i e^{i(k·Δ − ω t)} G_i(β_i − ψ).
        self._c = field.amplitude * np.exp(1j * field.phase)
        self._p0 = np.array([h.X_WB[:3, :3] @ h.p_BoBcm_B + h.X_WB[:3, 3] for h in self.hulls])
        self._psi0 = np.array([math.atan2(h.X_WB[1, 0], h.X_WB[0, 0]) for h in self.hulls])
        self._p_cm = np.array([h.p_BoBcm_B for h in self.hulls], float).reshape(nh, 3)
        self._S0 = np.array([h.S0 for h in self.hulls])
        self._area = np.array([h.area_index for h in self.hulls], int)
        # The kernel is compiled (or loaded) here, with the build: a run first calls it
        # only once the waves' start-up ramp and the hull's wetting let a force through,
        # which would put the compilation inside the timed simulation.
        for k in range(nh):
            diffraction_sum(self._c, field.kx, field.ky, field.omega, self._beta, 0.0, 0.0,
                            0.0, 0.0, self._dirs[k], self._G[k])
        self.records = module_force_record([h.name for h in self.hulls], "diffraction",
                                           "BEM diffraction force")

    def body_forces(self, t, R_WB, p_WBo, areas) -> np.ndarray:
        """(nh, 6) F_B = [m_Bcm_B; f_B] of every hull at time t (module docstring)."""
        f = self.field
        r = f.ramp_factor(t)
        out = np.zeros((len(self.hulls), 6))
        for k in range(len(self.hulls)):
            s = areas[self._area[k]] / self._S0[k]
            if s <= 0.0 or r == 0.0:
                continue
            R = R_WB[k]
            p_cm = R @ self._p_cm[k] + p_WBo[k]
            d = p_cm - self._p0[k]
            psi = math.atan2(R[1, 0], R[0, 0]) - self._psi0[k]
            out[k] = s * r * diffraction_sum(self._c, f.kx, f.ky, f.omega, self._beta,
                                             float(t), float(d[0]), float(d[1]), psi,
                                             self._dirs[k], self._G[k])
        return out

    def wrenches_of(self, t, R_WB, p_WBo, areas) -> np.ndarray:
        """(nh, 6) [m_Bo; f] in W at time t for the hulls' poses and wetted areas."""
        F_B = self.body_forces(t, R_WB, p_WBo, areas)
        W = np.zeros_like(F_B)
        for k in range(len(self.hulls)):
            R = R_WB[k]
            m, f = R @ F_B[k, :3], R @ F_B[k, 3:]
            W[k, :3] = m + cross3(R @ self._p_cm[k], f)  # the same products as np.cross
            W[k, 3:] = f
        return W

    def calc(self, ev) -> np.ndarray:
        R, p = ev.pose(self._bodies)
        return self.wrenches_of(ev.t, R, p, ev.results["wetted_surface"].wetted_area)

    @staticmethod
    def from_scenario(s, model) -> DiffractionSpec | None:
        """Present in waves for the hulls on the `bem` model."""
        field = model.wave_field
        if field.is_still:
            return None
        hulls = [DiffractionHull(h.name, h.body_index, h.p_BoBcm_B, h.S0, h.area_index,
                                 np.asarray(h.coefficients.X_WB, float), h.coefficients.omega,
                                 h.coefficients.directions, h.coefficients.F_diffraction)
                 for h in HullModels.of(model).bem_hulls]
        for h in hulls:
            warn_beyond_bem_frequencies(h, field)
        return DiffractionSpec(tuple(hulls)) if hulls else None

    @classmethod
    def build(cls, spec: DiffractionSpec, model, wetted_surface) -> Diffraction:
        return cls(list(spec.hulls), len(wetted_surface.bodies), model.wave_field)
