"""One distributed run: params files, domain, node processes, recorder, result.

``launch()`` is what ``scripts/launch.py`` calls; it returns the exit code and prints the
norms table of the recorded bag at the end.
"""
from __future__ import annotations

import json
import os
import re
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from netmrac.base.errors import ConfigError, RunError, quote
from netmrac.base.extras import require
from netmrac.base.files import check_output_dir, create_new_file, make_dir, write_file
from netmrac.wire import agent_node, run_topics
from netmrac.model.defaults import DEFAULT_TIMEOUT, DEFAULT_WINDOW
from netmrac.node.console import CREATED_LINE, FINISHED_LINE
from netmrac.node.process import EXIT_GRACE
from netmrac.node.realtime import MAX_RT_PRIORITY, RT_PRIORITY_VARIABLE
from netmrac.wire.timeline import delta_ns, round_of_stamp

from netmrac.launch.domains import max_domain_id, reserve_domain
from netmrac.launch.environment import MAX_DOMAIN_ID, child_environment
from netmrac.launch.fastdds import DEFAULT_MAX_PARTICIPANTS, RUN_TRANSPORTS, run_transport
from netmrac.launch.params_files import write_params_files
from netmrac.launch.supervisor import ChildSpec, Supervisor, cleanup_shm, install_signal_handlers, snapshot_shm
from netmrac.launch.supervisor import failure_line

READY_TIMEOUT = 60.0     # s for a node process to be matched (then one retry)
MAX_PROCESSES = 30       # Fast DDS localhost discovery reaches ~32 participants per domain


@dataclass
class LaunchOptions:
    mode: str = "sync"
    out: Path = Path("runs")
    group: int = 0                  # agents per process; 0 = one process per agent
    domain_id: int | None = None
    discovery: str = "localhost"
    window: int = DEFAULT_WINDOW
    timeout: float = DEFAULT_TIMEOUT
    only: tuple[str, ...] = ()       # node names this launcher starts (multi-host); () = all
    extra_env: dict = field(default_factory=dict)
    ready_timeout: float = READY_TIMEOUT   # s per start attempt of a node (then one retry)
    rt_priority: int = 0    # realtime: SCHED_FIFO priority of the agents' ticks; 0 = normal
    echo: bool = True       # copy the nodes' lines (progress included) to stdout; logs keep them
    transport: str = "auto"  # Fast DDS transports: auto | udp | default (fastdds.run_transport)


@dataclass
class LaunchResult:
    code: int
    run_dir: Path
    bag: Path
    domain_id: int
    failures: list = field(default_factory=list)
    wall_s: float = 0.0
    failure: str = ""       # the first failed node's last error line ("" if none)


def check_distributable(scenario) -> None:
    """Refuse what only the in-process simulation can compute (one line, exit 2)."""
    if scenario.timing.coupling != "sampled":
        raise ConfigError(scenario.source, "timing.coupling",
                          f"is {scenario.timing.coupling}: the network as one ODE needs every "
                          "agent's state at every RK4 stage, which no node has (simulate it "
                          "in process)", "sampled (what the distributed system computes)")
    if scenario.norm_scope == "network":
        raise ConfigError(scenario.source, "adaptation.normalisation",
                          "is network: N = 1 + mu |eta|^2 over all agents needs every agent's "
                          "regressor, which no node has", "agent (the distributed choice)")


def check_rt_priority(priority, mode: str) -> None:
    """``--rt-priority``: 0 (normal scheduling), or 1..MAX_RT_PRIORITY in realtime mode."""
    if isinstance(priority, bool) or not isinstance(priority, int) \
            or not 0 <= priority <= MAX_RT_PRIORITY:
        raise ConfigError("--rt-priority", "", f"is {priority!r}",
                          f"an integer in 1..{MAX_RT_PRIORITY} (SCHED_FIFO), or 0 for normal")
    if priority and mode != "realtime":
        raise ConfigError("--rt-priority", "", f"is {priority} in {mode} mode: sync rounds have "
                          "no deadlines", "--mode realtime, or leave it out")


