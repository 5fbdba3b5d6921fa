# The classes of issue 13 for every entry point (issue 13, item 7): each case is one
# (class, CLI or node) pair or a distinct root cause; `note` names the class (counted in
# docs/reliability.md). Same rules as the other manifests: exit 2, one line, no traceback,
# within SECONDS, a line of at most LINE characters. `make: [kind, name]` as in
# manifest_hostile.yaml, plus bagdir_fifo (a bag directory whose bag_0.mcap is a FIFO),
# bagdir_meta_fifo (its metadata.yaml is a FIFO), bagdir_chunk (a bag
# directory holding bag_chunk_claims_1e12_zstd.mcap) and params_file (a folder whose params
# is a file). cli `netmrac` is the console command (python -m netmrac).
- case: fifo-compose-scenario
  cli: make_compose
  argv: ['{tmp}/fifo.yaml', -o, '{tmp}/c/compose.yaml']
  expect: [fifo.yaml, FIFO]
  note: not-regular
  make: [fifo, fifo.yaml]
- case: fifo-compose-graph
  cli: make_compose
  argv: [scenario_ok.yaml, --graph, '{tmp}/fifo.yaml', -o, '{tmp}/c/compose.yaml']
  expect: [fifo.yaml, graph file, FIFO]
  note: not-regular
  make: [fifo, fifo.yaml]
- case: fifo-launch-graph
  cli: launch
  argv: [scenario_ok.yaml, --graph, '{tmp}/fifo.yaml', --out, '{tmp}/runs']
  expect: [fifo.yaml, graph file, FIFO]
  note: not-regular
  make: [fifo, fifo.yaml]
- case: fifo-analyze-scenario
  cli: analyze
  argv: [bag_ok_small, --scenario, '{tmp}/fifo.yaml']
  expect: [fifo.yaml, FIFO]
  note: not-regular
  make: [fifo, fifo.yaml]
- case: fifo-analyze-graph
  cli: analyze
  argv: [bag_ok_small, --scenario, scenario_ok.yaml, --graph, '{tmp}/fifo.yaml']
  expect: [fifo.yaml, FIFO]
  note: not-regular
  make: [fifo, fifo.yaml]
- case: fifo-analyze-bag
  cli: analyze
  argv: ['{tmp}/fifo.mcap']
  expect: [fifo.mcap, cannot be read as a bag, FIFO]
  note: not-regular
  make: [fifo, fifo.mcap]
- case: fifo-replay-bag
  cli: replay
  argv: ['{tmp}/fifo.mcap']
  expect: [fifo.mcap, cannot be read as a bag, FIFO]
  note: not-regular
  make: [fifo, fifo.mcap]
- case: fifo-analyze-bag-in-directory
  cli: analyze
  argv: ['{tmp}/bagdir']
  expect: [bag_0.mcap, FIFO]
  note: not-regular
  make: [bagdir_fifo, bagdir]
- case: fifo-replay-bag-in-directory
  cli: replay
  argv: ['{tmp}/bagdir']
  expect: [bag_0.mcap, FIFO]
  note: not-regular
  make: [bagdir_fifo, bagdir]
- case: fifo-analyze-db3
  cli: analyze
  argv: ['{tmp}/fifo.db3']
  expect: [fifo.db3, FIFO]
  note: not-regular
  make: [fifo, fifo.db3]
- case: fifo-analyze-metadata-yaml
  cli: analyze
  argv: ['{tmp}/bagdir']
  expect: [metadata.yaml, FIFO]
  note: not-regular
  make: [bagdir_meta_fifo, bagdir]
- case: fifo-netmrac-simulate
  cli: netmrac
  argv: [simulate, '{tmp}/fifo.yaml']
  expect: [fifo.yaml, FIFO]
  note: not-regular
  make: [fifo, fifo.yaml]
- case: dev-zero-launch-scenario
  cli: launch
  argv: [/dev/zero, --out, '{tmp}/runs']
  expect: [/dev/zero, character device]
  note: not-regular
- case: dev-zero-compose-scenario
  cli: make_compose
  argv: [/dev/zero, -o, '{tmp}/c/compose.yaml']
  expect: [/dev/zero, character device]
  note: not-regular
