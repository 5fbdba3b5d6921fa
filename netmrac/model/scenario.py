"""Scenario files: leader, reference, plants, disturbances, filters, tuner, timing (one format).

A scenario names its graph file (relative to the scenario file); ``--graph FILE`` replaces it,
which is how a user changes the topology. Everything is validated on loading and every
rejection is one line naming the file, the field, the problem and what is allowed.

Format (see README "Scenario files" for the full description)::

    name: paper-m1
    graph: ../graphs/single_1.yaml
    leader: {num: [3, 3], den: [1, 5, 6]}          # W_ell(s), Eq. 2
    reference: {kind: step, amplitude: 10}         # step | square | sine | sines
    plants:                                        # W_i(s), Eq. 1
      default: paper                               # or {num: [...], den: [...], x0: [...]}
      agents: {3: {num: [1, 5], den: [1, -3, 2]}}  # per-agent overrides
    disturbance: {input: 5.0, output: 0.5}         # v_u, v_y
    filter: {poles: [-1.0], input: applied}        # Eqs. 14-15; input: applied | commanded
    tuner: {kind: gradient, gamma: 0.95, beta: 1.0, mu: 0.0}
    adaptation: {error: local, normalisation: agent, bias: false}
    initial: {theta: zeros}                        # zeros | theta_star | [list of p numbers]
    timing: {dt: 0.001, delta: 0.001, duration: 20.0}    # coupling: sampled | continuous
    impairments: none                              # optional; see netmrac.agent.impairments:
    #   {seed: 1, drop: 0.1, delay: 2, random_delay: 0,
    #    links: {"3<-2": {drop: 0.5}}, silent: [{agent: 4, from: 10.0}, {link: "5<-4", from: 2}]}
"""
from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from netmrac.base.errors import ConfigError, quote
from netmrac.base.files import path_exists
from netmrac.base.text import check_free_text, check_name
from netmrac.model.defaults import ERROR_FORMS, FILTER_INPUTS, NORM_SCOPES
from netmrac.model.impairments import Impairments, LinkImpairment, Silence, link_name
from netmrac.model.matching import theta_star
from netmrac.model.reference import Reference
from netmrac.model import shipped
from netmrac.model.transfer import TransferFunction
from netmrac.model.validate import (MISSING, Timing, TunerSpec, check_bool, check_filter_order,
                                    check_reference_sampling, check_rk4_step, check_signal,
                                    check_filter_poles, check_gains, check_plant_state,
                                    check_reference, check_timing, check_transfer_function,
                                    check_tuner)
from netmrac.graph.graph import LEADER, Graph, dump_graph_yaml, graph_from_dict, read_graph_file
from netmrac.base.yamlfile import Fields, check_number, parse_yaml, read_yaml

TOP_KEYS = ("name", "description", "graph", "leader", "reference", "plants", "disturbance",
            "filter", "tuner", "adaptation", "initial", "timing", "impairments")
IMPAIRMENT_KEYS = ("seed", "drop", "delay", "random_delay", "links", "silent")
LINK_KEYS = ("drop", "delay", "random_delay")
LINK_NAME = re.compile(r"^\s*(\d+)\s*<-\s*(\d+|leader)\s*$")
CHANGED_IN_PYTHON = " (changed in Python)"
"""Appended to the source of a scenario changed with :meth:`Scenario.with_` (messages say so)."""
CHANGED_WITH_SET = " (changed with --set)"
"""Appended to the source of a scenario changed by ``--set`` on the command line."""


def paper_plant(m: int, i: int) -> TransferFunction:
    """The paper's follower family (Section 5): W_i = (s + k + 4) / ((s - 1 - k)(s - 2 - k)).

    k runs evenly from 1 (agent 1) to 9 (agent m): k = 9 for m = 1, k = 4i - 3 for m = 3, ...,
    k = (2i + 1)/3 for m = 13 -- all of the paper's cases are k = 1 + 8 (i - 1)/(m - 1).
    """
    k = 9.0 if m == 1 else 1.0 + 8.0 * (i - 1) / (m - 1)
    return TransferFunction((1.0, k + 4.0), (1.0, -(3.0 + 2.0 * k), (1.0 + k) * (2.0 + k)))


