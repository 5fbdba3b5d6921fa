#!/usr/bin/env python3
"""The floor of a sync round with a process per agent: the coupling exchange alone, C and rclpy.

What would a process-per-agent run cost if an agent node did nothing but what couples? Each of
m processes publishes its /agent_<i>/y and waits for its in-neighbours' y of the round, on the
star-like graph of ``benchmarks/bench_ros.py`` (ring neighbours i +- 1: 2m samples per round;
the leader's blocks and the recorder's batches, 1/16 of a round each, are left out), over the
same Fast DDS profile, QoS, message layout and localhost discovery as a netmrac run.

* ``c``: ``benchmarks/rcl_floor/floor_agent.c``, an rcl node in C (no rclcpp: the rcl, rmw and
  typesupport headers and libraries come with the ros-jazzy wheels, in the venv), built here
  with gcc;
* ``rclpy``: ``benchmarks/rcl_floor/python_floor_agent.py``, the same exchange through
  netmrac's own shell (wait-set loop, raw messages, codec) with no mathematics.

``--work-us`` adds a busy spin per round in each agent (the place of the mathematics). Printed:
rounds/s, CPU per round summed over all processes (each counts its own CPU, every thread, from
round 0 to its last), UDP datagrams per round, and, for C, wake-ups of the wait set per agent
and round. Compare with ``bench_ros.py`` (the whole netmrac run) in the same sitting.

    python benchmarks/bench_rcl_floor.py [--m 5 13] [--rounds 3000] [--work-us 0 100]
"""
from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import ConfigError, run_cli
from netmrac.graph.generators import make_graph
from netmrac.launch.domains import reserve_domain
from netmrac.launch.environment import child_environment
from netmrac.wire.codec import SampleCodec

from bench_ros import udp_datagrams    # a sibling benchmark (its folder is on sys.path)

HERE = Path(__file__).resolve().parent / "rcl_floor"


def _library_dirs() -> list[Path]:
    """Where the wheels put their shared libraries: <venv>/lib and site-packages/*.libs."""
    site = Path(sysconfig.get_paths()["purelib"])
    return [Path(sys.prefix) / "lib", *sorted(site.glob("*.libs"))]


def build(out: Path) -> Path:
    """Compile floor_agent.c against the venv's rcl; one line and exit 2 if that fails."""
    include = sorted(p for p in (Path(sys.prefix) / "include").iterdir() if p.is_dir())
    libdir = sysconfig.get_config_var("LIBDIR")
    binary = out / "floor_agent"
    argv = ["gcc", "-O2", "-Wall", "-o", str(binary), str(HERE / "floor_agent.c"),
            *(f"-I{p}" for p in include),
            *(f"-L{p}" for p in _library_dirs()),
            *(f"-Wl,-rpath-link,{p}" for p in _library_dirs()),
            "-lrcl", "-lrmw", "-lrcutils", "-lrosidl_runtime_c",
            "-lsensor_msgs__rosidl_typesupport_c",
            # the wheels' librcl pulls in rosidl_generator_py libraries, which need libpython
            f"-L{libdir}", f"-Wl,-rpath,{libdir}", "-Wl,--no-as-needed",
            f"-lpython{sysconfig.get_config_var('py_version_short')}"]
    try:
        done = subprocess.run(argv, capture_output=True, text=True)
    except FileNotFoundError:
        raise ConfigError("gcc", "", "is not installed", "install gcc to build the C floor") \
            from None
    if done.returncode != 0:
        raise ConfigError(str(HERE / "floor_agent.c"), "", "does not build: "
                          + (done.stderr.strip().splitlines() or ["?"])[-1],
                          "run from the project's venv (the ros-jazzy wheels' headers)")
    return binary


def run_case(kind: str, binary: Path, m: int, rounds: int, work_us: float, tmp: Path,
             transport: str = "udp") -> dict:
    """m agent processes of ``kind`` (c | rclpy) exchanging y for ``rounds`` rounds, over the
    Fast DDS ``transport`` of a netmrac run (udp, or default: shared memory + UDP)."""
    graph = make_graph("star", m)
    heard = {i: sorted(j for j in graph.weights[i] if j != "leader") for i in range(1, m + 1)}
    listeners = {i: sum(i in heard[k] for k in heard) for i in heard}
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp / f"log-{kind}-{m}",
                                transport=transport)
        env["LD_LIBRARY_PATH"] = os.pathsep.join(str(p) for p in _library_dirs())
        procs = []
        for i in range(1, m + 1):
            template = SampleCodec(f"agent_{i}", ["y"]).encode(0, [0.0]).hex()
            args = [str(i), str(rounds), str(work_us), str(listeners[i]), template,
                    *map(str, heard[i])]
            argv = [str(binary), *args] if kind == "c" else \
                [sys.executable, str(HERE / "python_floor_agent.py"), *args]
            procs.append(subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                          text=True, env=env))
        try:
            for p in procs:
                if p.stdout.readline().strip() != "READY":
                    raise ConfigError(f"{kind} floor agent", "", "did not get ready",
                                      "see its stderr above")
            in0, out0 = udp_datagrams()
            t0 = time.monotonic()
            for p in procs:
                p.stdin.write("GO\n")
                p.stdin.flush()
            done = [p.stdout.readline().split() for p in procs]
            wall = time.monotonic() - t0
            in1, out1 = udp_datagrams()
            for p in procs:
                p.stdin.write("STOP\n")
                p.stdin.flush()
            codes = []
            for p in procs:       # the round is measured (DONE); a hung teardown is cut short
                try:
                    codes.append(p.wait(30))
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
                    codes.append(0)
        finally:
            for p in procs:
                if p.poll() is None:
                    p.kill()
    if any(codes) or any(len(d) != 4 or d[0] != "DONE" for d in done):
        raise ConfigError(f"{kind} floor run, m = {m}", "", f"failed (exit codes {codes})",
                          "see the agents' stderr above")
    cpu = sum(float(d[1]) for d in done)
    wakeups = sum(int(d[3]) for d in done)
    return {"kind": kind, "m": m, "work_us": work_us, "rounds_per_s": rounds / wall,
            "cpu_ms": 1e3 * cpu / rounds, "dgram_out": (out1 - out0) / rounds,
            "dgram_in": (in1 - in0) / rounds,
            "wakeups": wakeups / (m * rounds) if wakeups >= 0 else float("nan")}


def main() -> int:
    parser = ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--m", type=int, nargs="+", default=[5, 13])
    parser.add_argument("--rounds", type=int, default=3000)
    parser.add_argument("--work-us", type=float, nargs="+", default=[0.0, 100.0])
    parser.add_argument("--kinds", nargs="+", default=["c", "rclpy"], choices=["c", "rclpy"])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="netmrac-floor-") as tmp:
        binary = build(Path(tmp))
        print("| kind | m | work per agent-round | rounds/s | CPU/round | CPU per agent-round "
              "| datagrams out / in per round | wake-ups per agent-round |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for m in args.m:
            for work in args.work_us:
                for kind in args.kinds:
                    row = run_case(kind, binary, m, args.rounds, work, Path(tmp))
                    print(f"| {kind} | {m} | {work:g} µs | {row['rounds_per_s']:.0f} | "
                          f"{row['cpu_ms']:.2f} ms | {1e3 * row['cpu_ms'] / m:.0f} µs | "
                          f"{row['dgram_out']:.1f} / {row['dgram_in']:.1f} | "
                          f"{row['wakeups']:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    run_cli(main)
