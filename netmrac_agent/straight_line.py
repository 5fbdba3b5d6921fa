"""A group's round as straight-line Python, generated once from its AgentSet's matrices.

:class:`~netmrac.agent.dynamics.AgentSet` evaluates a round with about 40 numpy calls on
arrays of 4-12 numbers, and each call costs its dispatch (0.5-1 us) whatever it computes. A
node's round is that small. :func:`round_source` emits the *same* linear map as Python source
instead -- every coefficient read from the AgentSet (``K``, ``c_0``, ``K_h``, ``B_S``,
``C_y``, ``U``, beta and the tuner) and from the group's weights (Eq. 3, Eq. 22), inlined as
a literal, zero entries dropped -- and compiles it once. Nothing here derives an equation:
the arithmetic follows :class:`~netmrac.agent.integrator.RK4Stepper`'s scaled stages term by
term (the same products, in the same order where numpy's is known), so the two agree to
rounding; ``tests/agent/test_straight_line.py`` holds them to 1e-13 over long random
runs for every tuner, error form, normalisation and bias.

The generated functions work on the state as a list of Python floats (``q``, in AgentSet
order) and return plain floats, so the round of a node never touches numpy.
"""
from __future__ import annotations

import linecache
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from netmrac.agent.dynamics import AgentSet
from netmrac.agent.integrator import RK4_WEIGHTS
from netmrac.model.defaults import DIVERGENCE_BOUND

MAX_STRAIGHT_LINE_STATES = 2000
"""States of a set up to which its round is generated (beyond it the numpy form is cheaper
to build and no slower per state)."""


@dataclass(frozen=True)
class GroupLayout:
    """What a group of agents (one process) needs besides its AgentSet: who it hears.

    Attributes
    ----------
    ids : list of int
        The members, in configs order (the rows of every array here).
    remote_y, remote_e : list of int
        Agents outside the group whose y a member hears; agents outside the group that listen
        to a member (their e enters g, Laplacian error form only).
    weights : ndarray (G, G + len(remote_y))
        Rows of A_m over [members, remote_y] (Eq. 3).
    weights_into : ndarray (G, G + len(remote_e))
        w_ki of the listeners k over [members, remote_e] (Eq. 22); zero with the local form.
    leader_weights : ndarray (G,)
        w_il.
    """

    ids: list
    remote_y: list
    remote_e: list
    weights: np.ndarray
    weights_into: np.ndarray
    leader_weights: np.ndarray
    laplacian: bool

    @classmethod
    def of(cls, configs: Sequence) -> "GroupLayout":
        """The layout of the agents ``configs`` (AgentConfig, same controller)."""
        ids = [c.agent_id for c in configs]
        laplacian = configs[0].ctrl.error_form == "laplacian"
        members = set(ids)
        remote_y = sorted({j for c in configs for j in c.in_weights} - members)
        remote_e = sorted({k for c in configs for k in c.out_weights} - members) \
            if laplacian else []
        y_col = {j: n for n, j in enumerate(ids + remote_y)}
        e_col = {k: n for n, k in enumerate(ids + remote_e)}
        G = len(ids)
        weights = np.zeros((G, len(y_col)))
        weights_into = np.zeros((G, len(e_col)))
        for n, c in enumerate(configs):
            for j, w in c.in_weights.items():
                weights[n, y_col[j]] = w
            if laplacian:
                for k, w in c.out_weights.items():
                    weights_into[n, e_col[k]] = w
        return cls(ids, remote_y, remote_e, weights, weights_into,
                   np.array([c.leader_weight for c in configs]), laplacian)


def _num(value: float) -> str:
    """A float as an exact Python literal."""
    return repr(float(value))


def _sum(terms: list[tuple[float, str]], constant: str | None = None) -> str:
    """``constant + c_0 x_0 + c_1 x_1 + ...`` left to right, zero terms already dropped."""
    parts = [] if constant is None else [constant]
    for coef, name in terms:
        if coef == 1.0:
            term = name
        elif coef == -1.0:
            term = f"-{name}"
        else:
            term = f"{_num(coef)}*{name}"
        parts.append(term)
    if not parts:
        return "0.0"
    text = parts[0]
    for term in parts[1:]:
        text += f" - {term[1:]}" if term.startswith("-") else f" + {term}"
    return text


def _row(matrix: np.ndarray, row: int, names: Sequence[str]) -> list[tuple[float, str]]:
    return [(float(matrix[row, j]), names[j]) for j in np.flatnonzero(matrix[row])]


