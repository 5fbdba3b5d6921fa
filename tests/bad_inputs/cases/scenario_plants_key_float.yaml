name: corpus-ok
graph: ../../../netmrac/data/graphs/star_3.yaml
leader: {num: [3, 3], den: [1, 5, 6]}
reference: {kind: step, amplitude: 10.0}
plants: {default: paper, agents: {2.0: {num: [1, 5], den: [1, -3, 2]}}}
disturbance: {input: 5.0, output: 0.5}
filter: {poles: [-1.0], input: applied}
tuner: {kind: gradient, gamma: 0.95, beta: 1.0, mu: 0.0}
adaptation: {error: local, normalisation: agent, bias: false}
initial: {theta: zeros}
timing: {dt: 0.001, delta: 0.005, duration: 0.05}