- case: dev-zero-analyze-scenario
  cli: analyze
  argv: [bag_ok_small, --scenario, /dev/zero]
  expect: [/dev/zero, character device]
  note: not-regular
- case: dev-zero-analyze-bag
  cli: analyze
  argv: [/dev/zero]
  expect: [/dev/zero, cannot be read as a bag, character device]
  note: not-regular
- case: dev-zero-replay-bag
  cli: replay
  argv: [/dev/zero]
  expect: [/dev/zero, cannot be read as a bag, character device]
  note: not-regular
- case: dev-null-analyze-bag
  cli: analyze
  argv: [/dev/null]
  expect: [/dev/null, character device]
  note: not-regular
- case: dev-zero-leader-params
  cli: leader
  argv: [--ros-args, --params-file, /dev/zero]
  expect: [/dev/zero, character device]
  note: not-regular
- case: dev-zero-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, /dev/zero]
  expect: [/dev/zero, character device]
  note: not-regular
- case: link-to-dev-zero-graph
  cli: simulate
  argv: [scenario_ok.yaml, --graph, '{tmp}/zero.yaml']
  expect: [zero.yaml, character device]
  note: not-regular
  make: [zero, zero.yaml]
- case: link-to-dev-zero-bag
  cli: analyze
  argv: ['{tmp}/zero.mcap']
  expect: [zero.mcap, character device]
  note: not-regular
  make: [zero, zero.mcap]
- case: directory-launch-scenario
  cli: launch
  argv: ['{tmp}/dir.yaml', --out, '{tmp}/runs']
  expect: [dir.yaml, a directory]
  note: not-regular
  make: [dir, dir.yaml]
- case: directory-compose-scenario
  cli: make_compose
  argv: ['{tmp}/dir.yaml', -o, '{tmp}/c/compose.yaml']
  expect: [dir.yaml, a directory]
  note: not-regular
  make: [dir, dir.yaml]
- case: directory-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, not_a_bag]
  expect: [not_a_bag, a directory]
  note: not-regular
- case: directory-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, not_a_bag]
  expect: [not_a_bag, a directory]
  note: not-regular
- case: directory-analyze-scenario
  cli: analyze
  argv: [bag_ok_small, --scenario, not_a_bag]
  expect: [not_a_bag, a directory]
  note: not-regular
- case: loop-leader-params
  cli: leader
  argv: [--ros-args, --params-file, '{tmp}/loop.yaml']
  expect: [loop.yaml, symlink loop]
  note: path
  make: [loop, loop.yaml]
- case: loop-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, '{tmp}/loop.yaml']
  expect: [loop.yaml, symlink loop]
  note: path
  make: [loop, loop.yaml]
- case: loop-launch-scenario
  cli: launch
  argv: ['{tmp}/loop.yaml', --out, '{tmp}/runs']
  expect: [loop.yaml, symlink loop]
  note: path
  make: [loop, loop.yaml]
- case: loop-compose-scenario
  cli: make_compose
  argv: ['{tmp}/loop.yaml', -o, '{tmp}/c/compose.yaml']
  expect: [loop.yaml, symlink loop]
  note: path
  make: [loop, loop.yaml]
- case: loop-analyze-bag
  cli: analyze
  argv: ['{tmp}/loop.mcap']
  expect: [loop.mcap, symbolic links]
  note: path
  make: [loop, loop.mcap]
- case: loop-replay-bag
  cli: replay
  argv: ['{tmp}/loop.mcap']
  expect: [loop.mcap, symbolic links]
  note: path
  make: [loop, loop.mcap]
- case: path-through-file-graph
  cli: simulate
  argv: [scenario_ok.yaml, --graph, scenario_ok.yaml/graph.yaml]
  expect: [scenario_ok.yaml/graph.yaml, not a directory]
  note: path
- case: path-through-file-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, scenario_ok.yaml/p.yaml]
  expect: [scenario_ok.yaml/p.yaml, not a directory]
  note: path
- case: path-through-file-bag
  cli: analyze
  argv: [scenario_ok.yaml/bag]
  expect: [scenario_ok.yaml/bag, Not a directory]
  note: path
- case: nul-byte-launch-graph
  cli: launch
  argv: [scenario_graph_nul.yaml, --out, '{tmp}/runs']
  expect: [scenario_graph_nul.yaml, graph]
  note: path
