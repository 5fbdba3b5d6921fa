#!/usr/bin/env python3
"""Lockstep ("sync" mode) throughput benchmark for rclpy / Fast DDS (benchmarks/results/2026-12-14-lockstep-study.md).

Starts a leader, m follower agents (one process each, or --group agents per
process) and a recorder (optionally sharded) as subprocesses, waits until every
publisher/subscription pair is matched, then runs --rounds rounds and prints
rounds/s, CPU use and the result of the loss/order verification.

Round protocol (stamp = k * 1 ms):
  leader    publishes /leader/y            (r, y_l) for k = 0..R-1, optionally at
            most --window rounds ahead of the recorder's acknowledged round.
  agent i   publishes y_i(0) at GO; for k = 0..R-2 it waits for round k of
            /agent_{i-1}/y, /agent_{i+1}/y and /leader/y, does ~50 us of numpy
            work and publishes y_i(k+1) on /agent_i/y and x_i(k+1) on
            /agent_i/state (or both on /agent_i/out with --topics 1).
  recorder  raw subscriptions to every data topic; checks that every topic
            delivers stamps 0..R-1 in order; every --ack-every rounds publishes
            the last complete round on /recorder_<s>/ack (std_msgs/Int64).

Usage:  benchmarks/bench_lockstep.py --m 13 --rounds 3000 [--variant C] [overrides]
        benchmarks/bench_lockstep.py --list-variants

The study's prototype nodes (leader, ring of agents, sharded recorder) stay here; what the
runtime adopted comes from the runtime itself: the raw codec is :mod:`netmrac.wire.codec`, the
``waitset`` dispatch :func:`netmrac.node.waitloop.spin_until`, the matching check
:mod:`netmrac.node`, the domain and environment (Fast DDS profile, logs)
:mod:`netmrac.launch`. Kept as prototypes are only the designs the runtime did not take:
typed messages, rclpy's executors, y and state on one topic, recorder shards.
"""
import argparse
import json
import os
import selectors
import subprocess
import sys
import tempfile
import time
from collections import deque

from netmrac.launch.domains import reserve_domain
from netmrac.launch.environment import child_environment
from netmrac.wire.codec import stamp_ns

# --------------------------------------------------------------------------- #
# Variants: named presets over the orthogonal options below.
# --------------------------------------------------------------------------- #
PRESETS = {
    # (A) plain rclpy: typed messages, callbacks, SingleThreadedExecutor
    'A': dict(exec='spin', codec='typed', topics=2, shards=1, history='last'),
    # (A') same callbacks, but rclpy.experimental.EventsExecutor (C++ executor)
    'A_ev': dict(exec='events', codec='typed', topics=2, shards=1, history='last'),
    # (B) raw bytes in/out + numpy decode, still SingleThreadedExecutor
    'B': dict(exec='spin', codec='raw', topics=2, shards=1, history='last'),
    'B_ev': dict(exec='events', codec='raw', topics=2, shards=1, history='last'),
    # (C) raw + hand-written WaitSet loop (no Executor)
    'C': dict(exec='waitset', codec='raw', topics=2, shards=1, history='last'),
    # (D) C with y+state on one topic / sharded recorder / both
    'D1': dict(exec='waitset', codec='raw', topics=1, shards=1, history='last'),
    'D2': dict(exec='waitset', codec='raw', topics=2, shards=2, history='last'),
    'D12': dict(exec='waitset', codec='raw', topics=1, shards=2, history='last'),
    'D1_ev': dict(exec='events', codec='raw', topics=1, shards=1, history='last'),
    # (E) QoS / transport on top of C (transport: that of the runtime's Fast DDS profile)
    'E_all': dict(exec='waitset', codec='raw', topics=2, shards=1, history='all'),
    'E_udp': dict(exec='waitset', codec='raw', topics=2, shards=1, history='last',
                  transport='udp'),
    # (F) no flow control (leader free-running); needs KEEP_ALL to stay lossless
    'F_none': dict(exec='waitset', codec='raw', topics=2, shards=1, history='all',
                   window=0),
    'F_none_last': dict(exec='waitset', codec='raw', topics=2, shards=1,
                        history='last', window=0),
}