def check_group(group) -> int:
    """``--group K``: an integer in 0..MAX_AGENTS (0: one process per agent; K >= m puts
    every agent into one process); else one ConfigError line."""
    from netmrac.graph.graph import MAX_AGENTS

    if isinstance(group, bool) or not isinstance(group, int) or not 0 <= group <= MAX_AGENTS:
        raise ConfigError("--group", "", f"is {quote(group)}",
                          f"K in 1..{MAX_AGENTS} agents per process, or 0 for one per agent")
    return group


def agent_groups(m: int, group: int) -> list[list[int]]:
    """Agent ids per process: one each, or ``group`` per process."""
    size = check_group(group) or 1
    ids = list(range(1, m + 1))
    return [ids[k:k + size] for k in range(0, m, size)]


def _id_text(ids: list[int]) -> str:
    return str(ids[0]) if len(ids) == 1 else f"{ids[0]}-{ids[-1]}"


def launch(scenario, opts: LaunchOptions) -> LaunchResult:
    """Run ``scenario`` as one process per node (or grouped), record it, return the result."""
    check_distributable(scenario)
    groups = agent_groups(scenario.m, opts.group)
    if len(groups) + 2 > MAX_PROCESSES:
        raise ConfigError("--group", "", f"{len(groups) + 2} processes exceed {MAX_PROCESSES} "
                          "(Fast DDS localhost discovery reaches ~32 participants)",
                          f"--group {-(-scenario.m // (MAX_PROCESSES - 2))} or more")
    check_options(opts, processes=len(groups) + 2)
    with reserve_domain(opts.domain_id) as domain:   # a refused --domain-id leaves nothing
        run_dir = _make_run_dir(scenario, opts)
        point_latest(run_dir)
        return _launch(scenario, opts, groups, run_dir, domain)


LATEST = "latest"
"""``<out>/latest``: a symlink to the newest run folder of the output folder."""


def point_latest(run_dir: Path) -> None:
    """Point ``<out>/latest`` at ``run_dir`` (a relative symlink made as a temp link + rename,
    so a link planted there is replaced, never followed; a real folder named ``latest`` is
    left alone)."""
    from netmrac.base.files import point_link

    try:
        point_link(run_dir.parent / LATEST, run_dir.name, option="--out")
    except ConfigError as exc:       # the run goes on without the convenience link
        print(f"warning: {exc}", file=sys.stderr, flush=True)


def _say(opts: LaunchOptions, line: str) -> None:
    """A status line of the launcher, through the same filter as the nodes' lines (``launch
    -q``: not shown)."""
    if opts.echo is True or (callable(opts.echo) and opts.echo(line)):
        print(line, flush=True)


def check_options(opts: LaunchOptions, processes: int = 0) -> None:
    """Reject bad launcher options with one ConfigError line each (before anything is made).

    ``processes`` (node processes of the run) bounds ``--domain-id`` through Fast DDS's port
    formula: the run's profile probes :data:`DEFAULT_MAX_PARTICIPANTS` participant ids, all of
    whose ports must fit below 65536 (:func:`~netmrac.launch.domains.max_domain_id`).
    """
    from netmrac.base.yamlfile import check_number

    if isinstance(opts.domain_id, int) and not isinstance(opts.domain_id, bool) \
            and 0 <= opts.domain_id <= MAX_DOMAIN_ID:      # outside: reserve_domain says so
        participants = max(processes, DEFAULT_MAX_PARTICIPANTS)
        top = max_domain_id(participants)
        if opts.domain_id > top:
            port = 7400 + 250 * opts.domain_id + 11 + 2 * (participants - 1)
            raise ConfigError("--domain-id", "", f"{opts.domain_id} is too high: participant "
                              f"id {participants - 1} would use UDP port {port} > 65535 "
                              f"(7400 + 250*domain + 11 + 2*participant, {participants} "
                              "participant ids per run)", f"an integer in 0..{top}")

    from netmrac.model.validate import check_timeout, check_window

    check_window(opts.window, "--window", "")
    check_timeout(opts.timeout, "--timeout", "")
    check_number(opts.ready_timeout, "ready_timeout", "", low=0.0, low_open=True)
    if opts.mode not in ("sync", "realtime"):
        raise ConfigError("--mode", "", f"is {opts.mode!r}", "sync | realtime")
    check_rt_priority(opts.rt_priority, opts.mode)
    if opts.transport not in RUN_TRANSPORTS:
        raise ConfigError("--transport", "", f"is {opts.transport!r}", " | ".join(RUN_TRANSPORTS))
    check_output_dir(opts.out, "--out")     # the CLI's check, for the Python API too
    require("rclpy", "netmrac launch")     # every node process runs this interpreter


