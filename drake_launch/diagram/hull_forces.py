"""`HullForces`: the one system that evaluates every effect from one read of the plant.

Per evaluation it reads the plant's state, sets its own plant context to it, and takes
each moving body's pose X_WB and spatial velocity V_WB once (`Evaluation`); then it calls
every effect (`forces/effect.py`) in order, copies their wrench rows into one array, sums
them per body (`wrench_sum.sum_rows`, the row order of the effects) and, when there is an
inertia solve (the added mass, a prescribed ship), hands it the sums. All of that is one
cache entry (`Pass`); every output port, the derivatives of the effects' own states and
the recorder's reads come from it. Users' own LeafSystems join through input ports: a
`wrenches` vector (`ports.declare_force_outputs`) or a `spatial_force` list.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from drake_launch.forces.ports import ForceList
from drake_launch.forces.wrench_sum import sum_rows
from drake_launch.waves.field import WaveSnapshot


class Evaluation:
    """What every effect reads in one evaluation; arrays indexed by BodyIndex, in W.

    Attributes:
        t: time [s]; x: the plant's [q; v]; v: its generalized velocities.
        X_WB (nb, 3, 4): [R_WB | p_WBo] of every body (world: identity, zero), and the
            same as R_WB (nb, 3, 3) and p_WBo (nb, 3).
        V_WB (nb, 6): [ω_WB; v_WBo] of every body at its origin, and the same as w_WB,
            v_WBo (nb, 3).
        waves: the `WaveSnapshot` at t.
        states: effect name → its own continuous states (a view).
        results: effect name → its result, for the effects evaluated so far.
        plant_context: the host's plant context, set to x (for Drake's own quantities:
            mass matrix, Jacobians, biases).
    """

    __slots__ = ("t", "x", "v", "X_WB", "V_WB", "R_WB", "p_WBo", "w_WB", "v_WBo", "waves",
                 "states", "results", "plant_context", "_gathered")

    def _set_kinematics(self, X_WB, V_WB):
        """Take [R | p] (nb, 3, 4) and [ω; v] (nb, 6) of every body."""
        self.X_WB, self.V_WB = X_WB, V_WB
        self.R_WB = np.ascontiguousarray(X_WB[:, :, :3])
        self.p_WBo = np.ascontiguousarray(X_WB[:, :, 3])
        self.w_WB = np.ascontiguousarray(V_WB[:, :3])
        self.v_WBo = np.ascontiguousarray(V_WB[:, 3:])
        self._gathered = {}

    @classmethod
    def of_arrays(cls, R_WB, p_WBo, w_WB=None, v_WBo=None, t: float = 0.0, x=None,
                  waves=None, states=None, plant_context=None, nq: int | None = None
                  ) -> Evaluation:
        """An evaluation built by hand (tests, users' studies): poses and velocities of
        every body (row = BodyIndex), zero velocities and still water by default; ``x``
        the plant's [q; v] with ``nq`` positions (v = x[nq:])."""
        ev = cls()
        p = np.asarray(p_WBo, float).reshape(-1, 3)
        n = len(p)
        X = np.zeros((n, 3, 4))
        X[:, :, :3], X[:, :, 3] = np.asarray(R_WB, float).reshape(n, 3, 3), p
        V = np.zeros((n, 6))
        if w_WB is not None:
            V[:, :3] = np.asarray(w_WB, float).reshape(n, 3)
        if v_WBo is not None:
            V[:, 3:] = np.asarray(v_WBo, float).reshape(n, 3)
        ev._set_kinematics(X, V)
        ev.t = float(t)
        ev.x = np.zeros(0) if x is None else np.asarray(x, float)
        ev.v = ev.x[nq:] if nq is not None else np.zeros(0)
        ev.waves = WaveSnapshot.model() if waves is None else waves
        ev.states = dict(states or {})
        ev.results = {}
        ev.plant_context = plant_context
        return ev

    def pose(self, body_indices):
        """(R_WB (n, 3, 3), p_WBo (n, 3)) of the bodies ``body_indices`` (an int array),
        fresh contiguous arrays gathered once per evaluation for each index array."""
        key = ("pose", id(body_indices))
        got = self._gathered.get(key)
        if got is None or got[0] is not body_indices:  # (an id reused by a new array)
            got = self._gathered[key] = (body_indices, self.R_WB.take(body_indices, axis=0),
                                         self.p_WBo.take(body_indices, axis=0))
        return got[1], got[2]

    def velocity(self, body_indices):
        """(ω_WB (n, 3), v_WBo (n, 3)) of the bodies ``body_indices`` (an int array),
        gathered once per evaluation for each index array."""
        key = ("velocity", id(body_indices))
        got = self._gathered.get(key)
        if got is None or got[0] is not body_indices:
            got = self._gathered[key] = (body_indices, self.w_WB.take(body_indices, axis=0),
                                         self.v_WBo.take(body_indices, axis=0))
        return got[1], got[2]


class Pass(NamedTuple):
    """One evaluation of the host: the `Evaluation`, every wrench row (effects in order,
    then the users' systems), the net [m_Bo; f] per body of ``HullForces.body_indices``
    and the inertia solve's solution (or None)."""

    ev: Evaluation
    rows: np.ndarray
    net: np.ndarray
    solution: object


class HullForces(LeafSystem):
    """Every effect of a launch in one system (module docstring).

    Input ports:
        state: the plant's [q; v].
        wave_field: ``WaveSnapshot`` from `Waves`.
        <name>_wrenches: the `wrenches` output of a user's force system <name>.
        applied_spatial_force: the lists of users' systems with no `wrenches` output.

    Output ports:
        spatial_force: one ``ExternallyAppliedSpatialForce`` per loaded body (net, at Bo,
            in W); the plant's input when there is no inertia solve.
        body_wrenches: the same as [m_Bo; f] per body of ``body_indices``.
        generalized_force: with an inertia solve, τ for the plant's
            `applied_generalized_force` (it carries every force).
        <effect>.wrenches, <effect>.<output>: each effect's rows and outputs (records).

    Continuous state: the effects' own states, stacked in effect order.
    """

    NAME = "hull_forces"

    def __init__(self, plant, effects, solve=None, extra_wrenches=(), list_forces=False):
        """``effects``: `Effect` objects in evaluation order; ``solve``: an inertia solve
        (`hydro.added_mass.AddedMass`) or None; ``extra_wrenches``: (name, body indices)
        of users' systems with a `wrenches` output; ``list_forces``: declare the
        `applied_spatial_force` input for users' systems with only a list."""
        super().__init__()
        self.plant = plant
        self.effects = list(effects)
        self.solve = solve
        self._ctx = plant.CreateDefaultContext()
        nx, nb_all = plant.num_multibody_states(), plant.num_bodies()
        self._nq = plant.num_positions()
        self._nb_all = nb_all
        # Bodies welded to the world have a constant pose and no velocity: read once.
        welded = {int(b.index()) for b in plant.GetBodiesWeldedTo(plant.world_body())}
        self._moving = [(i, plant.get_body(BodyIndex(i))) for i in range(nb_all)
                        if i not in welded]
        self._X0 = np.zeros((nb_all, 3, 4))
        for i in range(nb_all):
            X = plant.EvalBodyPoseInWorld(self._ctx, plant.get_body(BodyIndex(i)))
            self._X0[i] = X.GetAsMatrix34()
        self._R0 = np.ascontiguousarray(self._X0[:, :, :3])
        self._p0 = np.ascontiguousarray(self._X0[:, :, 3])
        # Wrench rows: each force effect's, then each user system's, in that order.
        rows, self._spans = [], []
        for e in self.effects:
            b = [int(i) for i in e.body_indices]
            self._spans.append((len(rows), len(rows) + len(b)))
            rows += b
        self._extra = []
        for name, body_indices in extra_wrenches:
            b = [int(i) for i in body_indices]
            port = self.DeclareVectorInputPort(f"{name}_wrenches", BasicVector(6 * len(b)))
            self._extra.append((port, len(rows), len(rows) + len(b)))
            rows += b
        self.body_indices = list(dict.fromkeys(rows))
        self._slot = np.array([self.body_indices.index(i) for i in rows], np.int64)
        self._n_rows = len(rows)
        self._nb = len(self.body_indices)
        self._calls = [(e, b > a) for e, (a, b) in zip(self.effects, self._spans, strict=True)]
        self._forces = ForceList(self.body_indices)
        # Continuous states of the effects.
        self._state_spans = {}
        n = 0
        for e in self.effects:
            if e.num_states:
                self._state_spans[e.NAME] = (n, n + e.num_states)
                n += e.num_states
        self.num_effect_states = n
        if n:
            self.DeclareContinuousState(n)
        self._state = self.DeclareVectorInputPort("state", BasicVector(nx))
        self._waves = self.DeclareAbstractInputPort("wave_field",
                                                    AbstractValue.Make(WaveSnapshot.model()))
        self._lists = None
        if list_forces:
            self._lists = self.DeclareAbstractInputPort(
                "applied_spatial_force", AbstractValue.Make([ExternallyAppliedSpatialForce()]))
        prereq = {self.input_port_ticket(p.get_index())
                  for p in [self._state, self._waves] + [e[0] for e in self._extra]
                  + ([self._lists] if self._lists is not None else [])}
        if n:
            prereq.add(self.xc_ticket())
        if any(e.uses_time for e in self.effects) or getattr(solve, "uses_time", False):
            prereq.add(self.time_ticket())
        self._pass = self.DeclareCacheEntry(
            "pass", ValueProducer(lambda: AbstractValue.Make(()), self._calc_pass),
            prerequisites_of_calc=prereq)
        ticket = {self._pass.ticket()}
        nb = len(self.body_indices)
        self.DeclareAbstractOutputPort(
            "spatial_force", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            lambda c, out: out.set_value(self._forces.from_rows(self._pass.Eval(c).net)),
            prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort(
            "body_wrenches", BasicVector(6 * nb),
            lambda c, out: out.SetFromVector(self._pass.Eval(c).net.ravel()),
            prerequisites_of_calc=ticket)
        if solve is not None:
            solve.bind(self.body_indices)
            self.DeclareVectorOutputPort(
                "generalized_force", BasicVector(plant.num_velocities()),
                lambda c, out: out.SetFromVector(self._pass.Eval(c).solution.tau),
                prerequisites_of_calc=ticket)
        # Each effect's rows and outputs, and the solve's.
        self._record_ports = []
        for k, e in enumerate(self.effects):
            a, b = self._spans[k]
            if b > a:
                self.DeclareVectorOutputPort(
                    f"{e.NAME}.wrenches", BasicVector(6 * (b - a)),
                    lambda c, out, a=a, b=b: out.SetFromVector(
                        self._pass.Eval(c).rows[a:b].ravel()),
                    prerequisites_of_calc=ticket)
            for name, size in e.outputs.items():
                self.DeclareVectorOutputPort(
                    f"{e.NAME}.{name}", BasicVector(size),
                    lambda c, out, e=e, name=name: out.SetFromVector(
                        e.output(name, self._pass.Eval(c).ev.results[e.NAME])),
                    prerequisites_of_calc=ticket)
            self._record_ports += [(f"{e.NAME}.{r.port}", e.NAME, r) for r in e.records]
        if solve is not None:
            for name, size in solve.outputs.items():
                self.DeclareVectorOutputPort(
                    f"{solve.NAME}.{name}", BasicVector(size),
                    lambda c, out, name=name: out.SetFromVector(
                        solve.output(name, self._pass.Eval(c).solution)),
                    prerequisites_of_calc=ticket)
            self._record_ports += [(f"{solve.NAME}.{r.port}", solve.NAME, r)
                                   for r in solve.records]

    # -- named port getters -----------------------------------------------------------------

    def get_state_input_port(self):
        return self._state

    def get_wave_field_input_port(self):
        return self._waves

    def get_spatial_force_output_port(self):
        return self.GetOutputPort("spatial_force")

    def get_generalized_force_output_port(self):
        return self.GetOutputPort("generalized_force")

    def record_ports(self) -> list:
        """(port name, effect name, Record) of every record of the effects and the solve."""
        return list(self._record_ports)

    def continuous_state_names(self) -> list[str]:
        """``<effect>.x<i>`` of every effect state, in state order."""
        names = []
        for name, (a, b) in self._state_spans.items():
            names += [f"{name}.x{i}" for i in range(b - a)]
        return names

    # -- the evaluation -----------------------------------------------------------------

    def evaluation(self, context) -> Evaluation:
        """The `Evaluation` of the context's inputs (poses and velocities of every body)."""
        plant, ctx = self.plant, self._ctx
        x = self._state.Eval(context)
        plant.SetPositionsAndVelocities(ctx, x)
        ev = Evaluation()
        ev.t = context.get_time()
        ev.x = x
        ev.v = x[self._nq:]
        X, V = self._X0.copy(), np.zeros((self._nb_all, 6))
        R, p = self._R0.copy(), self._p0.copy()
        w, v = np.zeros((self._nb_all, 3)), np.zeros((self._nb_all, 3))
        for i, body in self._moving:
            M = X[i] = plant.EvalBodyPoseInWorld(ctx, body).GetAsMatrix34()
            R[i], p[i] = M[:, :3], M[:, 3]
            Vi = V[i] = plant.EvalBodySpatialVelocityInWorld(ctx, body).get_coeffs()
            w[i], v[i] = Vi[:3], Vi[3:]
        ev.X_WB, ev.V_WB, ev.R_WB, ev.p_WBo, ev.w_WB, ev.v_WBo = X, V, R, p, w, v
        ev._gathered = {}
        ev.waves = self._waves.Eval(context)
        ev.states = {}
        if self.num_effect_states:
            xc = context.get_continuous_state_vector().CopyToVector()
            ev.states = {n: xc[a:b] for n, (a, b) in self._state_spans.items()}
        ev.results = {}
        ev.plant_context = ctx
        return ev

    def evaluate(self, context) -> Pass:
        """The `Pass` at ``context`` (this system's context), from the cache."""
        return self._pass.Eval(context)

    def _calc_pass(self, context, value):
        value.set_value(self.calc_pass(context))

    def calc_pass(self, context) -> Pass:
        ev = self.evaluation(context)
        results = ev.results
        parts = []
        for e, with_rows in self._calls:
            result = results[e.NAME] = e.calc(ev)
            if with_rows:
                parts.append(e.wrenches(result))
        for port, _, _ in self._extra:
            parts.append(port.Eval(context).reshape(-1, 6))
        rows = np.concatenate(parts) if parts else np.zeros((0, 6))
        net = sum_rows(rows, self._slot, self._nb)
        solution = None
        if self.solve is not None:
            lists = self._lists.Eval(context) if self._lists is not None else ()
            solution = self.solve.solve(ev, net, lists)
        return Pass(ev, rows, net, solution)

    def DoCalcTimeDerivatives(self, context, derivatives):
        if not self.num_effect_states:
            return
        p = self._pass.Eval(context)
        xdot = np.empty(self.num_effect_states)
        for e in self.effects:
            if e.NAME in self._state_spans:
                a, b = self._state_spans[e.NAME]
                xdot[a:b] = e.derivatives(p.ev, p.ev.results[e.NAME])
        derivatives.get_mutable_vector().SetFromVector(xdot)

    @staticmethod
    def AddToBuilder(builder, plant, effects, waves, solve=None, extras=(),
                     name: str = "hull_forces") -> HullForces:
        """Add the host of ``effects`` and connect the plant's state and the sea.

        ``waves``: the `Waves` system; ``extras``: users' LeafSystems with a `wrenches`
        output (and ``wrench_body_indices``) or a `spatial_force` list. The host's force
        output is not connected to the plant here (`diagram/launch_diagram.py` does it).
        """
        with_rows = [f for f in extras if hasattr(f, "wrench_body_indices")]
        lists = [f for f in extras if not hasattr(f, "wrench_body_indices")]
        host = builder.AddNamedSystem(name, HullForces(
            plant, effects, solve, [(f.get_name(), f.wrench_body_indices) for f in with_rows],
            list_forces=bool(lists) and solve is not None))
        builder.Connect(plant.get_state_output_port(), host.get_state_input_port())
        builder.Connect(waves.GetOutputPort("wave_field"), host.get_wave_field_input_port())
        for f in with_rows:
            builder.Connect(f.GetOutputPort("wrenches"),
                            host.GetInputPort(f"{f.get_name()}_wrenches"))
        if lists and solve is not None:
            from pydrake.multibody.plant import ExternallyAppliedSpatialForceMultiplexer

            mux = builder.AddNamedSystem("hull_forces_lists",
                                         ExternallyAppliedSpatialForceMultiplexer(len(lists)))
            for i, f in enumerate(lists):
                builder.Connect(f.GetOutputPort("spatial_force"), mux.get_input_port(i))
            builder.Connect(mux.get_output_port(), host.GetInputPort("applied_spatial_force"))
        return host


class EffectSystem(HullForces):
    """One effect as a LeafSystem of its own: a user's force (``extra_forces`` of
    `make_launch_diagram`) or a test's. Ports as `HullForces`, plus the effect's rows as
    `wrenches` (``wrench_body_indices`` their bodies), so that the launch's host sums it
    with the others."""

    def __init__(self, plant, effect):
        super().__init__(plant, [effect])
        self.effect = effect
        self.wrench_body_indices = [int(i) for i in effect.body_indices]
        self.DeclareVectorOutputPort(
            "wrenches", BasicVector(6 * len(self.wrench_body_indices)),
            lambda c, out: out.SetFromVector(self._pass.Eval(c).rows.ravel()),
            prerequisites_of_calc={self._pass.ticket()})

    @staticmethod
    def AddToBuilder(builder, plant, effect, waves=None, name=None) -> EffectSystem:
        """Add ``effect`` as its own system, reading the plant's state and ``waves`` (a
        `Waves` system; still water when None)."""
        sys_ = builder.AddSystem(EffectSystem(plant, effect))
        sys_.set_name(name or effect.NAME)
        builder.Connect(plant.get_state_output_port(), sys_.get_state_input_port())
        if waves is not None:
            builder.Connect(waves.GetOutputPort("wave_field"), sys_.get_wave_field_input_port())
        else:
            from pydrake.systems.primitives import ConstantValueSource

            still = builder.AddSystem(ConstantValueSource(
                AbstractValue.Make(WaveSnapshot.model())))
            builder.Connect(still.get_output_port(), sys_.get_wave_field_input_port())
        return sys_
