#!/usr/bin/env python3
"""Benchmark the distributed runtime (real processes, real DDS), side by side in one sitting.

``--all`` prints the one table of the lean-round work in one sitting: the exchange floors of
``bench_rcl_floor.py`` (C and rclpy, m = 5 and 13), the sync cases with their ratios to the
floors of the same m, the m = 13, T = 50 s run end to end and the real-time capacity table.

Sync mode, for m = 5 and 13 with a process per agent (Delta = dt = 1 ms, and the default
scenario's Delta = 5 ms), m = 13 with ``--group 13`` and m = 100 grouped: rounds/s (from the
bag: recorder receive times of the first and last round, so start-up is excluded), CPU per
round summed over every node process (``getrusage`` of the children, from two launches of
different lengths so that start-up cancels) and UDP datagrams per round (``/proc/net/snmp``
OutDatagrams, the same difference; the count is system-wide, so other programs on the machine
add noise), and the per-process / grouped rate ratio at m = 13. With ``--long`` also the wall
time of an m = 13, T = 50 s, Delta = 1 ms run, launch to printed norms; with ``--realtime`` the
capacity table (missed share, p50/p99 age of neighbour data) for m = 5 and 13, a process per
agent and grouped, at Delta = 10, 5, 2 and 1 ms (``--rt-priority N``: the agents under
SCHED_FIFO, as ``launch --rt-priority``). ``--transport`` is the launcher's (auto: shared memory + UDP for the
real-time cases, UDP for sync; netmrac.launch.fastdds.run_transport).
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

from netmrac.analysis.bag_trajectory import read_run
from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import ConfigError, run_cli
from netmrac.graph.generators import make_graph
from netmrac.base.yamlfile import read_yaml
from netmrac.model.scenario import build_scenario
from netmrac.model.shipped import scenario_path
from netmrac.launch.run import LaunchOptions, launch
from netmrac.sim.network import simulate


def scenario(m: int, duration: float, delta: float):
    data, _ = read_yaml(scenario_path("default"), "scenario")
    data["name"] = f"bench-star{m}"
    data["timing"] = {"dt": 0.001, "delta": delta, "duration": duration}
    return build_scenario(data, "", "bench", make_graph("star", m), "")


def with_texts(s):
    """Scenario texts for the bag: the launcher stores them as attachments."""
    import yaml
    from netmrac.graph.graph import dump_graph_yaml
    data, _ = read_yaml(scenario_path("default"), "scenario")
    data["name"], data["graph"] = s.name, "graph.yaml"
    data["timing"] = {"dt": s.timing.dt, "delta": s.timing.delta, "duration": s.timing.duration}
    return s.replace(text=yaml.safe_dump(data, sort_keys=False),
                     graph_text=dump_graph_yaml(s.graph))


def udp_datagrams() -> tuple[int, int]:
    """System-wide UDP (InDatagrams, OutDatagrams) from /proc/net/snmp."""
    lines = [ln.split() for ln in Path("/proc/net/snmp").read_text().splitlines()
             if ln.startswith("Udp:")]
    row = dict(zip(lines[0][1:], map(int, lines[1][1:])))
    return row["InDatagrams"], row["OutDatagrams"]


def children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


LEADER_RATE = re.compile(r"leader: (\d+) rounds in ([0-9.]+) s")


def rounds_per_second(output: str) -> float:
    """The leader's rounds per second of wall time from time's start to its last round (its
    closing line; a sync bag logs simulated time, so the bag cannot tell)."""
    found = LEADER_RATE.findall(output)
    if not found:
        return float("nan")
    rounds, wall = found[-1]
    return int(rounds) / max(float(wall), 1e-9)


TRANSPORT = {"name": "auto", "executor": ""}   # --transport, --executor of every launch


def one_launch(s, out: Path, *, group: int = 0, mode: str = "sync",
               rt_priority: int = 0) -> dict:
    """One launch: exit code, wall (launch to printed norms), children CPU and datagrams."""
    cpu0, (in0, out0) = children_cpu(), udp_datagrams()
    t0 = time.perf_counter()
    sink = io.StringIO()
    with contextlib.redirect_stdout(sink):
        result = launch(with_texts(s), LaunchOptions(mode=mode, out=out, group=group,
                                                     rt_priority=rt_priority,
                                                     transport=TRANSPORT["name"],
                                                     extra_env=_executor_env()))
    wall = time.perf_counter() - t0
    in1, out1 = udp_datagrams()
    row = {"code": result.code, "wall": wall, "cpu": children_cpu() - cpu0,
           "dgram_in": in1 - in0, "dgram_out": out1 - out0, "bag": result.bag,
           "rounds": s.timing.rounds}
    if result.code == 0:
        row["rounds_per_s"] = rounds_per_second(sink.getvalue())
    return row


def _executor_env() -> dict:
    """NETMRAC_EXECUTOR for the nodes (--executor), or nothing: netmrac's wait-set loop."""
    return {"NETMRAC_EXECUTOR": TRANSPORT["executor"]} if TRANSPORT["executor"] else {}