- case: nul-byte-compose-graph
  cli: make_compose
  argv: [scenario_graph_nul.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_graph_nul.yaml, graph]
  note: path
- case: huge-leader-params
  cli: leader
  argv: [--ros-args, --params-file, '{tmp}/huge.yaml']
  expect: [huge.yaml, 1 MiB cap]
  note: huge
  make: [huge, huge.yaml]
- case: huge-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, '{tmp}/huge.yaml']
  expect: [huge.yaml, 1 MiB cap]
  note: huge
  make: [huge, huge.yaml]
- case: huge-compose-scenario
  cli: make_compose
  argv: ['{tmp}/huge.yaml', -o, '{tmp}/c/compose.yaml']
  expect: [huge.yaml, 1 MiB cap]
  note: huge
  make: [huge, huge.yaml]
- case: huge-analyze-scenario
  cli: analyze
  argv: [bag_ok_small, --scenario, '{tmp}/huge.yaml']
  expect: [huge.yaml, 1 MiB cap]
  note: huge
  make: [huge, huge.yaml]
- case: huge-launch-graph
  cli: launch
  argv: [scenario_ok.yaml, --graph, '{tmp}/huge.yaml', --out, '{tmp}/runs']
  expect: [huge.yaml, 1 MiB cap for a graph file]
  note: huge
  make: [huge, huge.yaml]
- case: alias-bomb-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_agent_alias_bomb.yaml]
  expect: [params_agent_alias_bomb.yaml, aliases expand]
  note: alias
- case: alias-bomb-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, params_agent_alias_bomb.yaml]
  expect: [params_agent_alias_bomb.yaml, aliases expand]
  note: alias
- case: alias-bomb-compose-scenario
  cli: make_compose
  argv: [scenario_alias_bomb.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_alias_bomb.yaml, aliases expand]
  note: alias
- case: alias-bomb-analyze-scenario
  cli: analyze
  argv: [bag_ok_small, --scenario, scenario_alias_bomb.yaml]
  expect: [scenario_alias_bomb.yaml, aliases expand]
  note: alias
- case: alias-bomb-launch-graph
  cli: launch
  argv: [scenario_ok.yaml, --graph, graph_alias_bomb.yaml, --out, '{tmp}/runs']
  expect: [graph_alias_bomb.yaml, aliases expand]
  note: alias
- case: deep-nesting-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_agent_deep_nesting.yaml]
  expect: [params_agent_deep_nesting.yaml, nests deeper]
  note: nesting
- case: deep-nesting-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, params_agent_deep_nesting.yaml]
  expect: [params_agent_deep_nesting.yaml, nests deeper]
  note: nesting
- case: deep-nesting-launch-scenario
  cli: launch
  argv: [scenario_deep_nesting.yaml, --out, '{tmp}/runs']
  expect: [scenario_deep_nesting.yaml, nests deeper]
  note: nesting
- case: deep-nesting-compose-scenario
  cli: make_compose
  argv: [scenario_deep_nesting.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_deep_nesting.yaml, nests deeper]
  note: nesting
- case: unhashable-key-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_agent_unhashable_key.yaml]
  expect: [params_agent_unhashable_key.yaml, cannot be a key]
  note: keys
- case: unhashable-key-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, params_agent_unhashable_key.yaml]
  expect: [params_agent_unhashable_key.yaml, cannot be a key]
  note: keys
- case: unhashable-key-launch-scenario
  cli: launch
  argv: [scenario_unhashable_key.yaml, --out, '{tmp}/runs']
  expect: [scenario_unhashable_key.yaml, cannot be a key]
  note: keys
- case: unhashable-key-compose-graph
  cli: make_compose
  argv: [scenario_ok.yaml, --graph, graph_unhashable_key.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [graph_unhashable_key.yaml, cannot be a key]
  note: keys
- case: not-utf8-launch-scenario
  cli: launch
  argv: [scenario_not_utf8.yaml, --out, '{tmp}/runs']
  expect: [scenario_not_utf8.yaml, not UTF-8]
  note: encoding
- case: not-utf8-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, scenario_not_utf8.yaml]
  expect: [scenario_not_utf8.yaml, not UTF-8]
  note: encoding
