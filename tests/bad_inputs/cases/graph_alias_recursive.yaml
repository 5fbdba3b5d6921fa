&a {name: g, agents: 3, weights: *a}