NY, NX = 2, 6          # agent output / state dimension
NL = 4                 # leader message: r (2) + y_l (2)
DT_NS = 1_000_000      # simulated step: 1 ms


def round_of_raw(b):
    """Round k of a raw sample (``header.stamp`` = k ms)."""
    return stamp_ns(b) // DT_NS


# --------------------------------------------------------------------------- #
# Child side
# --------------------------------------------------------------------------- #
class RawCodec:
    """Raw samples of n values in the runtime's wire form (:mod:`netmrac.wire.codec`)."""

    round_of = staticmethod(round_of_raw)

    def __init__(self, n):
        from netmrac.wire.codec import SampleCodec, SampleDecoder
        self.codec = SampleCodec('', [f'v{i}' for i in range(n)])
        self.decoder = SampleDecoder()

    def pos(self, b):
        return self.decoder.values(b)

    def encode(self, k, values):
        return self.codec.encode(k * DT_NS, values)


class TypedCodec:
    """Prototype A: typed ``sensor_msgs/JointState`` messages, rclpy (de)serializes them."""

    def __init__(self, n):
        from sensor_msgs.msg import JointState
        self.JointState = JointState
        import numpy as np
        self.np = np

    @staticmethod
    def round_of(msg):
        return msg.header.stamp.sec * 1000 + msg.header.stamp.nanosec // DT_NS

    def pos(self, msg):
        return self.np.asarray(msg.position)

    def encode(self, k, values):
        m = self.JointState()
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(k * DT_NS, 1_000_000_000)
        m.position = values.tolist()
        return m


def make_qos(a):
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy, DurabilityPolicy
    if a.history == 'all':
        return QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=a.depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def data_topics(m, topics):
    """All topics the recorder records, in a fixed order."""
    t = ['/leader/y']
    for i in range(m):
        t += [f'/agent_{i}/out'] if topics == 1 else [f'/agent_{i}/y', f'/agent_{i}/state']
    return t


def shard_of(idx, shards):
    return idx % shards


def neighbours(i, m):
    return sorted({(i - 1) % m, (i + 1) % m} - {i})


class Loop:
    """Drives a set of subscriptions with one of three dispatch strategies: the runtime's
    wait-set loop (``waitset``), or rclpy's SingleThreadedExecutor (``spin``) or
    EventsExecutor (``events``).

    subscribe(...): the handler receives the raw bytes or the typed message.
    run(done_fn, progress_fn, idle_timeout) returns True when done_fn() is true, False when
    progress_fn() has not changed for idle_timeout s."""

    def __init__(self, a, context, nodes):
        self.a, self.context, self.nodes = a, context, nodes
        self.entries = []          # (rclpy Subscription, handler)

    def subscribe(self, node, msg_type, topic, qos, raw, handler):
        sub = node.create_subscription(msg_type, topic, handler, qos, raw=raw)
        self.entries.append((sub, handler))
        return sub

    def run(self, done_fn, progress_fn, idle_timeout):
        last_p, last_t = progress_fn(), time.monotonic()

        def stalled():
            nonlocal last_p, last_t
            p = progress_fn()
            now = time.monotonic()
            if p != last_p:
                last_p, last_t = p, now
            return now - last_t > idle_timeout

        if self.a.exec == 'waitset':
            from netmrac.node.waitloop import spin_until
            stall = []

            def finished():
                if done_fn():
                    return True
                if stalled():
                    stall.append(True)
                return bool(stall)

            spin_until(self.nodes, finished, self.context)
            return not stall
        if self.a.exec == 'events':
            from rclpy.experimental import EventsExecutor
            ex = EventsExecutor(context=self.context)
        else:
            from rclpy.executors import SingleThreadedExecutor
            ex = SingleThreadedExecutor(context=self.context)
        for n in self.nodes:
            ex.add_node(n)
        while not done_fn():
            ex.spin_once(timeout_sec=0.5)
            if stalled():
                return False
        return True