- case: not-utf8-leader-params
  cli: leader
  argv: [--ros-args, --params-file, scenario_not_utf8.yaml]
  expect: [scenario_not_utf8.yaml, not UTF-8]
  note: encoding
- case: int-too-big-launch-scenario
  cli: launch
  argv: [scenario_int_too_big.yaml, --out, '{tmp}/runs']
  expect: [tuner.gamma, out of range]
  note: numbers
- case: int-too-big-compose-scenario
  cli: make_compose
  argv: [scenario_int_too_big.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [tuner.gamma, out of range]
  note: numbers
- case: int-too-big-launch-graph
  cli: launch
  argv: [scenario_ok.yaml, --graph, graph_int_too_big.yaml, --out, '{tmp}/runs']
  expect: [weights.1.leader, not a finite number]
  note: numbers
- case: long-value-launch
  cli: launch
  argv: [scenario_long_value.yaml, --out, '{tmp}/runs']
  expect: [reference.kind, …]
  note: quote
- case: long-key-compose
  cli: make_compose
  argv: [scenario_long_key.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [initial.kkkkkkkk, …]
  note: quote
- case: agents-1e9-graph-simulate
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_too_many_agents.yaml]
  expect: [graph_too_many_agents.yaml, agents, cap of 1000 agents, MAX_AGENTS]
  note: caps
- case: agents-1e9-graph-launch
  cli: launch
  argv: [scenario_ok.yaml, --graph, graph_too_many_agents.yaml, --out, '{tmp}/runs']
  expect: [graph_too_many_agents.yaml, cap of 1000 agents]
  note: caps
- case: agents-1e9-graph-compose
  cli: make_compose
  argv: [scenario_ok.yaml, --graph, graph_too_many_agents.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [graph_too_many_agents.yaml, cap of 1000 agents]
  note: caps
- case: agents-1e9-scenario-graph
  cli: simulate
  argv: [scenario_graph_too_many_agents.yaml]
  expect: [graph_too_many_agents.yaml, cap of 1000 agents]
  note: caps
- case: agents-1e9-analyze-graph
  cli: analyze
  argv: [bag_ok_small, --scenario, scenario_ok.yaml, --graph, graph_too_many_agents.yaml]
  expect: [graph_too_many_agents.yaml, cap of 1000 agents]
  note: caps
- case: make-graph-star-1e9
  cli: make_graph
  argv: [star, '1000000000']
  expect: [M, is 1000000000, MAX_AGENTS]
  note: caps
- case: make-graph-random-1e9
  cli: make_graph
  argv: [random, '1000000000', --seed, '3']
  expect: [M, is 1000000000, <= 1000]
  note: caps
- case: make-graph-star-1e9-float
  cli: make_graph
  argv: [star, 1e9]
  expect: [M, 'invalid int value: ''1e9''']
  note: caps
- case: netmrac-graph-star-1e9
  cli: netmrac
  argv: [graph, star, '1000000000']
  expect: [M, is 1000000000, MAX_AGENTS]
  note: caps
- case: dt-5e-324-simulate
  cli: simulate
  argv: [scenario_dt_tiny.yaml]
  expect: [scenario_dt_tiny.yaml, timing.delta, more than 1e308 times, MAX_ROUNDS]
  note: caps
- case: dt-5e-324-launch
  cli: launch
  argv: [scenario_dt_tiny.yaml, --out, '{tmp}/runs']
  expect: [scenario_dt_tiny.yaml, timing.delta, MAX_ROUNDS]
  note: caps
- case: dt-5e-324-leader-params-denormal
  cli: leader
  argv: [--ros-args, --params-file, params_leader_dt_tiny.yaml]
  expect: [params_leader_dt_tiny.yaml, timing.dt, must be a number]
  note: caps
- case: dt-5e-324-agent-params-denormal
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_dt_tiny.yaml]
  expect: [params_agent_dt_tiny.yaml, timing.dt, must be a number]
  note: caps
- case: delta-1e308-simulate
  cli: simulate
  argv: [scenario_delta_huge.yaml]
  expect: [scenario_delta_huge.yaml, timing.delta, is 1e+308, '<= 1e+07']
  note: caps
- case: delta-1e308-compose
  cli: make_compose
  argv: [scenario_delta_huge.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_delta_huge.yaml, timing.delta, '<= 1e+07']
  note: caps
- case: delta-1e308-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_leader_delta_huge.yaml]
  expect: [params_leader_delta_huge.yaml, timing.delta, '<= 1e+07']
  note: caps
