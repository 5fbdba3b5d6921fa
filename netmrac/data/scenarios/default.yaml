# Small and quick: the paper's plant family on a star-like graph of m = 5 agents, T = 10 s.
# `make run` runs this scenario; change the topology with --graph FILE.
name: default
graph: ../graphs/star_5.yaml
leader: {num: [3, 3], den: [1, 5, 6]}
reference: {kind: step, amplitude: 10.0}
plants: paper
disturbance: {input: 5.0, output: 0.5}
filter: {poles: [-1.0], input: applied}
tuner: {kind: gradient, gamma: 0.95}
adaptation: {error: local, normalisation: agent, bias: false}
initial: {theta: zeros}
timing: {dt: 0.001, delta: 0.005, duration: 10.0}