def sync_case(label: str, m: int, group: int, rounds: tuple[int, int], out: Path,
              delta: float = 0.001) -> dict:
    """Two launches of rounds[0] and rounds[1] rounds; per-round figures from the difference."""
    short, long_ = (one_launch(scenario(m, r * delta, delta), out, group=group)
                    for r in rounds)
    row = {"label": label, "code": max(short["code"], long_["code"], key=abs)}
    d = long_["rounds"] - short["rounds"]
    row["cpu_ms"] = 1e3 * (long_["cpu"] - short["cpu"]) / d
    row["dgram_out"] = (long_["dgram_out"] - short["dgram_out"]) / d
    row["dgram_in"] = (long_["dgram_in"] - short["dgram_in"]) / d
    row["rounds_per_s"] = long_.get("rounds_per_s", float("nan"))
    row["wall"] = long_["wall"]
    return row


def realtime_case(m: int, group: int, delta: float, duration: float, out: Path,
                  warmup: float = 1.0, rt_priority: int = 0) -> dict:
    """One real-time launch; missed share and ages over the rounds after ``warmup`` s.

    The first rounds hold start-up transients (the last node to start catches up on rounds
    it was late for); a short run measured from round 0 mostly measures those (a 3 s run at
    m = 13 varied from 7 % to 64 % missed between repeats).
    """
    s = scenario(m, duration + warmup, delta)
    row = one_launch(s, out, group=group, mode="realtime", rt_priority=rt_priority)
    row.update(label=f"m={m} {'--group ' + str(group) if group else 'per process'} "
               f"Delta={delta * 1e3:g} ms" + (f" rt {rt_priority}" if rt_priority else ""),
               m=m, group=group, delta=delta)
    if row["code"] == 0:
        traj = read_run(row["bag"]).trajectory
        k0 = min(int(round(warmup / delta)), len(traj.t) - 2)
        counted = len(traj.t) - 1 - k0
        missed = traj.extra["missed"][-1] - traj.extra["missed"][k0]   # cumulative counts
        row["missed_worst"] = float(missed.max() / counted)
        row["missed_share"] = float(missed.sum() / (traj.m * counted))
        # neighbour data: the agents' y_j (and y_l), not r
        ages = np.concatenate([a[k0 + 1:] for per in traj.extra["age"].values()
                               for name, a in per.items() if name != "r"])
        row["age_p50_ms"] = float(np.median(ages) * 1e3)
        row["age_p99_ms"] = float(np.percentile(ages, 99) * 1e3)
    return row


def realtime_cases(text: str) -> list[tuple[int, int, float]]:
    """(m, group, Delta) of the real-time cases: ``13p@5,13g@2``, or the whole table."""
    if not text:
        return [(m, group, delta) for m in (5, 13) for group in (0, m)
                for delta in (0.010, 0.005, 0.002, 0.001)]
    cases = []
    for item in text.split(","):
        try:
            shape, ms = item.split("@")
            m = int(shape[:-1])
            if shape[-1] not in "pg" or m < 1:
                raise ValueError
            cases.append((m, m if shape[-1] == "g" else 0, float(ms) * 1e-3))
        except ValueError:
            raise ConfigError("--realtime-cases", "", f"has {item!r}",
                              "cases like 13p@5 or 5g@2 (m, p or g, @ Delta in ms)") from None
    return cases


