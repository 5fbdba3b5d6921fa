recorder:
  ros__parameters:
    bag.path: /nonexistent-netmrac-corpus/bag
    topics: ['/leader/r x', /leader/y, /agent_1/y, /agent_1/state, /agent_2/y, /agent_2/state, /agent_3/y,
      /agent_3/state, /clock]
    timing.delta: 0.005
    timing.rounds: 10
    mode: sync
    sync.window: 8
    sync.timeout: 5.0
    run.info_json: '{}'
