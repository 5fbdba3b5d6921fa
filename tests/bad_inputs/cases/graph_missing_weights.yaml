name: no-weights
agents: 3
