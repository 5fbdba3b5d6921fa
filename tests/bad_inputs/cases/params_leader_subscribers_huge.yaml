leader:
  ros__parameters:
    mode: sync
    ready_nodes: [agent_1, agent_2, agent_3, recorder]
    leader.num: [3.0, 3.0]
    leader.den: [1.0, 5.0, 6.0]
    reference.kind: step
    reference.amplitude: 10.0
    reference.offset: 0.0
    reference.start: 0.0
    reference.period: 1.0
    reference.amplitudes: [0.0]
    reference.frequencies_hz: [0.0]
    reference.phases: [0.0]
    timing.dt: 0.001
    timing.delta: 0.005
    timing.rounds: 10
    r_subscribers: 1000000000
    y_subscribers: 4
    sync.window: 8
    sync.timeout: 5.0