- case: duration-1e308-file
  cli: simulate
  argv: [scenario_duration_huge.yaml]
  expect: [scenario_duration_huge.yaml, timing.duration, MAX_ROUNDS]
  note: caps
- case: duration-1e308-simulate-option
  cli: simulate
  argv: [scenario_ok.yaml, --duration, 1e308]
  expect: [--duration, is 1e+308 s, MAX_ROUNDS]
  note: caps
- case: duration-1e308-launch-option
  cli: launch
  argv: [scenario_ok.yaml, --duration, 1e308, --out, '{tmp}/runs']
  expect: [--duration, MAX_ROUNDS]
  note: caps
- case: duration-1e308-compose-option
  cli: make_compose
  argv: [scenario_ok.yaml, --duration, 1e308, -o, '{tmp}/c/compose.yaml']
  expect: [--duration, MAX_ROUNDS]
  note: caps
- case: duration-nan-option
  cli: launch
  argv: [scenario_ok.yaml, --duration, nan, --out, '{tmp}/runs']
  expect: [--duration, is nan]
  note: caps
- case: rounds-1e12-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_leader_rounds_huge.yaml]
  expect: [params_leader_rounds_huge.yaml, timing.rounds, an integer in 1..100000000]
  note: caps
- case: rounds-1e12-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_rounds_huge.yaml]
  expect: [params_agent_rounds_huge.yaml, timing.rounds, an integer in 1..100000000]
  note: caps
- case: leader-den-1e308-simulate
  cli: simulate
  argv: [scenario_leader_den_huge.yaml]
  expect: [scenario_leader_den_huge.yaml, 'leader.den[1]', out of range, MAX_COEFFICIENT]
  note: overflow
- case: leader-den-1e308-launch
  cli: launch
  argv: [scenario_leader_den_huge.yaml, --out, '{tmp}/runs']
  expect: ['leader.den[1]', out of range]
  note: overflow
- case: leader-den-1e308-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_leader_den_huge.yaml]
  expect: [params_leader_den_huge.yaml, 'leader.den[1]', out of range]
  note: overflow
- case: plant-num-1e308-simulate
  cli: simulate
  argv: [scenario_plant_coefficient_huge.yaml]
  expect: ['plants.default.num[0]', out of range]
  note: overflow
- case: plant-den-1e308-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_plant_den_huge.yaml]
  expect: [params_agent_plant_den_huge.yaml, 'plant.den[1]', out of range]
  note: overflow
- case: window-2e9-launch
  cli: launch
  argv: [scenario_ok.yaml, --window, '2000000000', --out, '{tmp}/runs']
  expect: [--window, is 2000000000, 1..4096, MAX_WINDOW]
  note: options
- case: window-float-launch
  cli: launch
  argv: [scenario_ok.yaml, --window, 2e9, --out, '{tmp}/runs']
  expect: [--window, is '2e9', an integer]
  note: options
- case: window-2e9-compose
  cli: make_compose
  argv: [scenario_ok.yaml, --window, '2000000000', -o, '{tmp}/c/compose.yaml']
  expect: [--window, MAX_WINDOW]
  note: options
- case: window-2e9-netmrac-launch
  cli: netmrac
  argv: [launch, scenario_ok.yaml, --window, '2000000000', --out, '{tmp}/runs']
  expect: [--window, MAX_WINDOW]
  note: options
- case: window-2e9-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_leader_window_huge.yaml]
  expect: [params_leader_window_huge.yaml, sync.window, 1..4096]
  note: options
- case: window-2e9-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_window_huge.yaml]
  expect: [params_agent_window_huge.yaml, sync.window, 1..4096]
  note: options
- case: window-2e9-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_window_huge.yaml]
  expect: [params_recorder_window_huge.yaml, sync.window, 1..4096]
  note: options
- case: timeout-1e9-launch
  cli: launch
  argv: [scenario_ok.yaml, --timeout, 1e9, --out, '{tmp}/runs']
  expect: [--timeout, is 1e+09, <= 86400]
  note: options