def safe_folder_name(name: str, limit: int = 64) -> str:
    """A scenario name as one path component: letters, digits, ``._-`` (others become ``_``),
    no leading dot, at most ``limit`` characters; ``"run"`` if nothing is left.

    ``"../../x"`` becomes ``"x"``-like text that can never leave the output folder.
    """
    text = re.sub(r"[^A-Za-z0-9._-]+", "_", str(name)).strip("._-")
    return text[:limit].rstrip("._-") or "run"


def run_folder_name(scenario: str, graph: str, mode: str, stamp: str, copy: int = 1) -> str:
    """``<scenario>-<graph>-<mode>-<stamp>``, one path component; ``-2``, ``-3``, ... from the
    second run folder of the same name (``copy``).

    Scenario and graph are :func:`safe_folder_name` s. The graph part is left out when the
    scenario's name already ends with it (``default-star5`` on ``star-5``:
    ``default-star5-sync-20250101-120000``; on ``path-5``: ``default-star5-path-5-sync-...``).
    """
    scenario, graph = safe_folder_name(scenario), safe_folder_name(graph)
    words = [w.lower() for w in re.split(r"[-_.]+", scenario)]
    compact = re.sub(r"[^a-z0-9]", "", graph.lower())
    named = any("".join(words[k:]) == compact for k in range(len(words)))
    name = "-".join([scenario] + ([] if named else [graph]) + [safe_folder_name(mode), stamp])
    return name if copy == 1 else f"{name}-{copy}"


def _make_run_dir(scenario, opts: LaunchOptions) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    out = Path(opts.out)
    names = (scenario.name, scenario.graph.name, opts.mode, stamp)
    for copy in range(1, 101):          # runs started in the same second: -2, -3, ...
        run_dir = out / run_folder_name(*names, copy)
        try:
            make_dir(run_dir, exist_ok=False)
            break
        except FileExistsError:
            continue
        except OSError as exc:
            raise ConfigError("--out", "", f"cannot create {run_dir}: {exc.strerror or exc}",
                              "a writable directory for run folders") from None
    else:
        raise ConfigError("--out", "", f"holds 100 run folders {run_folder_name(*names)}[-n]",
                          "a run folder name not yet taken (wait a second)")
    if run_dir.resolve().parent != out.resolve():       # belt and braces: never outside --out
        run_dir.rmdir()
        raise ConfigError("--out", "", f"the run folder {run_dir} would lie outside {out}",
                          "a scenario name without path separators")
    return run_dir


STOP_NOTE = "stop-reason.txt"
"""File in ``<run>/logs/`` where the launcher writes why it stops the run; the recorder puts it
into the bag's end record (``netmrac-end.json``)."""


