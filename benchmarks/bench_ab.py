#!/usr/bin/env python3
"""Interleaved repeats of a few distributed cases, for comparisons within one sitting.

The speed of many-process runs on these shared 2-core VMs drifts by 2x within minutes, so a
comparison (UDP against shared memory, one executor against another, a case against its
exchange floor) is only as good as its interleaving. Each repeat runs every case once, in a
rotating order; printed: every measurement, then per case the median CPU per round and the
median of its ratio to the C floor of the same repeat.

    python benchmarks/bench_ab.py [--repeats 3] [--cases c13,13p,c13:default,13p:default]

A case is ``c<m>`` / ``r<m>`` (the C / rclpy exchange floor of m agents), ``<m>p``
(a process per agent, Delta = dt = 1 ms), ``<m>p5`` (Delta = 5 ms) or ``<m>g`` (grouped),
optionally ``:default`` for Fast DDS's shared memory + UDP, ``:events`` / ``:single`` for an
rclpy executor.
"""
from __future__ import annotations

import statistics
import tempfile
from pathlib import Path

import bench_rcl_floor
import bench_ros

from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import ConfigError, run_cli


def measure(case: str, binary: Path, tmp: Path, rounds: tuple[int, int]) -> float:
    """CPU ms per round of one case."""
    shape, _, option = case.partition(":")
    transport = "default" if option == "default" else "udp"
    bench_ros.TRANSPORT["name"] = transport
    bench_ros.TRANSPORT["executor"] = option if option in ("events", "single") else ""
    if shape[0] in "cr":
        kind = "c" if shape[0] == "c" else "rclpy"
        row = bench_rcl_floor.run_case(kind, binary, int(shape[1:]), 3000, 0.0, tmp, transport)
        return row["cpu_ms"]
    delta = 0.005 if shape.endswith("p5") else 0.001
    m = int(shape.rstrip("pg5"))
    group = m if shape.endswith("g") else 0
    r1, r2 = rounds if delta == 0.001 else (rounds[0] // 2, rounds[1] // 2)
    row = bench_ros.sync_case(case, m, group, (r1, r2), tmp, delta)
    if row["code"] != 0:
        raise ConfigError(case, "", f"exit code {row['code']}", "a run that completes")
    return row["cpu_ms"]


def main() -> int:
    parser = ArgumentParser(prog="bench_ab.py", description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--cases", default="c13,13p,c13:default,13p:default")
    parser.add_argument("--rounds", type=int, nargs=2, default=[2000, 6000])
    args = parser.parse_args()
    cases = args.cases.split(",")
    results: dict[str, list[float]] = {c: [] for c in cases}
    ratios: dict[str, list[float]] = {c: [] for c in cases}
    with tempfile.TemporaryDirectory(prefix="netmrac-ab-") as tmp:
        binary = bench_rcl_floor.build(Path(tmp))
        for rep in range(args.repeats):
            order = cases[rep % len(cases):] + cases[:rep % len(cases)]
            got = {}
            for case in order:
                got[case] = measure(case, binary, Path(tmp), tuple(args.rounds))
                print(f"repeat {rep + 1} {case:16s} {got[case]:7.2f} ms per round", flush=True)
            for case in cases:
                results[case].append(got[case])
                floor = "c13" + (":default" if case.endswith(":default") else "")
                floor = floor if floor in got else ("c13" if "c13" in got else None)
                if floor is not None:
                    ratios[case].append(got[case] / got[floor])
    print("| case | CPU per round (median of repeats) | x C floor of the same repeat (median) |")
    print("| --- | --- | --- |")
    for case in cases:
        ratio = f"{statistics.median(ratios[case]):.2f}" if ratios[case] else ""
        print(f"| {case} | {statistics.median(results[case]):.2f} ms "
              f"({', '.join(f'{v:.2f}' for v in results[case])}) | {ratio} |")
    return 0


if __name__ == "__main__":
    run_cli(main)