@dataclass(frozen=True, kw_only=True)
class AgentSpec:
    """One follower: its (simulated, controller-unknown) plant, disturbances, initial gains."""

    id: int
    plant: TransferFunction
    x0: tuple[float, ...]
    input_disturbance: float
    output_disturbance: float
    theta0: tuple[float, ...]
    theta_star: tuple[float, ...] | None

    @property
    def kp_sign(self) -> float:
        """sign(k_p), known to the controller (Assumption 1)."""
        return self.plant.kp_sign


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A validated scenario with its graph: everything one run of the network needs.

    Build one with :func:`load_scenario` (a file or a shipped name) and change one with
    :meth:`with_`, which re-runs the file loader's checks. The texts travel into bags, so a
    bag is self-contained.

    Attributes
    ----------
    name : str
        The scenario's ``name:``.
    source : str
        Where it came from (file name, ``"<bag>:scenario.yaml"``, or ``"<file> (changed in
        Python)"`` after :meth:`with_`); used in messages.
    text, graph_text : str
        The scenario and graph files as YAML text (what a bag and a run folder store);
        :meth:`save` writes them.
    graph : Graph
        The communication graph; ``graph.m`` followers.
    leader : TransferFunction
        W_ell(s), stable, relative degree 1 (Eq. 2).
    reference : Reference
        r(t).
    agents : tuple of AgentSpec
        Follower i is ``agents[i - 1]``: plant W_i(s) (Eq. 1), disturbances, initial gains.
    filter_poles : tuple of float
        The n - 1 poles of the filters (Eqs. 13-15).
    filter_input : str
        ``applied`` (u + v_u, Eq. 14) or ``commanded`` (u).
    tuner : TunerSpec
        Tuner kind and gains (Eqs. 22, 33-35).
    error_form : str
        ``local`` (g_i = e_i) or ``laplacian`` (g_i = (L_m^T e)_i).
    norm_scope : str
        ``agent`` (N_i per agent) or ``network`` (in process only).
    bias : bool
        Whether the regressor carries a constant 1.
    timing : Timing
        dt, Delta and the duration T.
    impairments : Impairments or "none"
        Per-link loss and delay, silences.
    data : dict
        The parsed scenario file the fields were built from (what :meth:`with_` edits).

    ``==`` compares what runs: the name and every validated field (graph, leader, reference,
    plants, tuner, timing, impairments, ...), not where the scenario came from, its comments
    or the layout of its texts; ``load_scenario(s.save(path)) == s``.

    Examples
    --------
    >>> import netmrac as nm
    >>> s = nm.load_scenario("paper_m1")
    >>> s.m, s.tuner.kind, s.timing.delta
    (1, 'gradient', 0.001)
    >>> s.with_(graph=nm.star_graph(5), tuner={"gamma": 2.0}).tuner.gamma
    2.0
    """

    name: str
    source: str = field(compare=False)
    text: str = field(compare=False)
    graph: Graph
    graph_text: str = field(compare=False)
    leader: TransferFunction
    reference: Reference
    agents: tuple[AgentSpec, ...]
    filter_poles: tuple[float, ...]
    filter_input: str
    tuner: TunerSpec
    error_form: str
    norm_scope: str
    bias: bool
    timing: Timing
    impairments: Impairments | str = "none"     # "none" or the impairments: section
    data: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def m(self) -> int:
        return len(self.agents)

    def to_yaml(self, graph_file: str = "graph.yaml") -> str:
        """The scenario file, with ``graph:`` naming ``graph_file`` (relative to it).

        What :meth:`save`, a run folder and compose's params/ write beside the graph's text
        (:attr:`graph_text`), so that either loads from there (``analyze --scenario
        runs/<run>/scenario.yaml``). The ``graph:`` line of :attr:`text` is replaced in place
        (comments stay); if that does not give the same mapping, the file is dumped from its
        data. ``load_scenario`` of the result (with the graph beside it) equals ``self``.
        """
        wanted = {**self.data, "graph": graph_file}
        lines = self.text.splitlines(keepends=True)
        at = [k for k, line in enumerate(lines) if re.match(r"graph\s*:", line)]
        if len(at) == 1:
            lines[at[0]] = f"graph: {_yaml_scalar(graph_file)}\n"
            text = "".join(lines)
            try:
                if parse_yaml(text, self.source) == wanted:
                    return text
            except ConfigError:
                pass
        return yaml.safe_dump(wanted, sort_keys=False, default_flow_style=None, width=100)

    def text_beside(self, graph_file: str = "graph.yaml") -> str:
        """:meth:`to_yaml` (its older name)."""
        return self.to_yaml(graph_file)

    def save(self, path: str | Path, *, graph_file: str | None = None) -> Path:
        """Write the scenario file to ``path`` and its graph file beside it.

        Parameters
        ----------
        path : str or Path
            The scenario file to write (e.g. ``"study/gamma2.yaml"``); its folder is created
            if missing. An existing file is replaced (never written through a link).
        graph_file : str, optional
            Name of the graph file in the same folder; default ``<stem>.graph.yaml``
            (``gamma2.graph.yaml``), so that several scenarios can share a folder.

        Returns
        -------
        Path
            ``path``: ``load_scenario(s.save(p)) == s``, and ``netmrac launch p`` runs it.

        Raises
        ------
        ConfigError
            ``path`` or the graph file cannot be written (one line naming it).

        Examples
        --------
        >>> import netmrac as nm
        >>> s = nm.load_scenario("paper_m1").with_(tuner={"gamma": 2.0})
        >>> p = s.save("study/gamma2.yaml")                      # doctest: +SKIP
        >>> nm.load_scenario(p) == s                             # doctest: +SKIP
        True
        """
        from netmrac.base.files import make_dir, write_file

        path = Path(path)
        name = graph_file if graph_file is not None else f"{path.stem}.graph.yaml"
        if not name or Path(name).name != name or name in (".", ".."):
            raise ConfigError("Scenario.save", "graph_file", f"is {name!r}",
                              "a file name without folders, e.g. graph.yaml")
        if name == path.name:
            raise ConfigError("Scenario.save", "graph_file", f"is {name!r}, the scenario "
                              "file itself", "another file name")
        try:
            make_dir(path.parent, user_named=True)
        except OSError as exc:
            raise ConfigError("Scenario.save", "path", f"{quote(str(path.parent), 160)}: "
                              f"{exc.strerror or exc}", "a folder that can be written") from None
        write_file(path.parent / name, self.graph_text, option="Scenario.save")
        write_file(path, self.to_yaml(name), option="Scenario.save")
        return path

    def agent(self, agent_id: int) -> AgentSpec:
        return self.agents[agent_id - 1]

    @property
    def regressor_size(self) -> int:
        """p = 2n (+1 with bias): eta_i = [r, z_i, omega_i, y_i (, 1)] (Eq. 16a)."""
        return 2 * self.agents[0].plant.order + int(self.bias)

    def with_(self, *, graph: Graph | str | Path | None = None, duration: float | None = None,
              **sections: Any) -> "Scenario":
        """A copy with changed sections, validated like a scenario file.

        Parameters
        ----------
        graph : Graph, str or Path, optional
            The new graph: a :class:`Graph` (e.g. from :func:`netmrac.graph.generators.make_graph`),
            a graph file or the name of a shipped graph (``"star_5"``). The plants, weights and
            impairments are checked against it again (``plants: paper`` gives m paper plants).
        duration : float, optional
            The new duration T in s (``timing.duration``).
        **sections
            Top-level scenario sections (``name``, ``leader``, ``reference``, ``plants``,
            ``disturbance``, ``filter``, ``tuner``, ``adaptation``, ``initial``, ``timing``,
            ``impairments``, ``description``). A mapping merges into the file's mapping
            (``tuner={"gamma": 2.0}`` keeps kind, beta and mu); anything else replaces the
            section; ``None`` removes it (its defaults apply).

        Returns
        -------
        Scenario
            The new scenario; its ``text`` (and ``graph_text``) describe it.

        Raises
        ------
        ConfigError
            One line naming the field, the problem and what is allowed.

        Examples
        --------
        >>> s = load_scenario("paper_m1")
        >>> s.with_(graph="star_5", tuner={"kind": "ht1"}, duration=2.0).m
        5
        """
        if graph is None and duration is None and not sections:
            return self
        data = copy.deepcopy(self.data)
        for key, value in sections.items():
            if key not in TOP_KEYS or key == "graph":
                raise ConfigError(changed_source(self.source), key, "is not a scenario section",
                                  ", ".join(k for k in TOP_KEYS if k != "graph"))
            value = _plain(value, key)
            if value is None:
                data.pop(key, None)
            elif isinstance(value, dict) and isinstance(data.get(key), dict):
                data[key] = {**data[key], **value}
            else:
                data[key] = value
        if duration is not None:
            timing = data.get("timing")
            data["timing"] = {**(timing if isinstance(timing, dict) else {}),
                              "duration": _plain(duration, "duration")}
        g, graph_text = self.graph, self.graph_text
        if isinstance(graph, Graph):
            g, graph_text = graph, dump_graph_yaml(graph)
            data["graph"] = "graph.yaml"
        elif graph is not None:
            path = shipped.graph_path(graph)
            g, graph_text = read_graph_file(path)
            data["graph"] = str(Path(path).resolve())
        return self._rebuilt(data, g, graph_text)

    def _rebuilt(self, data: dict, g: Graph | None = None, graph_text: str | None = None,
                 how: str = CHANGED_IN_PYTHON) -> "Scenario":
        """The scenario of the file mapping ``data`` (on this graph unless given), validated,
        named as changed (:func:`changed_source`)."""
        text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
        return build_scenario(data, text, changed_source(self.source, how),
                              self.graph if g is None else g,
                              self.graph_text if graph_text is None else graph_text)

    def replace(self, **changes: Any) -> "Scenario":
        """A copy with changed fields (``timing=Timing(...)``, ``tuner=...``), validated.

        Each field is written back into its file section and the scenario is built again, as
        :meth:`with_` does; ``text``/``graph_text`` replace the whole scenario/graph file.
        ``agents`` cannot be replaced (use ``with_(plants=..., initial=...)``).
        """
        unknown = sorted(set(changes) - {f.name for f in fields(self)})
        if unknown or "agents" in changes or "data" in changes:
            raise TypeError(f"Scenario.replace() cannot change {(unknown or ['agents'])[0]!r}; "
                            "use Scenario.with_(section=...)")
        base = self
        if "text" in changes or "graph_text" in changes:
            text = changes.pop("text", self.text)
            graph_text = changes.pop("graph_text", self.graph_text)
            data = parse_yaml(text, self.source)
            g = changes.pop("graph", None)
            if g is None:
                g = graph_from_dict(parse_yaml(graph_text, f"{self.source}:graph"),
                                    f"{self.source}:graph")
            base = build_scenario(data, text, changes.pop("source", self.source), g, graph_text)
        if "source" in changes:
            base = build_scenario(base.data, base.text, changes.pop("source"), base.graph,
                                  base.graph_text)
        sections: dict[str, Any] = {}
        for key, value in changes.items():
            if key in ("name", "graph"):
                sections[key] = value
            elif key == "leader":
                sections["leader"] = {"num": list(value.num), "den": list(value.den)}
            elif key == "reference":
                sections["reference"] = _reference_section(value)
            elif key == "tuner":
                sections["tuner"] = {"kind": value.kind, "gamma": value.gamma,
                                     "beta": value.beta, "mu": value.mu}
            elif key == "timing":
                sections["timing"] = {"dt": value.dt, "delta": value.delta,
                                      "duration": value.duration, "coupling": value.coupling}
            elif key == "impairments":
                sections["impairments"] = value if value == "none" else value.to_dict()
            elif key in ("filter_poles", "filter_input"):
                sections.setdefault("filter", {})["poles" if key == "filter_poles"
                                                  else "input"] = value
            else:
                name = {"error_form": "error", "norm_scope": "normalisation", "bias": "bias"}[key]
                sections.setdefault("adaptation", {})[name] = value
        whole = {k: sections.pop(k) for k in ("reference", "impairments") if k in sections}
        if whole:      # these replace their section instead of merging into it
            data = copy.deepcopy(base.data)
            data.update(_plain(whole, "Scenario.replace"))
            base = base._rebuilt(data)
        return base.with_(**sections)


def changed_source(source: str, how: str = CHANGED_IN_PYTHON) -> str:
    """The ``source`` of a scenario changed in code: the file it started from is named, but not
    as if it said what now runs (``paper_m1.yaml (changed in Python)``)."""
    return source if source.endswith((CHANGED_IN_PYTHON, CHANGED_WITH_SET)) else source + how


def _yaml_scalar(text: str) -> str:
    """``text`` as a YAML scalar on one line (quoted when YAML would read it otherwise)."""
    return yaml.safe_dump(text, default_style=None).splitlines()[0] \
        if yaml.safe_load(text) != text or ":" in text or "#" in text else text


def require_scenario(value: Any, where: str, field: str = "scenario") -> "Scenario":
    """``value`` if it is a :class:`Scenario`; else one ConfigError line saying how to make one
    (the Python API is an edge like the command line: never an AttributeError from inside)."""
    if not isinstance(value, Scenario):
        hint = f"; load it first: load_scenario({quote(value)})" if isinstance(value, str) else ""
        raise ConfigError(where, field, f"is {quote(value)}, a {type(value).__name__}{hint}",
                          "a Scenario (netmrac.load_scenario(...), Scenario.with_(...))")
    return value


def _plain(value: Any, field: str, depth: int = 0) -> Any:
    """``value`` as a scenario file would hold it, or one ConfigError line naming ``field``.

    Mappings (text or integer keys), lists, tuples and arrays, text, booleans, None and real
    numbers (numpy scalars, ``Decimal``, ``Fraction`` as floats; integers stay integers) are
    what YAML holds; anything else (a complex number, a callable, a set, bytes) is refused, and
    so is nesting deeper than a file may (a recursive or 5000-deep dict), before any recursion
    limit is reached. The values are then checked like a file's by :func:`build_scenario`.
    """
    from decimal import Decimal
    from numbers import Integral, Real

    from netmrac.base.yamlfile import MAX_NESTING

    where = "Scenario.with_"
    if depth > MAX_NESTING:
        raise ConfigError(where, field, f"nests deeper than {MAX_NESTING} levels (a recursive "
                          "or runaway structure)", f"values nested at most {MAX_NESTING} levels")
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, Integral) and not isinstance(value, bool):
        return int(value)
    if isinstance(value, (Real, Decimal)) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if isinstance(k, np.generic):
                k = k.item()
            if isinstance(k, bool) or not isinstance(k, (str, int)):
                raise ConfigError(where, field, f"has the key {quote(k)}",
                                  "text or integer keys, as in a scenario file")
            out[k] = _plain(v, f"{field}.{k}", depth + 1)
        return out
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v, f"{field}[{n}]", depth + 1) for n, v in enumerate(value)]
    raise ConfigError(where, field, f"is {quote(value)}, a {type(value).__name__}",
                      "what a scenario file holds: numbers, text, true/false, lists, mappings")


def _reference_section(ref: Reference) -> dict[str, Any]:
    """The ``reference:`` mapping of ``ref`` (round trip with the file format)."""
    if ref.kind == "step":
        return {"kind": "step", "amplitude": ref.amplitude, "offset": ref.offset,
                "start": ref.start}
    if ref.kind == "square":
        return {"kind": "square", "amplitude": ref.amplitude, "offset": ref.offset,
                "period": ref.period}
    comps = [{"amplitude": c.amplitude, "frequency_hz": c.frequency_hz, "phase": c.phase}
             for c in ref.components]
    if ref.kind == "sine" and len(comps) == 1:
        return {"kind": "sine", "offset": ref.offset, **comps[0]}
    return {"kind": "sines", "offset": ref.offset, "components": comps}


def load_scenario(path: str | Path, *, graph: str | Path | None = None,
                  duration: float | None = None) -> Scenario:
    """Load and validate a scenario file.

    Parameters
    ----------
    path : str or Path
        A scenario file, or the name of a shipped scenario (``"paper_m1"``, ``"default"``;
        see :mod:`netmrac.model.shipped`).
    graph : str or Path, optional
        A graph file or shipped graph name (``"star_5"``) that replaces the scenario's
        ``graph:`` (the command line's ``--graph``).
    duration : float, optional
        Replaces ``timing.duration`` (the command line's ``--duration``).

    Returns
    -------
    Scenario

    Raises
    ------
    ConfigError
        One line naming the file, the field, the problem and what is allowed.
    """
    path = shipped.scenario_path(path)
    if graph is not None:
        graph = shipped.graph_path(graph)
    data, text = read_yaml(path, "scenario")
    source = str(path)
    top = Fields(data, source, "", TOP_KEYS)
    if graph is not None:
        graph_path = Path(graph)
    else:
        rel = top.text("graph")
        graph_path = (Path(path).parent / rel)
        if not path_exists(graph_path):
            raise top.error("graph", f"names {rel!r}, which does not exist "
                            f"(resolved to {graph_path})",
                            "a graph file path relative to the scenario file, or --graph FILE")
    g, graph_text = read_graph_file(graph_path)
    return build_scenario(data, text, source, g, graph_text, duration=duration)


def scenario_from_texts(scenario_text: str, graph_text: str, source: str = "<bag>") -> Scenario:
    """Rebuild a scenario from the texts a bag carries (its graph text replaces the graph path)."""
    data = parse_yaml(scenario_text, f"{source}:scenario.yaml")
    gdata = parse_yaml(graph_text, f"{source}:graph.yaml")
    g = graph_from_dict(gdata, f"{source}:graph.yaml")
    return build_scenario(data, scenario_text, f"{source}:scenario.yaml", g, graph_text)


def build_scenario(data: Any, text: str, source: str, g: Graph, graph_text: str, *,
                   duration: float | None = None) -> Scenario:
    """Validate the parsed scenario mapping ``data`` against graph ``g``."""
    top = Fields(data, source, "", TOP_KEYS)
    name = check_name(top.raw("name"), source, "name")
    if top.has("description"):
        check_free_text(top.raw("description"), source, "description")
    leader = _transfer_function(top.sub("leader", ("num", "den")), leader=True)
    reference = _reference(top.sub("reference", ("kind", "amplitude", "offset", "start",
                                                 "period", "frequency_hz", "phase",
                                                 "components")))
    filt = top.sub("filter", ("poles", "input"))
    poles = check_filter_poles(filt.raw("poles"), source, filt.field("poles"))
    filter_input = filt.text("input", "applied", choices=FILTER_INPUTS)

    tun = top.sub("tuner", ("kind", "gamma", "beta", "mu"))
    tuner = check_tuner(tun.raw("kind", MISSING), tun.raw("gamma", MISSING),
                        tun.raw("beta", 1.0), tun.raw("mu", 0.0), source)
    ada = top.sub("adaptation", ("error", "normalisation", "bias"), {})
    error_form = ada.text("error", "local", choices=ERROR_FORMS)
    norm_scope = ada.text("normalisation", "agent", choices=NORM_SCOPES)
    bias = check_bool(ada.raw("bias", False), source, ada.field("bias"))

    timing = _timing(top.sub("timing", ("dt", "delta", "duration", "coupling")), duration)
    # what RK4 integrates and what is known to be stable stays stable at the step dt
    check_rk4_step(leader.poles(), timing.dt, source, "leader.den")
    check_rk4_step(poles, timing.dt, source, filt.field("poles"))
    check_reference_sampling(reference, timing.dt, source)
    dist = top.sub("disturbance", ("input", "output"), {})
    v_u, v_y = (check_signal(dist.raw(key, 0.0), source, dist.field(key))
                for key in ("input", "output"))
    initial = top.sub("initial", ("theta", "plant_state"), {})
    agents = _agents(top, g, leader, poles, bias, v_u, v_y, initial, timing.dt)
    check_filter_order(poles, agents[0].plant.order, source, filt.field("poles"))
    impairments = parse_impairments(top.raw("impairments", "none"), source, g, error_form,
                                    timing)
    if impairments != "none" and timing.coupling == "continuous":
        raise ConfigError(source, "impairments", "are defined for sampled coupling only "
                          "(timing.coupling is continuous)",
                          "impairments: none, or timing.coupling: sampled")
    return Scenario(name=name, source=source, text=text, graph=g, graph_text=graph_text,
                    leader=leader, reference=reference, agents=agents, filter_poles=poles,
                    filter_input=filter_input, tuner=tuner, error_form=error_form,
                    norm_scope=norm_scope, bias=bias, timing=timing, impairments=impairments,
                    data=_file_data(data, duration))


def _file_data(data: dict, duration: float | None) -> dict:
    """A private copy of the parsed file, with a ``duration`` override written into it."""
    data = copy.deepcopy(dict(data))
    if duration is not None:
        data["timing"] = {**data["timing"], "duration": float(duration)}
    return data


def parse_impairments(raw: Any, source: str, g: Graph | None, error_form: str,
                      timing: Timing) -> Impairments | str:
    """Validate an ``impairments:`` mapping (or ``none``) against graph ``g``.

    Links are named ``"i<-j"`` (receiver i hears sender j, an agent id or ``leader``) and must
    exist: j is an in-neighbour of i (i hears y_j), or, with the Laplacian error form, j
    listens to i (i hears e_j). Delays are in rounds of ``timing.delta``. Every rejection is
    one ConfigError line naming ``impairments.<field>``. With ``g = None`` (a node, which
    knows only its neighbours, re-reading a section the launcher validated) the links are
    checked for form only.
    """
    if raw is None or raw == "none":
        return "none"
    f = Fields(raw, source, "impairments", IMPAIRMENT_KEYS)
    default = _link_impairment(f, LinkImpairment(), timing)
    links = []
    raw_links = f.raw("links", {}) or {}
    if not isinstance(raw_links, dict):
        raise f.error("links", f"must be a mapping, got {type(raw_links).__name__}",
                      '{"3<-2": {drop: 0.5, delay: 1}}')
    for name, spec in raw_links.items():
        receiver, sender = _link(f, f"links.{name}", name, g, error_form)
        lf = Fields(spec, source, f.field(f"links.{name}"), LINK_KEYS)
        links.append((receiver, sender, _link_impairment(lf, default, timing)))
    silent = []
    raw_silent = f.raw("silent", []) or []
    if not isinstance(raw_silent, list):
        raise f.error("silent", f"must be a list, got {type(raw_silent).__name__}",
                      '[{agent: 4, from: 10.0}, {link: "3<-2", from: 5.0}]')
    for k, item in enumerate(raw_silent):
        sf = Fields(item, source, f.field(f"silent[{k}]"), ("agent", "link", "from"))
        start = sf.number("from", low=0.0)
        if sf.has("agent") == sf.has("link"):
            raise sf.error("agent", "needs exactly one of agent / link",
                           '{agent: 4, from: 10.0} or {link: "3<-2", from: 10.0}')
        if sf.has("link"):
            receiver, sender = _link(sf, "link", sf.raw("link"), g, error_form)
            silent.append(Silence(sender, start, receiver))
            continue
        who = sf.raw("agent")
        top = g.m if g is not None else float("inf")
        if who != LEADER and (isinstance(who, bool) or not isinstance(who, int)
                              or not 1 <= who <= top):
            raise sf.error("agent", f"is {who!r}", f"an agent id 1..{top} or leader")
        silent.append(Silence(who, start))
    return Impairments(f.integer("seed", 0, low=0), default, tuple(links), tuple(silent))


def _link_impairment(f: Fields, base: LinkImpairment, timing: Timing) -> LinkImpairment:
    """drop / delay / random_delay of ``f``, each defaulting to ``base``'s."""
    imp = LinkImpairment(f.number("drop", base.drop, low=0.0, high=1.0),
                         f.integer("delay", base.delay, low=0),
                         f.integer("random_delay", base.random_delay, low=0))
    if imp.delay + imp.random_delay > timing.rounds:
        raise f.error("delay", f"delay + random_delay = {imp.delay + imp.random_delay} rounds "
                      f"exceed the run ({timing.rounds} rounds)",
                      f"at most {timing.rounds} rounds in all")
    return imp


def _link(f: Fields, key: str, name: Any, g: Graph | None,
          error_form: str) -> tuple[int, int | str]:
    """(receiver, sender) of a link name ``"i<-j"`` that exists in ``g``."""
    match = LINK_NAME.match(name) if isinstance(name, str) else None
    if match is None:
        raise f.error(key, f"{quote(name)} is not a link name", '"i<-j" with agent ids, or "i<-leader"')
    receiver = int(match.group(1))
    sender: int | str = match.group(2) if match.group(2) == LEADER else int(match.group(2))
    if g is None:
        return receiver, sender
    if not 1 <= receiver <= g.m:
        raise f.error(key, f"names agent {receiver}, which {g.source} does not have",
                      f"agent ids 1..{g.m}")
    hears = (g.leader_weight(receiver) > 0 if sender == LEADER
             else sender in g.in_neighbours(receiver))
    if error_form == "laplacian" and sender != LEADER:
        hears = hears or sender in g.out_neighbours(receiver)
    if not hears:
        heard = ([LEADER] if g.leader_weight(receiver) > 0 else []) + \
            g.in_neighbours(receiver) + \
            (g.out_neighbours(receiver) if error_form == "laplacian" else [])
        raise f.error(key, f"{link_name(receiver, sender)}: agent {receiver} hears nothing "
                      f"from {sender} in {g.source}",
                      ", ".join(link_name(receiver, j) for j in dict.fromkeys(heard)))
    return receiver, sender


def _transfer_function(f: Fields, *, leader: bool = False) -> TransferFunction:
    return check_transfer_function(f.raw("num", MISSING), f.raw("den", MISSING), f.source,
                                   f.path, leader=leader)


def _reference(f: Fields) -> Reference:
    components = None
    if f.raw("kind", None) == "sines":
        raw = f.raw("components", None)
        if not isinstance(raw, list) or not raw:
            raise f.error("components", "must be a non-empty list",
                          "[{amplitude: A, frequency_hz: F, phase: P}, ...]")
        components = []
        for k, item in enumerate(raw):
            c = Fields(item, f.source, f.field(f"components[{k}]"),
                       ("amplitude", "frequency_hz", "phase"))
            components.append((c.raw("amplitude", MISSING), c.raw("frequency_hz", MISSING),
                               c.raw("phase", 0.0)))
    return check_reference(f.raw("kind", MISSING), f.source, amplitude=f.raw("amplitude", MISSING),
                           offset=f.raw("offset", 0.0), start=f.raw("start", 0.0),
                           period=f.raw("period", MISSING),
                           frequency_hz=f.raw("frequency_hz", MISSING),
                           phase=f.raw("phase", 0.0), components=components, field=f.field)


def _timing(f: Fields, duration: float | None) -> Timing:
    if duration is not None:
        duration = check_number(duration, "--duration", "", low=0.0, low_open=True)
    try:
        return check_timing(f.raw("dt", MISSING), f.raw("delta", MISSING), source=f.source,
                            duration=f.raw("duration", MISSING) if duration is None else duration,
                            coupling=f.raw("coupling", "sampled"), prefix=f.field(""))
    except ConfigError as exc:      # a bad --duration is the option's fault, not the file's
        if duration is None or exc.field != f.field("duration"):
            raise
        raise ConfigError("--duration", "", exc.problem, exc.allowed) from None


def _agents(top: Fields, g: Graph, leader: TransferFunction, poles, bias: bool,
            v_u: float, v_y: float, initial: Fields, dt: float) -> tuple[AgentSpec, ...]:
    plants = top.raw("plants")
    if plants == "paper":
        plants = {"default": "paper"}
    pf = Fields(plants, top.source, "plants", ("default", "agents"))
    overrides_raw = pf.raw("agents", {}) or {}
    if not isinstance(overrides_raw, dict):
        raise pf.error("agents", "must be a mapping of agent id to plant",
                       "{3: {num: [...], den: [...]}}")
    for key in overrides_raw:
        if isinstance(key, bool) or not isinstance(key, int):      # 2.0, '2', true: no id
            raise ConfigError(top.source, f"plants.agents.{key}",
                              f"the key {quote(key)} ({type(key).__name__}) is not an agent id",
                              f"integer agent ids 1..{g.m}, written without quotes or a point")
        if not 1 <= key <= g.m:
            raise ConfigError(top.source, f"plants.agents.{key}",
                              f"names an agent the graph {g.source} does not have",
                              f"agent ids 1..{g.m}")
    lacking = [i for i in range(1, g.m + 1) if i not in overrides_raw]
    if lacking and not pf.has("default"):
        raise pf.error("default", f"is missing, and agent(s) {', '.join(map(str, lacking))} "
                       f"of the graph {g.source} have no plants.agents entry",
                       "plants.default, or a plants.agents entry for every agent of the graph")
    theta_init = initial.raw("theta", "zeros")
    specs = []
    for i in range(1, g.m + 1):
        if i in overrides_raw:
            spec_raw, field = overrides_raw[i], f"plants.agents.{i}"
        else:
            spec_raw, field = pf.raw("default"), "plants.default"
        specs.append(_agent(top.source, field, spec_raw, g.m, i, leader, poles, bias, v_u, v_y,
                            theta_init, initial, dt))
    orders = {s.plant.order for s in specs}
    if len(orders) > 1:
        raise ConfigError(top.source, "plants", f"mixes plant orders {sorted(orders)}",
                          "plants of one order n (the filters have order n - 1)")
    return tuple(specs)


def _agent(source: str, field: str, raw: Any, m: int, i: int, leader: TransferFunction, poles,
           bias: bool, v_u: float, v_y: float, theta_init: Any, initial: Fields,
           dt: float) -> AgentSpec:
    if raw == "paper":
        plant, x0_raw, vu, vy = paper_plant(m, i), None, v_u, v_y
    else:
        f = Fields(raw, source, field, ("num", "den", "x0", "input_disturbance",
                                        "output_disturbance"))
        plant = _transfer_function(f)
        check_rk4_step(plant.poles(), dt, source, f.field("den"))
        x0_raw = f.raw("x0") if f.has("x0") else None
        vu, vy = (check_signal(f.raw(key, default), source, f.field(key))
                  for key, default in (("input_disturbance", v_u), ("output_disturbance", v_y)))
    n = plant.order
    if x0_raw is not None:
        x0 = check_plant_state(x0_raw, n, source, f"{field}.x0")
    elif initial.has("plant_state"):
        x0 = check_plant_state(initial.raw("plant_state"), n, source,
                               initial.field("plant_state"))
    else:
        x0 = (0.0,) * n
    star = theta_star(plant, leader, poles, bias=bias) if len(poles) == n - 1 else None
    if theta_init == "zeros":
        theta0 = (0.0,) * (2 * n + int(bias))
    elif theta_init == "theta_star":
        if star is None:
            raise initial.error("theta", "is theta_star, but no constant gains match the leader "
                                "exactly (the filter polynomial must equal the monic leader "
                                "numerator, Lemma 2)", "zeros or a list of numbers")
        theta0 = tuple(star)
    else:
        theta0 = check_gains(theta_init, n, bias, source, initial.field("theta"),
                             alternatives=", or zeros | theta_star")
    return AgentSpec(id=i, plant=plant, x0=x0, input_disturbance=vu, output_disturbance=vy,
                     theta0=theta0, theta_star=None if star is None else tuple(star))