def _write_stop_note(path: Path, text: str) -> None:
    """Write down why the run stops (first reason wins); never fails the stop itself."""
    try:
        with create_new_file(path) as fh:          # first reason wins: O_EXCL, no link
            fh.write((text + "\n").encode("utf-8"))
    except OSError:                  # e.g. a full disk: the bag then says "stopped" only
        pass


def _launch(scenario, opts: LaunchOptions, groups, run_dir: Path, domain) -> LaunchResult:
    try:
        return _launch_in(scenario, opts, groups, run_dir, domain)
    except OSError as exc:          # a full disk while writing the run folder: one line
        if exc.errno is None:
            raise
        raise RunError(f"cannot write the run folder {run_dir}: {exc.strerror or exc}; what "
                       "was written before stays readable") from None


def _launch_in(scenario, opts: LaunchOptions, groups, run_dir: Path, domain) -> LaunchResult:
    write_file(run_dir / "scenario.yaml", scenario.text_beside("graph.yaml"))
    write_file(run_dir / "graph.yaml", scenario.graph_text)
    bag = run_dir / "bag"
    make_dir(run_dir / "logs")
    stop_note = run_dir / "logs" / STOP_NOTE
    laplacian = scenario.error_form == "laplacian"
    info = {"scenario": scenario.name, "graph": scenario.graph.name, "mode": opts.mode,
            "m": scenario.m, "dt": scenario.timing.dt, "delta": scenario.timing.delta,
            "duration": scenario.timing.duration, "rounds": scenario.timing.rounds,
            "tuner": scenario.tuner.kind, "error_form": scenario.error_form,
            "group": opts.group, "processes": len(groups) + 2}
    recorder = {"bag.path": str(bag), "topics": run_topics(scenario.m, laplacian,
                                                           clock=opts.mode == "sync"),
                "timing.delta": scenario.timing.delta, "timing.rounds": scenario.timing.rounds,
                "mode": opts.mode, "run.scenario_file": str(run_dir / "scenario.yaml"),
                "run.graph_file": str(run_dir / "graph.yaml"), "run.info_json": json.dumps(info),
                "sync.window": opts.window, "sync.timeout": opts.timeout,
                "run.id": f"{os.getpid()}-{time.time_ns()}", "run.stop_file": str(stop_note)}
    params = write_params_files(scenario, run_dir / "params", mode=opts.mode,
                                window=opts.window, timeout=opts.timeout, recorder=recorder,
                                groups=groups)
    py = sys.executable
    transport = run_transport(opts.transport, opts.mode, opts.discovery, not opts.only)
    env = child_environment(domain.domain_id, log_dir=run_dir / "logs" / "ros",
                            discovery=opts.discovery, transport=transport)
    env.update(opts.extra_env)
    _write_environment(run_dir / "logs" / "environment.json", env)
    _say(opts, f"run {run_dir} on ROS_DOMAIN_ID={domain.domain_id} ({opts.mode}, "
         f"{scenario.m} agents in {len(groups)} processes, "
         f"{'shared memory + UDP' if transport == 'default' else 'UDP'})")
    shm_before = snapshot_shm()
    # ready_line: the node is matched and waits for time; alive_line: Node() was created (a
    # Fast DDS start-up deadlock happens before it; a node past it is only waiting for others)
    specs = [ChildSpec("recorder", [py, "-m", "netmrac.bag.recorder", "--ros-args",
                                    "--params-file", str(params["recorder"]),
                                    *_log_name("recorder")], env,
                       ready_line="READY recorder", ready_timeout=opts.ready_timeout,
                       alive_line=CREATED_LINE, done_line=FINISHED_LINE)]
    agent_env = env | ({RT_PRIORITY_VARIABLE: str(opts.rt_priority)} if opts.rt_priority else {})
    for ids in groups:
        name = agent_node(ids[0]) if len(ids) == 1 else f"agents_{_id_text(ids)}"
        specs.append(ChildSpec(name, [py, "-m", "netmrac.agent.node", "--agents",
                                      _id_text(ids), "--ros-args", "--params-file",
                                      str(params["agents"]), *_log_name(name)], agent_env,
                               ready_line=f"READY {agent_node(ids[-1])}",
                               ready_timeout=opts.ready_timeout, alive_line=CREATED_LINE,
                               done_line=FINISHED_LINE))
    # the leader is up once its node exists: its READY waits for every other node (and, with
    # --only, for other hosts), which is not a start-up failure of the leader
    specs.append(ChildSpec("leader", [py, "-m", "netmrac.leader.node", "--ros-args",
                                      "--params-file", str(params["leader"]),
                                      *_log_name("leader")], env,
                           ready_line=CREATED_LINE, ready_timeout=opts.ready_timeout,
                           done_line=FINISHED_LINE))
    if opts.only:
        specs = [s for s in specs if _selected(s.name, opts.only)]
    t0 = time.monotonic()
    result = LaunchResult(0, run_dir, bag, domain.domain_id)
    def note_signal(signum: int, count: int) -> None:
        _write_stop_note(stop_note, f"the launcher got {signal.Signals(signum).name}")

    with Supervisor(run_dir / "logs", pass_fds=[domain.fileno()], spared={"recorder"},
                    echo=opts.echo) as sup:
        restore = install_signal_handlers(sup.request_stop, on_signal=note_signal)
        try:
            result.code, result.failures = _supervise(sup, specs)
            if result.failures:
                first = result.failures[0][0]
                named = isinstance(first, str) and len(first) < 40
                result.failure = _last_error(sup, first, fallback=False) \
                    if named and first in sup.names() else str(first)
                _write_stop_note(stop_note, f"stopped by the launcher: {first} failed" + (
                    f": {result.failure}" if result.failure else "") if named else
                                 "stopped by the launcher: the start failed")
        finally:
            others = [s.name for s in specs if s.name != "recorder" and s.name in sup.names()]
            sup.stop(first=others)
            restore()
        result.wall_s = time.monotonic() - t0
    if result.failures:
        try:
            last = _last_rounds(result.bag, scenario)
        except Exception:  # noqa: BLE001 - the bag may be unreadable: say so
            last = None
        _report_failure_round(result, scenario, last)
        _report_first_stopped(result, scenario, last)
    removed = cleanup_shm(shm_before)
    if removed:
        _say(opts, f"removed {len(removed)} shared-memory leftovers")
    return result