FLOORS = {}     # (kind, m) -> CPU ms per round of bench_rcl_floor, this sitting


def floors(ms: list[int], rounds: int) -> None:
    """The C and rclpy exchange floors (bench_rcl_floor.py) for each m, printed and kept."""
    import bench_rcl_floor

    with tempfile.TemporaryDirectory(prefix="netmrac-floor-") as tmp:
        binary = bench_rcl_floor.build(Path(tmp))
        print(f"{'floor':34s} {'':4s} {'rounds/s':>9s} {'CPU/round':>10s} "
              f"{'dgrams out/round':>17s} {'in/round':>9s}", flush=True)
        for m in ms:
            for kind in ("c", "rclpy"):
                # the floors are sync exchanges: auto is UDP for them, as for sync runs
                floor_transport = "udp" if TRANSPORT["name"] == "auto" else TRANSPORT["name"]
                row = bench_rcl_floor.run_case(kind, binary, m, rounds, 0.0, Path(tmp),
                                              floor_transport)
                FLOORS[(kind, m)] = row["cpu_ms"]
                print(f"{kind + ' exchange floor, m=' + str(m):34s} {'':4s} "
                      f"{row['rounds_per_s']:9.0f} {row['cpu_ms']:7.2f} ms "
                      f"{row['dgram_out']:17.1f} {row['dgram_in']:9.1f}", flush=True)


def ratios(m: int, cpu_ms: float) -> str:
    """`` = 2.8 x C floor, 1.3 x rclpy floor`` for a sync case of m agents (when measured)."""
    parts = [f"{cpu_ms / FLOORS[(kind, m)]:.2f} x {name} floor"
             for kind, name in (("c", "C"), ("rclpy", "rclpy")) if (kind, m) in FLOORS]
    return ("  = " + ", ".join(parts)) if parts else ""