- case: timeout-zero-launch
  cli: launch
  argv: [scenario_ok.yaml, --timeout, '0', --out, '{tmp}/runs']
  expect: [--timeout, is 0]
  note: options
- case: timeout-inf-launch
  cli: launch
  argv: [scenario_ok.yaml, --timeout, inf, --out, '{tmp}/runs']
  expect: [--timeout, is inf]
  note: options
- case: timeout-text-compose
  cli: make_compose
  argv: [scenario_ok.yaml, --timeout, soon, -o, '{tmp}/c/compose.yaml']
  expect: [--timeout, is 'soon']
  note: options
- case: timeout-1e9-compose
  cli: make_compose
  argv: [scenario_ok.yaml, --timeout, 1e9, -o, '{tmp}/c/compose.yaml']
  expect: [--timeout, <= 86400]
  note: options
- case: timeout-1e9-leader-params
  cli: leader
  argv: [--ros-args, --params-file, params_leader_timeout_huge.yaml]
  expect: [params_leader_timeout_huge.yaml, sync.timeout, <= 86400]
  note: options
- case: timeout-1e9-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_timeout_huge.yaml]
  expect: [params_agent_timeout_huge.yaml, sync.timeout, <= 86400]
  note: options
- case: timeout-1e9-recorder-params
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_timeout_huge.yaml]
  expect: [params_recorder_timeout_huge.yaml, sync.timeout, <= 86400]
  note: options
- case: domain-id-negative-launch
  cli: launch
  argv: [scenario_ok.yaml, --domain-id, '-1', --out, '{tmp}/runs']
  expect: [--domain-id, '-1']
  note: options
- case: domain-id-text-launch
  cli: launch
  argv: [scenario_ok.yaml, --domain-id, x, --out, '{tmp}/runs']
  expect: [--domain-id, invalid int value]
  note: options
- case: group-negative-launch
  cli: launch
  argv: [scenario_ok.yaml, --group, '-2', --out, '{tmp}/runs']
  expect: [--group, is -2]
  note: options
- case: replay-rate-zero
  cli: replay
  argv: [not_a_bag, --rate, '0']
  expect: [--rate, is '0']
  note: replay
- case: replay-rate-tiny
  cli: replay
  argv: [not_a_bag, --rate, 1e-300]
  expect: [--rate, outside 0.001..1000]
  note: replay
- case: replay-rate-huge
  cli: replay
  argv: [not_a_bag, --rate, 1e300]
  expect: [--rate, outside 0.001..1000]
  note: replay
- case: replay-rate-text
  cli: replay
  argv: [not_a_bag, --rate, fast]
  expect: [--rate, is 'fast']
  note: replay
- case: replay-wait-timeout-inf
  cli: replay
  argv: [not_a_bag, --wait-timeout, inf]
  expect: [--wait-timeout, is inf]
  note: replay
- case: replay-wait-timeout-zero
  cli: replay
  argv: [not_a_bag, --wait-timeout, '0']
  expect: [--wait-timeout, is 0]
  note: replay
- case: replay-wait-timeout-text
  cli: replay
  argv: [not_a_bag, --wait-timeout, later]
  expect: [--wait-timeout, is 'later']
  note: replay
- case: replay-discovery-time-huge
  cli: replay
  argv: [not_a_bag, --discovery-time, 1e9]
  expect: [--discovery-time, <= 86400]
  note: replay
- case: replay-discovery-time-negative
  cli: replay
  argv: [not_a_bag, --discovery-time, '-1']
  expect: [--discovery-time, is -1]
  note: replay
- case: replay-domain-id-232
  cli: replay
  argv: [not_a_bag, --domain-id, '232']
  expect: [--domain-id, is 232, 0..231]
  note: replay
- case: replay-domain-id-negative
  cli: replay
  argv: [not_a_bag, --domain-id, '-1']
  expect: [--domain-id, is -1]
  note: replay
- case: replay-wait-subscribers-negative
  cli: replay
  argv: [not_a_bag, --wait-subscribers, '-3']
  expect: [--wait-subscribers, "is '-3'"]
  note: replay
- case: replay-timeline
  cli: replay
  argv: [not_a_bag, --timeline, backwards]
  expect: [--timeline, invalid choice]
  note: replay
- case: netmrac-replay-rate-zero
  cli: netmrac
  argv: [replay, not_a_bag, --rate, '0']
  expect: [--rate, is '0']
  note: replay