def _log_name(node: str) -> list[str]:
    """rcl's ``--log-file-name``: ``logs/ros/<node>_<pid>_<time>.log`` instead of
    ``python_<pid>_<time>.log``."""
    return ["--log-file-name", node]


ENV_RECORDED = ("ROS_", "RMW_", "FASTRTPS_", "FASTDDS_", "NETMRAC_", "RCUTILS_",
                "AMENT_PREFIX_PATH", "PYTHONUNBUFFERED")


def _write_environment(path: Path, env: dict) -> None:
    """Record the ROS/DDS part of the node environment of the run (not the user's whole env)."""
    make_dir(path.parent)
    chosen = {k: v for k, v in sorted(env.items()) if k.startswith(ENV_RECORDED)}
    write_file(path, json.dumps(chosen, indent=2) + "\n")


def _report_failure_round(result: LaunchResult, scenario, last: dict[str, int] | None) -> None:
    """Name the round each failed node last delivered (``last``: :func:`_last_rounds`, None
    when the bag cannot be read)."""
    for name, _code in result.failures:
        if not isinstance(name, str) or not (name == "leader" or (
                name.startswith("agent_") and name[6:].isdigit())):
            continue         # a start-up failure (its text), the recorder or an agent group
        if last is None:
            print(f"error: {name}: the bag cannot tell its last round", file=sys.stderr)
            continue
        k = last.get(name, -1)
        print(f"error: {name} stopped after round {k} (t = {max(k, 0) * scenario.timing.delta:.4g}"
              f" s); the bag holds every sample up to there", file=sys.stderr, flush=True)


