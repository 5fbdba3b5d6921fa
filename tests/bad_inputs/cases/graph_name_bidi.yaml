name: "star\u202e3"
agents: 3
weights:
  1: {leader: 0.5, 2: 0.25, 3: 0.25}
  2: {leader: 0.5, 1: 0.25, 3: 0.25}
  3: {leader: 0.5, 1: 0.25, 2: 0.25}
