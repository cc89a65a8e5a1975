"""`Radiation`: the radiation memory force on each `bem` hull, an effect with states.

Each hull's fit (`bem.memory.RadiationFit`) runs as ẋ = A_r x + B_r g_in V_B,
F_B = −g_out C_r x, with V_B = [ω_B; v_Bcm_B] and F_B = [m_Bcm_B; f_B] in body axes B at
the centre of mass Bcm, S the hull's wetted area and S0 its reference value:
g_in = g_out = √(S/S0) (``wetting="split"``: no memory gathered while dry, passive for
any S(t)) or g_in = 1, g_out = S/S0 (``"output"``). All hulls' blocks are stacked and run
through compiled O(n) loops (`compact_realisation`); the wrench is turned to W with its
moment about the body origin Bo. The states are integrated scaled, x' = STATE_SCALE x.
docs/radiation.md: the force, the fit and the wetting rule.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numba import njit
from scipy.linalg import block_diag

from drake_launch.errors import DrakeLaunchError
from drake_launch.forces.effect import Effect
from drake_launch.forces.records import module_force_record
from drake_launch.hydro.assembly import HullModels
from drake_launch.hydro.bem.memory import RadiationFit


@dataclasses.dataclass(frozen=True)
class RadiationHull:
    """One hull's radiation memory: its body, centre of mass in B, reference wetted area
    S0 [m²], the index of its area in `wetted_area`, and its fit."""

    name: str
    body_index: int
    p_BoBcm_B: np.ndarray
    S0: float
    area_index: int
    fit: RadiationFit


WETTING = ("split", "output")


@njit(cache=True)
def _input_kernel(R, w, v, p_cm, g):
    """(6 nh,) g_k V_B,k of each hull k: V_B = [R_WBᵀ ω; R_WBᵀ v_Bo + ω_B × p_BoBcm_B] (body
    axes, at Bcm) from the world-frame ω_WB, v_WBo."""
    nh = R.shape[0]
    u = np.empty(6 * nh)
    for k in range(nh):
        wb = R[k].T @ w[k]
        vb = R[k].T @ v[k]
        p = p_cm[k]
        vb[0] += wb[1] * p[2] - wb[2] * p[1]
        vb[1] += wb[2] * p[0] - wb[0] * p[2]
        vb[2] += wb[0] * p[1] - wb[1] * p[0]
        u[6 * k:6 * k + 3] = g[k] * wb
        u[6 * k + 3:6 * k + 6] = g[k] * vb
    return u


@njit(cache=True)
def _derivative_kernel(x, R, w, v, p_cm, g, diag, off, partner, b, inp):
    """ẋ = A_r x + B_r u, u = g V_B (`_input_kernel`), with A_r, B_r in the compact form of
    `compact_realisation`: ẋ_k = a_kk x_k + a_k,partner x_partner + b_k u_inp(k)."""
    u = _input_kernel(R, w, v, p_cm, g)
    xd = np.empty(x.size)
    for k in range(x.size):
        xd[k] = diag[k] * x[k] + off[k] * x[partner[k]] + b[k] * u[inp[k]]
    return xd


@njit(cache=True)
def _output_kernel(x, c, out, n_out):
    """y = C_r x in the compact form: y_out(k) += c_k x_k."""
    y = np.zeros(n_out)
    for k in range(x.size):
        y[out[k]] += c[k] * x[k]
    return y


@njit(cache=True)
def _wrench_kernel(R, x, c, out, p_cm, g):
    """(nh, 6) [m_Bo; f] in W of F_B = −g_k y_k ([m_Bcm_B; f_B], y = C_r x): turned by R_WB,
    the moment shifted to Bo, m_Bo = m_Bcm + (R p_BoBcm_B) × f."""
    nh = R.shape[0]
    y = _output_kernel(x, c, out, 6 * nh)
    res = np.empty((nh, 6))
    for k in range(nh):
        m = -g[k] * (R[k] @ y[6 * k:6 * k + 3])
        f = -g[k] * (R[k] @ y[6 * k + 3:6 * k + 6])
        r = R[k] @ p_cm[k]
        res[k, 0] = m[0] + r[1] * f[2] - r[2] * f[1]
        res[k, 1] = m[1] + r[2] * f[0] - r[0] * f[2]
        res[k, 2] = m[2] + r[0] * f[1] - r[1] * f[0]
        res[k, 3:] = f
    return res


def compact_realisation(A, B, C):
    """(diag, off, partner, b, inp, c, out) of a block-diagonal realisation with 1 × 1 and
    2 × 2 blocks, one input per state row and one output per state column (the form of
    `RadiationFit.state_space`, stacked over hulls): the derivative and output loops are
    then O(n) instead of dense products. (Dense A_r x costs ~5 µs alone and, through
    OpenBLAS's threads on a loaded 2-core machine, up to ~300 µs.) Raises if the matrices
    are not of that form."""
    n = A.shape[0]
    diag = np.diag(A).copy()
    offd = A - np.diag(diag)
    partner = np.arange(n)
    nz = np.abs(offd) > 0
    if np.any(nz.sum(axis=1) > 1) or np.any((np.abs(B) > 0).sum(axis=1) > 1) \
            or np.any((np.abs(C) > 0).sum(axis=0) > 1):
        raise DrakeLaunchError("radiation: the realisation is not in block-diagonal form")
    rows, cols = np.nonzero(nz)
    partner[rows] = cols
    off = offd[np.arange(n), partner]
    inp = np.argmax(np.abs(B), axis=1)
    b = B[np.arange(n), inp]
    out = np.argmax(np.abs(C), axis=0)
    c = C[out, np.arange(n)]
    return diag, off, partner, b, inp, c, out


@dataclasses.dataclass(frozen=True)
class RadiationSpec:
    """The hulls' fits and the wetting rule (`Radiation`)."""

    hulls: tuple
    wetting: str = "split"


#: Scale of the memory's states in the Diagram, x' = c x. Drake's error control weighs
#: every continuous state alike, in its own units (pydrake exposes no state weights), so
#: the fitted states (up to ~6 in scenario 1 with BEM) would set the step size themselves
#: although their only effect, the force C_r x, is already controlled through the motion
#: it changes: scenario 1 with BEM took 285 steps at the default accuracy with c = 1 and
#: takes 248 with c = 1e-2 (as with 1e-4: the states are then below the control's
#: resolution), the launch's figures moving by less than 0.6 % (the peak contact force,
#: a sharp peak sampled at the steps; water entry by 1e-11 s). Linearisations and modes
#: do not depend on it (a similarity transform).
STATE_SCALE = 1e-2


class Radiation(Effect):
    """Radiation memory force of each hull, an effect with continuous states (module
    docstring).

    Reads: the hulls' poses and velocities, the `WettedSurface` result's wetted areas.

    State: the stacked states x of every hull's realisation (hull order, then entry
    order), ẋ = A_r x + B_r g_in V_B with V_B = [ω_B; v_Bcm_B] in body axes.

    Wrenches: the memory force on each hull's body, [m_Bo; f] in W. Output
    ``radiation_force``: F_B = −g_out C_r x of each hull in turn, [m_Bcm_B; f_B] in body
    axes about Bcm (6 per hull).

    g_in = g_out = √(S/S0) (``wetting="split"``) or g_in = 1, g_out = S/S0
    (``"output"``).

    Records: ``module_radiation_force_x, _y, _z`` [N] (W).
    """

    NAME = "radiation"
    UPSTREAM = ("wetted_surface",)

    def __init__(self, hulls, n_areas: int, wetting: str = "split"):
        if wetting not in WETTING:
            raise DrakeLaunchError(
                f"radiation: wetting must be one of {', '.join(WETTING)}, not {wetting!r}")
        self.hulls = list(hulls)
        if not self.hulls:
            raise DrakeLaunchError("radiation: no hull given")
        self.body_indices = tuple(int(h.body_index) for h in self.hulls)
        if len(set(self.body_indices)) != len(self.body_indices):
            raise DrakeLaunchError("radiation: two hulls on one body (give one fit per body)")
        self._bodies = np.array(self.body_indices, np.int64)
        self.wetting = wetting
        nh = len(self.hulls)
        blocks = [h.fit.state_space for h in self.hulls]
        # The states are integrated as x' = STATE_SCALE x (B' = c B_r, C' = C_r / c: the
        # same force), see STATE_SCALE.
        self.A = block_diag(*[b[0] for b in blocks])
        self.B = block_diag(*[b[1] for b in blocks]) * STATE_SCALE  # (n, 6 nh)
        self.C = block_diag(*[b[2] for b in blocks]) / STATE_SCALE  # (6 nh, n)
        (self._diag, self._off, self._partner, self._b, self._inp, self._c,
         self._out) = compact_realisation(self.A, self.B, self.C)
        self.n_states = self.num_states = int(self.A.shape[0])
        self._p_cm = np.array([h.p_BoBcm_B for h in self.hulls], float).reshape(nh, 3)
        self._S0 = np.array([h.S0 for h in self.hulls], float)
        self._area_index = np.array([h.area_index for h in self.hulls], int)
        if np.any(self._S0 <= 0.0) or np.any(self._area_index < 0) \
                or np.any(self._area_index >= n_areas):
            raise DrakeLaunchError("radiation: every hull needs S0 > 0 and an area index "
                                   f"in [0, {n_areas})")
        self.outputs = {"radiation_force": 6 * nh}
        self.records = module_force_record([h.name for h in self.hulls], "radiation",
                                           "radiation memory force")

    # -- pieces, each a pure function of arrays ---------------------------------------------

    def gains(self, areas):
        """(g_in, g_out) per hull from the wetted areas (class docstring)."""
        s = np.maximum(np.asarray(areas, float)[self._area_index] / self._S0, 0.0)
        if self.wetting == "split":
            g = np.sqrt(s)
            return g, g
        return np.ones_like(s), s

    def body_velocities(self, R, w, v):
        """(nh, 6) V_B = [R_WBᵀ ω; R_WBᵀ v_Bo + ω_B × p_BoBcm_B] of each hull (body axes,
        at Bcm), from the world-frame ω_WB and v_WBo."""
        return _input_kernel(R, w, v, self._p_cm, np.ones(len(self.hulls))).reshape(-1, 6)

    def body_force(self, x, g_out) -> np.ndarray:
        """(nh, 6) F_B = −g_out C_r x, [m_Bcm_B; f_B] per hull in body axes."""
        y = _output_kernel(x, self._c, self._out, 6 * len(self.hulls))
        return -y.reshape(-1, 6) * g_out[:, None]

    def state_derivative(self, x, R, w, v, g_in) -> np.ndarray:
        """ẋ = A_r x + B_r (g_in V_B) for the hulls' R_WB, ω_WB, v_WBo (nh, ...)."""
        return _derivative_kernel(x, R, w, v, self._p_cm, g_in, self._diag, self._off,
                                  self._partner, self._b, self._inp)

    def wrenches_of(self, x, R, g_out) -> np.ndarray:
        """(nh, 6) [m_Bo; f] of each hull's body in W: F_B turned by R_WB, the moment
        shifted from Bcm to Bo, m_Bo = m_Bcm + (R p_BoBcm_B) × f."""
        return _wrench_kernel(R, x, self._c, self._out, self._p_cm, g_out)

    # -- the host's calls -------------------------------------------------------------------

    def calc(self, ev):
        """(x, R_WB, g_in, g_out) of the evaluation."""
        R, _ = ev.pose(self._bodies)
        g_in, g_out = self.gains(ev.results["wetted_surface"].wetted_area)
        return ev.states[self.NAME], R, g_in, g_out

    def wrenches(self, result) -> np.ndarray:
        x, R, _, g_out = result
        return self.wrenches_of(x, R, g_out)

    def derivatives(self, ev, result) -> np.ndarray:
        x, R, g_in, _ = result
        w, v = ev.velocity(self._bodies)
        return self.state_derivative(x, R, w, v, g_in)

    def output(self, name: str, result) -> np.ndarray:
        if name == "radiation_force":
            x, _, _, g_out = result
            return self.body_force(x, g_out).reshape(-1)
        raise KeyError(name)

    @staticmethod
    def from_scenario(s, model) -> RadiationSpec | None:
        """Present with `effects.radiation` for the hulls on the `bem` model (wetted
        panels needed: hydrostatics or drag)."""
        if not (s.effects.radiation and (s.effects.hydrostatics or s.effects.drag)):
            return None
        hm = HullModels.of(model)
        hulls = [RadiationHull(h.name, h.body_index, h.p_BoBcm_B, h.S0, h.area_index,
                               hm.radiation_fits[h.name]) for h in hm.bem_hulls]
        if not hulls:
            return None
        return RadiationSpec(tuple(hulls), s.hydrodynamics.radiation_wetting)

    @classmethod
    def build(cls, spec: RadiationSpec, model, wetted_surface) -> Radiation:
        """The hulls' area indices follow ``wetted_surface``'s `wetted_area` order."""
        return cls(list(spec.hulls), len(wetted_surface.bodies), spec.wetting)