def main() -> int:
    parser = ArgumentParser(prog="bench_ros.py", description=__doc__.splitlines()[0])
    parser.add_argument("--all", action="store_true",
                        help="floors, sync cases, --long and --realtime in one sitting")
    parser.add_argument("--floors", action="store_true",
                        help="first the C and rclpy exchange floors (bench_rcl_floor.py) of "
                             "m = 5 and 13; the sync rows then print their ratios to them")
    parser.add_argument("--floor-rounds", type=int, default=3000,
                        help="rounds of each floor run (default 3000)")
    parser.add_argument("--rounds", type=int, nargs=2, default=[2000, 6000],
                        help="rounds of the two launches of a sync case")
    parser.add_argument("--long", action="store_true", help="also m = 13, T = 50 s, 1 ms")
    parser.add_argument("--realtime", action="store_true", help="the real-time capacity table")
    parser.add_argument("--realtime-duration", type=float, default=4.0,
                        help="s of each real-time case that are measured (after the warm-up)")
    parser.add_argument("--realtime-warmup", type=float, default=1.0,
                        help="s at the start of each real-time case that are not counted")
    parser.add_argument("--realtime-cases", default="",
                        help="only these real-time cases, e.g. 13p@5,13g@2 (m, p: a process "
                             "per agent or g: grouped, @ Delta in ms); default: the whole table")
    parser.add_argument("--rt-priority", type=int, default=0,
                        help="real-time cases: launch --rt-priority N (SCHED_FIFO agents)")
    parser.add_argument("--skip-sync", action="store_true", help="only --long / --realtime")
    parser.add_argument("--cases", default="5p,13p,13p5,13g,100g",
                        help="sync cases: 5p, 13p (a process per agent, Delta = 1 ms), 13p5 "
                             "(the same at the default scenario's Delta = 5 ms), 13g "
                             "(--group 13), 100g (--group 10)")
    parser.add_argument("--transport", choices=("auto", "udp", "default"), default="auto",
                        help="Fast DDS transports of the nodes: auto (the launcher's default: "
                             "shared memory + UDP in real time, else UDP), udp, or default "
                             "(shared memory + UDP)")
    parser.add_argument("--executor", choices=("waitset", "single", "events"), default="",
                        help="what serves the nodes (NETMRAC_EXECUTOR): netmrac's wait-set loop "
                             "(default), rclpy's SingleThreadedExecutor or EventsExecutor")
    args = parser.parse_args()
    TRANSPORT["name"], TRANSPORT["executor"] = args.transport, args.executor
    if args.all:
        args.floors = args.long = args.realtime = True
    r1, r2 = args.rounds
    print(f"netmrac benchmark sitting {time.strftime('%Y-%m-%d %H:%M')}, load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}, transport {args.transport}, "
          f"executor {args.executor or 'waitset'}",
          flush=True)
    with tempfile.TemporaryDirectory(prefix="netmrac-bench-") as tmp:
        out = Path(tmp)
        if args.floors and not args.skip_sync:
            floors([5, 13], args.floor_rounds)
        if not args.skip_sync:
            t0 = time.perf_counter()
            simulate(scenario(13, r2 * 0.001, 0.001))
            print(f"in-process m=13, {r2} rounds: {time.perf_counter() - t0:.2f} s", flush=True)
            table = {"5p": ("sync m=5, a process per agent", 5, 0, (r1, r2), 0.001),
                     "13p": ("sync m=13, a process per agent", 13, 0, (r1, r2), 0.001),
                     "13p5": ("sync m=13, per process, Delta=5ms", 13, 0, (r1 // 2, r2 // 2),
                              0.005),
                     "13g": ("sync m=13, --group 13", 13, 13, (r1, r2), 0.001),
                     "100g": ("sync m=100, --group 10", 100, 10, (r1 // 4, r2 // 4), 0.001)}
            rows = {}
            print(f"{'case':34s} {'exit':>4s} {'rounds/s':>9s} {'CPU/round':>10s} "
                  f"{'dgrams out/round':>17s} {'in/round':>9s}", flush=True)
            for key in args.cases.split(","):
                label, m, group, rounds, delta = table[key]
                rows[key] = row = sync_case(label, m, group, rounds, out, delta)
                print(f"{label:34s} {row['code']:4d} {row['rounds_per_s']:9.0f} "
                      f"{row['cpu_ms']:7.2f} ms {row['dgram_out']:17.1f} {row['dgram_in']:9.1f}"
                      f"{ratios(m, row['cpu_ms'])}", flush=True)
            if "13p" in rows and "13g" in rows:
                print(f"m=13 per process / --group 13: "
                      f"{rows['13p']['rounds_per_s'] / rows['13g']['rounds_per_s']:.2f} x rate, "
                      f"{rows['13p']['cpu_ms'] / rows['13g']['cpu_ms']:.2f} x CPU", flush=True)
        if args.long:
            row = one_launch(scenario(13, 50.0, 0.001), out)
            print(f"sync m=13, T=50 s, 1 ms, a process per agent: exit {row['code']}, wall "
                  f"{row['wall']:.1f} s launch to norms, {row.get('rounds_per_s', 0):.0f} "
                  "rounds/s", flush=True)
        if args.realtime:
            print(f"{'real time':34s} {'exit':>4s} {'missed (all)':>12s} {'worst agent':>11s} "
                  f"{'age p50':>9s} {'age p99':>9s}", flush=True)
            for m, group, delta in realtime_cases(args.realtime_cases):
                row = realtime_case(m, group, delta, args.realtime_duration, out,
                                    args.realtime_warmup, args.rt_priority)
                if row["code"] != 0:
                    print(f"{row['label']:34s} {row['code']:4d}", flush=True)
                    continue
                print(f"{row['label']:34s} {row['code']:4d} "
                      f"{100 * row['missed_share']:10.1f} % "
                      f"{100 * row['missed_worst']:9.1f} % "
                      f"{row['age_p50_ms']:6.2f} ms {row['age_p99_ms']:6.2f} ms", flush=True)
    return 0


if __name__ == "__main__":
    run_cli(main)