def wait_matched(pubs, subs, timeout):
    """pubs: (publisher, expected subscribers); subs: subscriptions. Poll, no fixed sleep."""
    from netmrac.node.guard import matched, missing_matches
    t0 = time.monotonic()
    while not matched(pubs, subs):
        if time.monotonic() - t0 > timeout:
            raise TimeoutError(f'unmatched: {missing_matches(pubs, subs)[:5]}')
        time.sleep(0.005)
    return time.monotonic() - t0


def emit(obj):
    sys.stdout.write(json.dumps(obj) + '\n')
    sys.stdout.flush()


def child_main(a):
    import numpy as np
    import rclpy
    from rclpy.context import Context
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Int64

    ctx = Context()
    rclpy.init(context=ctx)
    qos = make_qos(a)
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    ack_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
    R, m = a.rounds, a.m
    raw = a.codec == 'raw'
    topics = data_topics(m, a.topics)
    pubs_expect, subs_expect = [], []
    nodes = []
    errors = []

    def node(name):
        n = rclpy.create_node(name, context=ctx, enable_rosout=False,
                              start_parameter_services=False)
        nodes.append(n)
        return n

    loop = Loop(a, ctx, nodes)
    pub_count = [0]
    Codec = RawCodec if raw else TypedCodec

    if a.role == 'leader':
        nd = node('leader')
        pub = nd.create_publisher(JointState, '/leader/y', qos)
        pubs_expect.append((pub, m + 1))
        codec = Codec(NL)
        st = {'k': 0, 'acked': [-1] * a.shards}
        r_vec = np.array([1.0, -0.5])
        y_l = np.zeros(2)

        def pump():
            lim = R if a.window <= 0 else min(R, min(st['acked']) + 1 + a.window)
            k = st['k']
            while k < lim:
                y_l[:] = 0.9 * y_l + 0.1 * r_vec
                pub.publish(codec.encode(k, np.concatenate([r_vec, y_l])))
                k += 1
            pub_count[0] += k - st['k']
            st['k'] = k

        if a.window > 0:
            for s in range(a.shards):
                def on_ack(msg, s=s):
                    st['acked'][s] = max(st['acked'][s], msg.data)
                    pump()
                sub = loop.subscribe(nd, Int64, f'/recorder_{s}/ack', ack_qos, False, on_ack)
                subs_expect.append(sub)
        start = lambda: pump()
        done = lambda: st['k'] >= R
        progress = lambda: (st['k'], tuple(st['acked']))
        report = lambda: {}

    elif a.role == 'agents':
        ids = [int(x) for x in a.ids.split(',')]
        codec_y = Codec(NY + NX if a.topics == 1 else NY)   # one topic: y, then the state
        codec_s = Codec(NX)
        codec_l = Codec(NL)
        rng = np.random.default_rng(1)
        A_m = rng.standard_normal((NX, NX)) * 0.2
        B_m = rng.standard_normal((NX, 2 * NY + NL)) * 0.2
        C_m = rng.standard_normal((NY, NX)) * 0.5
        agents = []

        class Agent:
            pass

        for i in ids:
            ag = Agent()
            ag.i, ag.k, ag.x = i, 0, np.full(NX, 0.01 * i)
            nd = node(f'agent_{i}')
            out_t = f'/agent_{i}/out' if a.topics == 1 else f'/agent_{i}/y'
            ag.pub_y = nd.create_publisher(JointState, out_t, qos)
            pubs_expect.append((ag.pub_y, len(neighbours(i, m)) + 1))  # + recorder
            ag.pub_s = None
            if a.topics == 2:
                ag.pub_s = nd.create_publisher(JointState, f'/agent_{i}/state', qos)
                pubs_expect.append((ag.pub_s, 1))
            srcs = [f'/agent_{j}/out' if a.topics == 1 else f'/agent_{j}/y'
                    for j in neighbours(i, m)] + ['/leader/y']
            ag.bufs = [deque() for _ in srcs]
            ag.expect = [0] * len(srcs)
            ag.codecs = [codec_y] * (len(srcs) - 1) + [codec_l]
            for q, t in enumerate(srcs):
                def cb(msg, ag=ag, q=q):
                    c = ag.codecs[q]
                    k = c.round_of(msg)
                    if k != ag.expect[q]:
                        errors.append(f'agent_{ag.i} input {q}: got {k} want {ag.expect[q]}')
                    ag.expect[q] = k + 1
                    ag.bufs[q].append(c.pos(msg))
                    step(ag)
                sub = loop.subscribe(nd, JointState, t, qos, raw, cb)
                subs_expect.append(sub)
            agents.append(ag)

        def publish(ag, k):
            y = C_m @ ag.x
            if a.topics == 1:
                ag.pub_y.publish(codec_y.encode(k, np.concatenate([y, ag.x])))
                pub_count[0] += 1
            else:
                ag.pub_y.publish(codec_y.encode(k, y))
                ag.pub_s.publish(codec_s.encode(k, ag.x))
                pub_count[0] += 2

        def step(ag):
            bufs = ag.bufs
            while ag.k < R - 1 and all(bufs):
                u = np.concatenate([b.popleft()[:NY] if q < len(bufs) - 1 else b.popleft()
                                    for q, b in enumerate(bufs)])
                x = ag.x
                for _ in range(a.work_iters):               # ~50 us of numpy work
                    x = np.tanh(A_m @ x + B_m @ u)
                ag.x = x
                ag.k += 1
                publish(ag, ag.k)

        def start():
            for ag in agents:
                publish(ag, 0)
        done = lambda: all(ag.k >= R - 1 and all(e >= R for e in ag.expect) for ag in agents)
        progress = lambda: sum(ag.k + sum(ag.expect) for ag in agents)
        report = lambda: {'rounds_done': [ag.k + 1 for ag in agents],
                          'inputs_min': min(min(ag.expect) for ag in agents)}

    else:  # recorder shard
        nd = node(f'recorder_{a.shard}')
        mine = [t for idx, t in enumerate(topics) if shard_of(idx, a.shards) == a.shard]
        T = len(mine)
        cnt_at = [0] * (R + 1)
        st = {'complete': -1, 'acked': -1, 'n': 0}
        counts = [0] * T
        store = []
        ack_pub = None
        if a.window > 0:
            ack_pub = nd.create_publisher(Int64, f'/recorder_{a.shard}/ack', ack_qos)
            pubs_expect.append((ack_pub, 1))
        ack_msg = Int64()
        round_of = round_of_raw

        for q, t in enumerate(mine):
            def cb(b, q=q):
                k = round_of(b)
                if k != counts[q]:
                    errors.append(f'recorder {mine[q]}: got {k} want {counts[q]}')
                counts[q] = k + 1
                store.append(b)
                c = cnt_at[k] = cnt_at[k] + 1
                if c == T and k == st['complete'] + 1:
                    cp = k
                    while cnt_at[cp + 1] == T:
                        cp += 1
                    st['complete'] = cp
                    if ack_pub is not None and (cp - st['acked'] >= a.ack_every or cp == R - 1):
                        ack_msg.data = cp
                        ack_pub.publish(ack_msg)
                        st['acked'] = cp
                    if cp == R - 1:
                        st['t_done'] = time.monotonic()
            sub = loop.subscribe(nd, JointState, t, qos, True, cb)
            subs_expect.append(sub)

        start = lambda: None
        done = lambda: st['complete'] >= R - 1
        progress = lambda: sum(counts)
        report = lambda: {'topics': T, 'msgs': len(store), 'bytes': sum(map(len, store)),
                          'min_count': min(counts), 'complete': st['complete'],
                          't_done': st.get('t_done')}

    try:
        t_match = wait_matched(pubs_expect, subs_expect, a.match_timeout)
    except TimeoutError as e:
        emit({'role': a.role, 'error': str(e)})
        return 3
    emit({'ready': True, 'match_s': round(t_match, 3)})
    if sys.stdin.readline().strip() != 'GO':
        return 4
    t_go, cpu_go = time.monotonic(), time.process_time()
    prof = None
    if a.profile_dir:
        import cProfile
        prof = cProfile.Profile(time.thread_time)       # main-thread CPU only
        prof.enable()
    start()
    ok = loop.run(done, progress, a.idle_timeout)
    t_end = time.monotonic()
    if prof:
        prof.disable()
        prof.dump_stats(os.path.join(a.profile_dir, f'{a.role}_{a.ids or a.shard}.prof'))
    rep = dict(report())
    rep.update(role=a.role, ok=ok and not errors, errors=errors[:10], n_errors=len(errors),
               t_go=t_go, t_end=t_end, published=pub_count[0])
    emit({'done': rep})
    sys.stdin.readline()            # wait for STOP so reliable writers stay alive
    rep_cpu = time.process_time() - cpu_go
    emit({'cpu': rep_cpu})
    for n in nodes:
        n.destroy_node()
    rclpy.shutdown(context=ctx)
    return 0