- case: plot-dev-null-simulate
  cli: simulate
  argv: [scenario_ok.yaml, --plot, /dev/null]
  expect: [--plot, /dev/null, 'character device, not a directory']
  note: output
- case: plot-through-file-simulate
  cli: simulate
  argv: [scenario_ok.yaml, --plot, scenario_ok.yaml/sub]
  expect: [--plot, scenario_ok.yaml, 'regular file, not a directory']
  note: output
- case: plot-dev-null-analyze
  cli: analyze
  argv: [not_a_bag, --plot, /dev/null]
  expect: [--plot, /dev/null, not a directory]
  note: output
- case: plot-through-file-analyze
  cli: analyze
  argv: [not_a_bag, --plot, scenario_ok.yaml/sub]
  expect: [--plot, 'regular file, not a directory']
  note: output
- case: plot-is-a-file-simulate
  cli: simulate
  argv: [scenario_ok.yaml, --plot, scenario_ok.yaml]
  expect: [--plot, scenario_ok.yaml, 'is a regular file, not a directory']
  note: output
- case: graph-o-dev-null
  cli: make_graph
  argv: [star, '3', -o, /dev/null]
  expect: [-o, /dev/null, 'character device, not a regular file']
  note: output
- case: graph-o-directory
  cli: make_graph
  argv: [star, '3', -o, not_a_bag]
  expect: [-o, not_a_bag, 'a directory, not a regular file']
  note: output
- case: graph-o-through-file
  cli: make_graph
  argv: [star, '3', -o, scenario_ok.yaml/g.yaml]
  expect: [-o, cannot write file, 'regular file, not a directory']
  note: output
- case: netmrac-graph-o-dev-null
  cli: netmrac
  argv: [graph, star, '3', -o, /dev/null]
  expect: [-o, /dev/null, character device]
  note: output
- case: compose-o-dev-null
  cli: make_compose
  argv: [scenario_ok.yaml, -o, /dev/null]
  expect: [-o, /dev/null, 'character device, not a regular file']
  note: output
- case: compose-o-directory
  cli: make_compose
  argv: [scenario_ok.yaml, -o, not_a_bag]
  expect: [-o, not_a_bag, 'a directory, not a regular file']
  note: output
- case: compose-o-through-file
  cli: make_compose
  argv: [scenario_ok.yaml, -o, scenario_ok.yaml/compose.yaml]
  expect: [-o, 'regular file, not a directory']
  note: output
