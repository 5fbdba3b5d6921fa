name: unreachable
agents: 3
weights:
  1: {leader: 1.0}
  2: {3: 1.0}
  3: {2: 1.0}