# --------------------------------------------------------------------------- #
# Driver side
# --------------------------------------------------------------------------- #
def calibrate_work(target_us):
    """Iterations of the per-round numpy kernel that take ~target_us (min of 5 trials)."""
    import numpy as np
    rng = np.random.default_rng(1)
    A = rng.standard_normal((NX, NX)) * 0.2
    B = rng.standard_normal((NX, 2 * NY + NL)) * 0.2
    u, x = np.ones(2 * NY + NL), np.zeros(NX)
    best = float('inf')
    for trial in range(6):
        n = 500
        t0 = time.perf_counter()
        for _ in range(n):
            x = np.tanh(A @ x + B @ u)
        if trial:                                   # trial 0 is warm-up
            best = min(best, (time.perf_counter() - t0) / n * 1e6)
    return max(1, round(target_us / best)), best


def cpu_stat():
    with open('/proc/stat') as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return sum(v), v[3] + v[4]


def child_args(a, role, **kw):
    cmd = [sys.executable, os.path.abspath(__file__), '--role', role]
    for k in ('m', 'rounds', 'exec', 'codec', 'topics', 'shards', 'history', 'depth',
              'window', 'ack_every', 'work_iters', 'match_timeout', 'idle_timeout',
              'profile_dir'):
        cmd += ['--' + k.replace('_', '-'), str(getattr(a, k))]
    for k, v in kw.items():
        cmd += ['--' + k, str(v)]
    return cmd