- case: compose-params-is-a-file
  cli: make_compose
  argv: [scenario_ok.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [-o, params, 'regular file, not a directory']
  note: output
  make: [params_file, c]
- case: launch-out-dev-null
  cli: launch
  argv: [scenario_ok.yaml, --out, /dev/null]
  expect: [--out, /dev/null, not a directory]
  note: output
- case: launch-out-through-file
  cli: launch
  argv: [scenario_ok.yaml, --out, scenario_ok.yaml/runs]
  expect: [--out, 'regular file, not a directory']
  note: output
- case: paper-out-dev-null
  cli: paper
  argv: [--out, /dev/null, --table, t2]
  expect: [--out, /dev/null, not a directory]
  note: output
- case: paper-out-through-file
  cli: paper
  argv: [--out, scenario_ok.yaml/sub, --table, t2]
  expect: [--out, 'regular file, not a directory']
  note: output
- case: chunk-1e12-zstd-analyze
  cli: analyze
  argv: [bag_chunk_claims_1e12_zstd.mcap, --scenario, scenario_ok.yaml]
  expect: [bag_chunk_claims_1e12_zstd.mcap, a chunk claims 1e+12 bytes uncompressed]
  note: bag-size
- case: chunk-1e12-lz4-analyze
  cli: analyze
  argv: [bag_chunk_claims_1e12_lz4.mcap, --scenario, scenario_ok.yaml]
  expect: [bag_chunk_claims_1e12_lz4.mcap, a chunk claims 1e+12 bytes]
  note: bag-size
- case: chunk-1e12-zstd-replay
  cli: replay
  argv: [bag_chunk_claims_1e12_zstd.mcap]
  expect: [a chunk claims 1e+12 bytes]
  note: bag-size
- case: chunk-1e12-lz4-replay
  cli: replay
  argv: [bag_chunk_claims_1e12_lz4.mcap]
  expect: [a chunk claims 1e+12 bytes]
  note: bag-size
- case: chunk-1e12-netmrac-analyze
  cli: netmrac
  argv: [analyze, bag_chunk_claims_1e12_zstd.mcap, --scenario, scenario_ok.yaml]
  expect: [a chunk claims 1e+12 bytes]
  note: bag-size
- case: chunk-1e12-in-bag-directory
  cli: analyze
  argv: ['{tmp}/bagdir', --scenario, scenario_ok.yaml]
  expect: [a chunk claims 1e+12 bytes]
  note: bag-size
  make: [bagdir_chunk, bagdir]
- case: leader-rounds-zero
  cli: leader
  argv: [--ros-args, --params-file, params_leader_rounds_zero.yaml]
  expect: [params_leader_rounds_zero.yaml, timing.rounds, an integer in 1..100000000]
  note: params
- case: leader-unknown-parameter
  cli: leader
  argv: [--ros-args, --params-file, params_leader_gamma_unknown.yaml]
  expect: [params_leader_gamma_unknown.yaml, tuner.gamma, not a known parameter]
  note: params
- case: leader-amplitude-text
  cli: leader
  argv: [--ros-args, --params-file, params_leader_amplitude_text.yaml]
  expect: [params_leader_amplitude_text.yaml, reference.amplitude]
  note: params
- case: leader-den-scalar
  cli: leader
  argv: [--ros-args, --params-file, params_leader_den_scalar.yaml]
  expect: [params_leader_den_scalar.yaml, leader.den, must be a list]
  note: params
- case: agent-delta-not-multiple
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_delta_not_multiple.yaml]
  expect: [params_agent_delta_not_multiple.yaml, timing.delta, not a multiple of dt]
  note: params
- case: recorder-delta-1e-12
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_delta_tiny.yaml]
  expect: [params_recorder_delta_tiny.yaml, timing.delta, is 1e-12, '>= 1e-06']
  note: params
- case: recorder-rounds-zero
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_rounds_zero.yaml]
  expect: [params_recorder_rounds_zero.yaml, timing.rounds]
  note: params
- case: recorder-run-info-garbage
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_info_garbage.yaml]
  expect: [params_recorder_info_garbage.yaml, run.info_json, a JSON object]
  note: params
- case: recorder-scenario-file-missing
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_scenario_missing.yaml]
  expect: [nowhere_scenario.yaml, does not exist]
  note: params
- case: recorder-unknown-parameter
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_typo.yaml]
  expect: [params_recorder_typo.yaml, bag.pth, not a known parameter]
  note: params
- case: recorder-params-file-missing
  cli: recorder
  argv: [--ros-args, --params-file, nowhere_params.yaml]
  expect: [nowhere_params.yaml, does not exist]
  note: params
- case: leader-params-file-missing
  cli: leader
  argv: [--ros-args, --params-file, nowhere_params.yaml]
  expect: [nowhere_params.yaml, does not exist]
  note: params
- case: leader-params-malformed
  cli: leader
  argv: [--ros-args, --params-file, params_agent_malformed.yaml]
  expect: [params_agent_malformed.yaml, not valid YAML]
  note: params
- case: recorder-params-malformed
  cli: recorder
  argv: [--ros-args, --params-file, params_agent_malformed.yaml]
  expect: [params_agent_malformed.yaml, not valid YAML]
  note: params
- case: name-too-long-simulate-scenario
  cli: netmrac
  argv:
  - simulate
  - nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn
  expect:
  - scenario file
  - the name is too long
  note: path
- case: name-too-long-simulate-graph
  cli: netmrac
  argv:
  - simulate
  - scenario_ok.yaml
  - --graph
  - nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn
  expect:
  - graph file
  - the name is too long
  note: path
- case: name-too-long-analyze-scenario
  cli: netmrac
  argv:
  - analyze
  - bag_ok_small
  - --scenario
  - nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn
  expect:
  - scenario file
  - the name is too long
  note: path
- case: name-too-long-launch-scenario
  cli: netmrac
  argv:
  - launch
  - nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn
  - --out
  - '{tmp}/runs'
  expect:
  - scenario file
  - the name is too long
  note: path
