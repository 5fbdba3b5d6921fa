agent_1:
  ros__parameters:
    agent_id: 1
    m: 1000000000
    mode: sync
    in_neighbours: [2, 3]
    in_weights: [0.25, 0.25]
    leader_weight: 0.5
    out_neighbours: [2, 3]
    out_weights: [0.25, 0.25]
    plant.num: [1.0, 5.0]
    plant.den: [1.0, -5.0, 6.0]
    plant.x0: [0.0, 0.0]
    disturbance.input: 5.0
    disturbance.output: 0.5
    filter.poles: [-1.0]
    filter.input: applied
    tuner.kind: gradient
    tuner.gamma: 0.95
    tuner.beta: 1.0
    tuner.mu: 0.0
    adaptation.error: local
    adaptation.bias: false
    initial.theta: [0.0, 0.0, 0.0, 0.0]
    timing.dt: 0.001
    timing.delta: 0.005
    timing.rounds: 10
    sync.window: 8
    sync.timeout: 5.0