def run_once(a, attempt):
    tmpdir = tempfile.mkdtemp(prefix='lockstep_')
    try:
        return _run_once(a, attempt, tmpdir)
    finally:
        import shutil
        shutil.rmtree(tmpdir, ignore_errors=True)


def _run_once(a, attempt, tmpdir):
    # the runtime's node environment: localhost discovery, its Fast DDS profile, logs in tmpdir
    env = child_environment(a.domain, log_dir=os.path.join(tmpdir, 'ros-log'),
                            transport=a.transport)
    specs = [('leader', {})]
    for s in range(a.shards):
        specs.append(('recorder', {'shard': s}))
    ids = list(range(a.m))
    for g in range(0, a.m, a.group):
        specs.append(('agents', {'ids': ','.join(map(str, ids[g:g + a.group]))}))
    procs = []
    sel = selectors.DefaultSelector()
    t0 = time.monotonic()
    for role, kw in specs:
        p = subprocess.Popen(child_args(a, role, **kw), stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, env=env, text=True, bufsize=1)
        procs.append(p)
        sel.register(p.stdout, selectors.EVENT_READ, p)
        time.sleep(a.stagger)                  # stagger process start (Fast DDS start-up)
    msgs = {p: [] for p in procs}

    def collect(key, timeout):
        """Read JSON lines until every process has produced `key`."""
        deadline = time.monotonic() + timeout
        while True:
            missing = [p for p in procs if not any(key in x for x in msgs[p])]
            if not missing:
                return True
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            for k, _ in sel.select(min(left, 1.0)):
                line = k.fileobj.readline()
                if not line:
                    sel.unregister(k.fileobj)
                    msgs[k.data].append({'eof': True, 'ready': False, 'done': None, 'cpu': 0})
                    continue
                msgs[k.data].append(json.loads(line))

    def kill_all(grace=0.0):
        deadline = time.monotonic() + grace
        for p in procs:
            try:
                p.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
            if p.poll() is None:
                p.kill()
                p.wait()

    ok = collect('ready', a.start_timeout)
    t_ready = time.monotonic() - t0
    errs = [x for p in procs for x in msgs[p] if 'error' in x or 'eof' in x]
    if not ok or errs:
        kill_all()
        return {'startup_failed': True, 'attempt': attempt, 'startup_s': round(t_ready, 2),
                'errors': errs[:3]}
    s0 = cpu_stat()
    for p in procs:
        p.stdin.write('GO\n')
        p.stdin.flush()
    ok = collect('done', a.run_timeout)
    s1 = cpu_stat()
    for p in procs:
        try:
            p.stdin.write('STOP\n')
            p.stdin.flush()
        except BrokenPipeError:
            pass
    collect('cpu', 20)
    kill_all(grace=10)
    done = [next((x['done'] for x in msgs[p] if x.get('done')), None) for p in procs]
    cpu = [next((x['cpu'] for x in msgs[p] if 'cpu' in x), 0) for p in procs]
    if not ok or any(d is None for d in done):
        return {'run_failed': True, 'startup_s': round(t_ready, 2),
                'done': [d for d in done if d]}
    leader = done[0]
    recs = done[1:1 + a.shards]
    t_start = leader['t_go']
    t_stop = max(r['t_done'] or r['t_end'] for r in recs)
    wall = t_stop - t_start
    published = sum(d['published'] for d in done)
    rec_msgs = sum(r['msgs'] for r in recs)
    expected = a.rounds * len(data_topics(a.m, a.topics))
    verified = all(d['ok'] for d in done) and rec_msgs == expected and \
        all(r['min_count'] == a.rounds for r in recs)
    cpu_total = sum(cpu)
    by_role = {}
    for (role, _), c in zip(specs, cpu):
        by_role[role] = by_role.get(role, 0) + c
    total, idle = s1[0] - s0[0], s1[1] - s0[1]
    return {
        'rounds_per_s': round(a.rounds / wall, 1), 'wall_s': round(wall, 3),
        'startup_s': round(t_ready, 2), 'verified': verified,
        'errors': [e for d in done for e in d['errors']][:5],
        'published': published, 'recorded': rec_msgs, 'expected': expected,
        'cpu_s': round(cpu_total, 3), 'cores_used': round(cpu_total / wall, 2),
        'cpu_us_per_msg': round(cpu_total / published * 1e6, 1),
        'cpu_us_per_round': round(cpu_total / a.rounds * 1e6, 1),
        'cpu_by_role': {k: round(v, 2) for k, v in by_role.items()},
        'machine_busy': round(1 - idle / max(total, 1), 2), 'attempt': attempt,
        'other_load_cores': round((1 - idle / max(total, 1)) * os.cpu_count() - cpu_total / wall, 2),
        'cpu_bound_rounds_per_s': round(os.cpu_count() * a.rounds / cpu_total, 1),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--variant', default='D1', help='preset name (see --list-variants)')
    ap.add_argument('--list-variants', action='store_true')
    ap.add_argument('--m', type=int, default=13)
    ap.add_argument('--rounds', type=int, default=3000)
    ap.add_argument('--group', type=int, default=1, help='agent nodes per process')
    ap.add_argument('--exec', choices=['spin', 'events', 'waitset'])
    ap.add_argument('--codec', choices=['typed', 'raw'])
    ap.add_argument('--topics', type=int, choices=[1, 2])
    ap.add_argument('--shards', type=int)
    ap.add_argument('--history', choices=['last', 'all'])
    ap.add_argument('--depth', type=int, default=None, help='KEEP_LAST depth (default 2W+K+8)')
    ap.add_argument('--transport', choices=['default', 'udp'],
                    help="transports of the runtime's Fast DDS profile (default: SHM + UDP)")
    ap.add_argument('--window', type=int, help='leader max rounds ahead of recorder ack; 0=off')
    ap.add_argument('--ack-every', type=int, default=8)
    ap.add_argument('--work-us', type=float, default=50.0)
    ap.add_argument('--work-iters', type=int, default=0)
    ap.add_argument('--domain', type=int, help='ROS_DOMAIN_ID (default: a free one, reserved)')
    ap.add_argument('--stagger', type=float, default=0.03, help='s between process starts')
    ap.add_argument('--start-timeout', type=float, default=60)
    ap.add_argument('--run-timeout', type=float, default=300)
    ap.add_argument('--match-timeout', type=float, default=55)
    ap.add_argument('--idle-timeout', type=float, default=15)
    ap.add_argument('--retries', type=int, default=2)
    ap.add_argument('--repeat', type=int, default=1)
    ap.add_argument('--json-out', help='append one JSON line per run to this file')
    ap.add_argument('--profile-dir', default='', help='cProfile (thread CPU) each child here')
    # child-only
    ap.add_argument('--role', choices=['leader', 'agents', 'recorder'], help=argparse.SUPPRESS)
    ap.add_argument('--ids', help=argparse.SUPPRESS)
    ap.add_argument('--shard', type=int, default=0, help=argparse.SUPPRESS)
    a = ap.parse_args()

    if a.role:
        sys.exit(child_main(a))
    if a.list_variants:
        for k, v in PRESETS.items():
            print(f'{k:12s} {v}')
        return
    with reserve_domain(a.domain) as reservation:
        a.domain = reservation.domain_id
        drive(ap, a)


def drive(ap, a):
    """Run the variant --repeat times (children inherit the reserved domain a.domain)."""
    preset = dict(PRESETS[a.variant])
    preset.setdefault('transport', 'default')
    preset.setdefault('window', 32)
    for k, v in preset.items():
        if getattr(a, k) is None:
            setattr(a, k, v)
    if a.depth is None:
        a.depth = max(16, 2 * a.window + a.ack_every + 8)
    if a.window and a.window < a.ack_every:
        ap.error('--window must be >= --ack-every or the leader deadlocks')
    if not a.work_iters:
        a.work_iters, per = calibrate_work(a.work_us)
    else:
        per = a.work_us / a.work_iters
    cfg = {k: getattr(a, k) for k in ('variant', 'm', 'group', 'rounds', 'exec', 'codec',
                                      'topics', 'shards', 'history', 'depth', 'transport',
                                      'window', 'ack_every', 'work_iters')}
    print('config', json.dumps(cfg), f'(work ~{a.work_iters * per:.0f} us/round/agent)')
    for rep in range(a.repeat):
        for attempt in range(a.retries + 1):
            res = run_once(a, attempt)
            if not res.get('startup_failed'):
                break
            print('startup failed, retrying:', json.dumps(res))
        res = {**cfg, **res}
        if 'rounds_per_s' in res:
            tag = '' if res['verified'] else '  ** VERIFICATION FAILED (samples lost / stalled) **'
            print(f"{a.variant:10s} m={a.m:<4d} {res['rounds_per_s']:8.1f} rounds/s  "
                  f"verified={res['verified']}  cores={res['cores_used']}  "
                  f"cpu/msg={res['cpu_us_per_msg']} us  cpu/round={res['cpu_us_per_round']} us  "
                  f"startup={res['startup_s']} s  other_load={res['other_load_cores']} cores  "
                  f"cpu-bound limit={res['cpu_bound_rounds_per_s']} rounds/s{tag}")
            print('  ', json.dumps({k: res[k] for k in ('cpu_by_role', 'published', 'recorded',
                                                          'expected', 'errors')}))
        else:
            print('FAILED', json.dumps(res))
        if a.json_out:
            with open(a.json_out, 'a') as f:
                f.write(json.dumps(res) + '\n')


if __name__ == '__main__':
    main()