def _last_rounds(bag: Path, scenario) -> dict[str, int]:
    """Node name -> last round of its output in the bag (-1: none), for the leader and agents."""
    from netmrac.bag.reader import read_joint_state_columns
    from netmrac.wire import LEADER_R, agent_state

    topics = {"leader": LEADER_R, **{agent_node(i): agent_state(i)
                                     for i in range(1, scenario.m + 1)}}
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")      # a cut-off bag is reported by the summary
        cols = read_joint_state_columns(bag, topics=list(topics.values()))
    period_ns = delta_ns(scenario.timing.delta)
    last = {}
    for name, topic in topics.items():
        col = cols.get(topic)
        last[name] = int(round_of_stamp(col.stamp_ns.max(), period_ns)) \
            if col is not None and len(col) else -1
    return last


def first_stopped(last: dict[str, int]) -> str | None:
    """The node that stopped first, from the last rounds in the bag (None: no single one).

    The lowest last round names it; the leader wins a tie (the agents cannot get past r of a
    stopped leader), several agents tied at the lowest round name nobody.
    """
    if not last:
        return None
    low = min(last.values())
    if low >= max(last.values()):
        return None
    lowest = [n for n, k in last.items() if k == low]
    if "leader" in lowest:
        return "leader"
    return lowest[0] if len(lowest) == 1 else None


def _report_first_stopped(result: LaunchResult, scenario, last: dict[str, int] | None) -> None:
    """Name the node whose output ended first (a hung node is not the one that failed)."""
    if last is None:
        return                # the bag is unreadable; the failure was named
    name = first_stopped(last)
    if name is None or name in {n for n, _ in result.failures}:
        return                # nobody in particular, or already named with its last round
    k, top = last[name], max(last.values())
    print(f"error: {name} stopped first: its last round in the bag is {k} (t = "
          f"{max(k, 0) * scenario.timing.delta:.4g} s), the others reached round {top}",
          file=sys.stderr, flush=True)


def parse_only(text: str, m: int) -> tuple[str, ...]:
    """``leader,recorder`` / ``agents:1-4`` / ``agent_3,agents:5-6`` -> node names."""
    names: list[str] = []
    parts = [p.strip() for p in str(text).split(",")]
    if "" in parts:
        raise ConfigError("--only", "", f"{quote(text)} holds an empty name",
                          "a comma list of leader, recorder, agent_<i>, agents:<i>-<j>")
    for part in parts:
        if part in ("leader", "recorder"):
            names.append(part)
        elif part.startswith("agents:") or part.startswith("agent_"):
            lo, _, hi = part.split(":", 1)[1].partition("-") if ":" in part \
                else (part[6:], "", "")
            try:
                ids = range(int(lo), int(hi or lo) + 1)
            except ValueError:
                ids = range(0)
            if not ids or ids[0] < 1 or ids[-1] > m:
                raise ConfigError("--only", "", f"{part!r} names no agents of 1..{m}",
                                  "leader, recorder, agent_3, agents:1-4")
            names += [agent_node(i) for i in ids]
        else:
            raise ConfigError("--only", "", f"{part!r} is not a node selection",
                              "a comma list of leader, recorder, agent_<i>, agents:<i>-<j>")
    if not names:
        raise ConfigError("--only", "", "selects no node", "leader, recorder, agents:1-4")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ConfigError("--only", "", f"names {', '.join(twice)} more than once",
                          "each node once: leader, recorder, agent_3, agents:1-4")
    return tuple(names)


def _selected(process: str, only: tuple[str, ...]) -> bool:
    """A process runs here when it hosts a selected node (an agent group: all of them)."""
    if process.startswith("agents_"):
        lo, hi = (int(x) for x in process[7:].split("-"))
        ids = [agent_node(i) for i in range(lo, hi + 1)]
        chosen = [n for n in ids if n in only]
        if chosen and len(chosen) != len(ids):
            raise ConfigError("--only", "", f"splits the process {process}",
                              "select whole --group blocks")
        return bool(chosen)
    return process in only