class _Emitter:
    """Builds the source of one generated function."""

    def __init__(self):
        self.lines: list[str] = []
        self.count = 0
        self.known: dict[str, str] = {}    # expression -> the local that holds it

    def let(self, expr: str, prefix: str) -> str:
        """A local holding ``expr`` (``expr`` itself when it is a bare name or literal; the
        same local for the same expression, e.g. the B and vartheta rows of theta^T eta)."""
        if expr.isidentifier() or _is_literal(expr):
            return expr
        if expr not in self.known:
            self.count += 1
            self.known[expr] = name = f"{prefix}{self.count}"
            self.lines.append(f"{name} = {expr}")
        return self.known[expr]

    def assign_state(self, names: list[str], exprs: list[str]) -> None:
        """``names = exprs`` at once; what was known of the old values is forgotten."""
        self.lines.append(f"({', '.join(names)},) = ({', '.join(exprs)},)")
        self.known.clear()


def _is_literal(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


class _Program:
    """The pieces of a group's round, in AgentSet's terms, for the emitters below."""

    def __init__(self, fs: AgentSet, layout: GroupLayout, dt: float):
        self.fs, self.layout = fs, layout
        h = 0.5 * dt                      # RK4Stepper's stage factor: a_j = (dt/2) f(stage j)
        self.row_scale = np.full(fs.rows, h)
        self.row_scale[:fs.gain_size] = 1.0
        self.K = fs.linear_map_dense * self.row_scale[:, None]
        self.BS = h * fs.input_map
        self.beta = float(np.array(h * fs.ctrl.beta))
        self.q = [f"q{i}" for i in range(fs.nq)]

    def outputs(self, em: _Emitter, names: Sequence[str]) -> list[str]:
        """y_i = C_i x_i + v_y of each member (Eq. 1)."""
        fs = self.fs
        out = []
        for a in range(fs.count):
            expr = _sum(_row(fs.output_map, a, names))
            if fs.output_offset[a] != 0.0:
                expr = f"({expr}) + {_num(fs.output_offset[a])}"
            out.append(em.let(expr, "y"))
        return out

    def references(self, em: _Emitter, y: list[str], y_remote: list[str]) -> list[str]:
        """ref_i = sum_j w_ij y_j + w_il y_l (Eq. 3)."""
        lay = self.layout
        cols = y + y_remote
        refs = []
        for a in range(len(y)):
            expr = _sum(_row(lay.weights, a, cols))
            if lay.leader_weights[a] != 0.0:
                expr = f"({expr}) + {_num(lay.leader_weights[a])}*yl" if expr != "0.0" \
                    else f"{_num(lay.leader_weights[a])}*yl"
            refs.append(em.let(expr, "f"))
        return refs

    def errors(self, em: _Emitter, y: list[str], refs: list[str]) -> list[str]:
        """e_i = y_i - ref_i (Eq. 3)."""
        return [em.let(f"{yi} - {fi}", "e") for yi, fi in zip(y, refs)]

    def out_terms(self, em: _Emitter, e: list[str], e_remote: list[str]) -> list[str]:
        """out_i = sum_k w_ki e_k over the listeners k (Eq. 22's L_m^T e = e - out)."""
        cols = e + e_remote
        return [em.let(_sum(_row(self.layout.weights_into, a, cols)), "o")
                for a in range(len(e))]

    def round_constants(self, em: _Emitter, held: list[str]) -> list[str]:
        """Row-scaled c(h) = (c_0 + K_h h) * row_scale for h = [r, ref.., out..]."""
        fs = self.fs
        out = []
        for i in range(fs.rows):
            terms = _row(fs.held_input_map, i, held)
            c0, scale = fs.base_constants[i], self.row_scale[i]
            if not terms:
                out.append(_num(c0 * scale))
                continue
            expr = _sum(terms)
            if c0 != 0.0:
                expr = f"{_num(c0)} + ({expr})"
            if scale != 1.0:
                expr = f"({expr})*{_num(scale)}"
            out.append(em.let(expr, "c"))
        return out

    def rate(self, em: _Emitter, state: list[str], consts: list[str],
             eta: list[str] | None = None) -> tuple[list[str], list[str]]:
        """(dt/2) f(state) as RK4Stepper's scaled rate computes it; also returns eta."""
        fs = self.fs
        ns, npar, count, p = fs.ns, fs.gain_size, fs.count, fs.p
        s = state[:ns]
        K = self.K

        def row(i):
            c = consts[i]
            return _sum(_row(K, i, s), None if c == "0.0" else c)

        if eta is None:
            eta = [em.let(row(k), "n") for k in range(npar)]
        factor = [em.let(row(npar + a), "g") for a in range(count)]   # -gamma sgn(kp) g
        theta = state[ns:ns + npar]
        te = [em.let(f"{theta[k]}*{eta[k]}", "u") if eta[k] != "0.0" else "0.0"
              for k in range(npar)]
        d = []
        for i in range(ns):
            lin = row(npar + count + i)
            bs = em.let(_sum(_row(self.BS, i, te)), "b")   # B and vartheta rows share it
            d.append(em.let(lin if bs == "0.0" else f"({lin}) + {bs}", "d"))
        d_theta, d_xi = [], []
        tuner = fs.ctrl.tuner
        norm = None
        if fs._needs_norm:
            rows = np.hstack((np.ones((fs.norm_sums.shape[0], 1)), fs.norm_sums))
            squares = ["1.0"] + [f"{n}*{n}" for n in eta]
            norm = [em.let(_sum([(float(rows[a, j]), squares[j])
                                 for j in np.flatnonzero(rows[a])]), "N")
                    for a in range(rows.shape[0])]
        beta = _num(self.beta)
        for a in range(count):
            na = None if norm is None else norm[a if len(norm) > 1 else 0]
            for k in range(a * p, (a + 1) * p):
                if tuner == "gradient":
                    d_theta.append(em.let(f"{factor[a]}*{eta[k]}", "d"))
                    continue
                xi = state[ns + npar + k]
                if tuner == "ht1":
                    d_xi.append(em.let(f"{factor[a]}*{eta[k]}", "d"))
                    diff = f"({xi} - {theta[k]})" + ("" if na is None else f"*{na}")
                else:                                  # ht2 (tuners.ht2_rates)
                    step = factor[a] if na is None else f"({factor[a]}/{na})"
                    d_xi.append(em.let(f"{step}*{eta[k]}", "d"))
                    diff = f"({xi} - {theta[k]})"
                d_theta.append(em.let(f"({diff})*{beta}", "d"))
        return d + d_theta + d_xi, eta


    def rk4_finish(self, em: _Emitter, a1: list[str], consts: list[str]) -> None:
        """Stages 2-4 and the update of RK4Stepper.step, given the first stage's rates ``a1``
        (stages q + a1, q + a2, q + 2 a3; q' = q + (a1 + 2 a2 + 2 a3 + a4) / 3)."""
        q = self.q
        t = [em.let(f"{qi} + {ai}", "t") for qi, ai in zip(q, a1)]
        a2, _ = self.rate(em, t, consts)
        t = [em.let(f"{qi} + {ai}", "t") for qi, ai in zip(q, a2)]
        a3, _ = self.rate(em, t, consts)
        t = [em.let(f"{ai}*2.0 + {qi}", "t") for qi, ai in zip(q, a3)]
        a4, _ = self.rate(em, t, consts)
        w = [_num(v) for v in RK4_WEIGHTS]
        new = [f"{qi} + ({w[0]}*{x1} + {w[1]}*{x2} + {w[2]}*{x3} + {w[3]}*{x4})"
               for qi, x1, x2, x3, x4 in zip(q, a1, a2, a3, a4)]
        em.assign_state(q, new)


def round_source(fs: AgentSet, layout: GroupLayout, dt: float, substeps: int) -> str:
    """Python source of ``outputs(q)``, ``errors(q, yl, yr)`` and
    ``step(q, r, yl, yr, er, advance) -> (rows, finite, y)`` for the group's round.

    ``yr``/``er``: the remote y and e in ``layout.remote_y``/``remote_e`` order. ``rows`` is a
    tuple of one list per member in :func:`netmrac.agent.core.sample_names` order (y, e, u, g,
    theta.., xi..) at the round's start; ``step`` then advances ``q`` in place by ``substeps``
    RK4 steps of ``dt`` (not with ``advance`` false), ``finite`` is False once a state has
    left the finite range (|q| >= DIVERGENCE_BOUND, NaN) and ``y`` holds the members' outputs
    at the new state (None without ``advance``).
    """
    prog = _Program(fs, layout, dt)
    ns, npar, count, p = fs.ns, fs.gain_size, fs.count, fs.p
    q = prog.q
    unpack = f"({', '.join(q)},) = q"
    yr = [f"yr[{j}]" for j in range(len(layout.remote_y))]
    er = [f"er[{j}]" for j in range(len(layout.remote_e))]
    src = [f"# generated by netmrac.agent.straight_line: the round of agents {layout.ids}"]

    em = _Emitter()
    y = prog.outputs(em, q)
    src += _function("outputs(q)", [unpack, *em.lines, f"return ({', '.join(y)},)"])

    em = _Emitter()
    y = prog.outputs(em, q)
    e = prog.errors(em, y, prog.references(em, y, yr))
    src += _function("errors(q, yl, yr)", [unpack, *em.lines, f"return ({', '.join(e)},)"])

    em = _Emitter()
    y = prog.outputs(em, q)
    refs = prog.references(em, y, yr)
    e = prog.errors(em, y, refs)
    if layout.laplacian:                  # g_i = e_i - sum_k w_ki e_k (Eq. 22)
        out = prog.out_terms(em, e, er)
        g = [em.let(f"{ei} - {oi}", "e") for ei, oi in zip(e, out)]
    else:
        out, g = ["0.0"] * count, e
    consts = prog.round_constants(em, ["r", *refs, *out])
    a1, eta = prog.rate(em, q, consts)    # the first stage at q: also the sample's eta
    rows = []
    for a in range(count):
        agent = range(a * p, (a + 1) * p)
        u = _sum([(1.0, f"{q[ns + k]}*{eta[k]}") for k in agent if eta[k] != "0.0"])
        xi = [q[ns + npar + k] for k in agent] if fs.has_xi else []
        rows.append(f"[{y[a]}, {e[a]}, {u}, {g[a]}, {', '.join([q[ns + k] for k in agent] + xi)}]")
    sample = [*em.lines, f"rows = ({', '.join(rows)},)", "if not advance:",
              "    return rows, True, None"]
    em.lines = []
    prog.rk4_finish(em, a1, consts)       # the first substep's stages 2-4
    first = em.lines
    loop: list[str] = []
    if substeps > 1:
        em.lines = []
        prog.rk4_finish(em, prog.rate(em, q, consts)[0], consts)
        loop = [f"for _ in range({substeps - 1}):", *("    " + ln for ln in em.lines)]
    em.lines = []
    y_next = prog.outputs(em, q)          # y at the next round, for the next publish
    bound = _num(DIVERGENCE_BOUND)
    finite = " and ".join(f"-{bound} < {qi} < {bound}" for qi in q)
    src += _function("step(q, r, yl, yr, er, advance)",
                     [unpack, *sample, *first, *loop, f"q[:] = ({', '.join(q)},)", *em.lines,
                      f"return rows, {finite}, ({', '.join(y_next)},)"])
    return "\n".join(src) + "\n"


def _function(signature: str, body: list[str]) -> list[str]:
    return ["", f"def {signature}:", *("    " + ln for ln in body)]


class StraightLineCore:
    """The round of a group of agents (one process; a lone agent is a group of one) as
    generated straight-line Python: :class:`~netmrac.agent.group.GroupCore`'s interface and
    numbers, without numpy in the round.

    Parameters
    ----------
    configs : sequence of AgentConfig
        The members, each as its node validated it (same controller, dt and Delta).
    """

    def __init__(self, configs: Sequence):
        from netmrac.agent.core import sample_names

        first = configs[0]
        self.layout = lay = GroupLayout.of(configs)
        self.ids, self.remote_y, self.remote_e = lay.ids, lay.remote_y, lay.remote_e
        self.laplacian = lay.laplacian
        self.set = fs = AgentSet([c.spec for c in configs], first.ctrl)
        self.dt, self.substeps = first.dt, first.substeps
        self.names = sample_names(fs.p, fs.has_xi)
        self.source = round_source(fs, lay, self.dt, self.substeps)
        name = f"<netmrac round of agents {', '.join(map(str, lay.ids))}>"
        namespace: dict = {}
        exec(compile(self.source, name, "exec"), namespace)   # noqa: S102 - our own source
        linecache.cache[name] = (len(self.source), None, self.source.splitlines(True), name)
        self._outputs, self._errors, self._step = (namespace["outputs"], namespace["errors"],
                                                   namespace["step"])
        self.q = fs.q0.tolist()          # the members' state, advanced in place
        self._finite = True
        self._y = self._outputs(self.q)   # the outputs at q (step returns them with the state)

    @classmethod
    def from_scenario(cls, scenario, ids: Sequence[int]) -> "StraightLineCore":
        """The core of agents ``ids`` of ``scenario``, via the ROS parameters their nodes get."""
        from netmrac.agent.params import agent_configs
        return cls(agent_configs(scenario, ids))

    def outputs(self) -> tuple:
        """y_i of every member at the current round (Eq. 1)."""
        return self._y

    def errors(self, y_remote: Sequence[float], y_leader: float) -> tuple:
        """e_i of every member at the current round (Eq. 3)."""
        return self._errors(self.q, y_leader, y_remote)

    def step(self, r: float, y_remote: Sequence[float], y_leader: float,
             e_remote: Sequence[float] = (), *, advance: bool = True) -> tuple:
        """Take round k's held inputs, return the members' round-k samples (a list each, in
        ``names`` order) and advance to round k + 1 (not with ``advance=False``)."""
        rows, self._finite, y = self._step(self.q, r, y_leader, y_remote, e_remote, advance)
        if advance:
            self._y = y
        return rows

    def diverged(self) -> int | None:
        """The id of the first member whose state is non-finite or huge, else None."""
        if self._finite:
            return None
        for col, v in enumerate(self.q):
            if not abs(v) < DIVERGENCE_BOUND:
                return self.ids[self.set.agent_of_column(col)]
        return None                                      # pragma: no cover