RECORDER_GRACE = 5.0     # s the recorder may take to write the last samples after the nodes end
TEARDOWN_LIMIT = EXIT_GRACE + 5.0
"""s a node process may take to exit after it printed FINISHED_LINE (everything delivered);
past that it hangs in rclpy's teardown and is stopped, on every host (its own exit guard, a
Python timer, cannot run while a teardown spins in C holding the GIL)."""


def _stop_hung_in_teardown(sup: Supervisor) -> None:
    """Stop every child that printed FINISHED_LINE (its ``done_line``) more than
    TEARDOWN_LIMIT s ago and still runs.

    A node that hangs in rclpy's teardown has done its work; without this, a launcher that
    hosts no leader (``--only agents:...`` on another host) would wait for it for ever.
    """
    now = time.monotonic()
    hung = [n for n in sup.running()
            if (done := sup.done_at(n)) is not None and now - done > TEARDOWN_LIMIT]
    if hung:
        sup.stop_some(hung)
        for name in hung:
            print(f"netmrac: {name} had finished but hung in rclpy teardown; stopped it",
                  flush=True)


def _last_error(sup: Supervisor, name: str, fallback: bool = True) -> str:
    """The last ``error:`` line of child ``name`` (without the prefix); else (``fallback``)
    its last line, or ""."""
    lines = [ln for ln in sup.output(name) if ln.strip()]
    errors = [ln[len("error: "):] for ln in lines if ln.startswith("error: ")]
    if errors:
        return errors[-1]
    return (lines[-1] if lines else "(no output)") if fallback else ""


def _supervise(sup: Supervisor, specs: list[ChildSpec]) -> tuple[int, list]:
    """Start everything, wait for the end; 0, 130 (interrupted) or 1 (a node failed).

    In sync mode the recorder ends by itself once it holds every round, and the leader ends
    after it. In realtime mode a sample may be missing for good (a node may end first). So
    once the leader has ended well, whatever still runs (recorder, agents) gets
    ``RECORDER_GRACE`` s and is then stopped with SIGINT, which closes the bag.
    """
    try:
        sup.start_many(specs)       # every node waits for its matches, the leader for all
    except RunError as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        return 1, [(str(exc), None)]
    grace_end = None
    while True:
        if sup.stop_requested:
            return 130, []
        _stop_hung_in_teardown(sup)
        failed = sup.failed()
        if failed:
            name, code = failed[0]
            print(f"error: {failure_line(name, code, sup.output(name))}", file=sys.stderr,
                  flush=True)
            return 1, failed
        running = sup.running()
        if not running:
            return 0, []
        if "leader" in sup.names() and "leader" not in running and \
                sup.returncode("leader") == 0 and \
                all(n == "recorder" or n.startswith("agent") for n in running):
            grace_end = grace_end if grace_end is not None else time.monotonic() + RECORDER_GRACE
            if time.monotonic() > grace_end:
                print(f"netmrac: the leader has ended; stopping {', '.join(running)}",
                      flush=True)
                # a node that delivered everything and then hung in rclpy's teardown (seen
                # rarely: spinning inside Node.destroy_node) has done its work
                done = {n for n in running if sup.done_at(n) is not None}
                codes = sup.stop()
                for n in sorted(done):
                    if codes.get(n) not in (0, 130, -2):
                        print(f"netmrac: {n} had finished but hung in rclpy teardown; "
                              "stopped it", flush=True)
                bad = [(n, codes.get(n)) for n in running
                       if n not in done and codes.get(n) not in (0, 130, -2)]
                return (0, []) if not bad else (1, bad)
        time.sleep(0.1)
