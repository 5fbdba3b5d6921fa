# Hostile inputs (docs/reliability.md): files that are not regular files, too big, an alias
# bomb, deep nesting, unhashable keys, numbers too big for a float, huge values in messages,
# foreign files in a bag directory, options Fast DDS cannot use. Same rules as manifest.yaml
# (exit 2, one line, no traceback), plus: no case may take more than HOSTILE_SECONDS, and the
# line stays short (values are quoted with at most 60 characters).
# `make: [kind, name]` creates {tmp}/name at run time (nothing hostile is committed):
#   fifo (a named pipe), loop (a symlink to itself), huge (a sparse 2 MiB file),
#   zero (a symlink to /dev/zero), dir (a directory named like a file).
- case: hostile-scenario-fifo
  cli: simulate
  make: [fifo, fifo.yaml]
  argv: ['{tmp}/fifo.yaml']
  expect: [fifo.yaml, cannot be read as a scenario file, FIFO]
- case: hostile-graph-fifo
  cli: simulate
  make: [fifo, fifo.yaml]
  argv: [scenario_ok.yaml, --graph, '{tmp}/fifo.yaml']
  expect: [fifo.yaml, cannot be read as a graph file, FIFO]
- case: hostile-params-fifo
  cli: agent
  make: [fifo, fifo.yaml]
  argv: [--agents, '1', --ros-args, --params-file, '{tmp}/fifo.yaml']
  expect: [fifo.yaml, cannot be read as a ROS params file, FIFO]
- case: hostile-leader-params-fifo
  cli: leader
  make: [fifo, fifo.yaml]
  argv: [--ros-args, --params-file, '{tmp}/fifo.yaml']
  expect: [fifo.yaml, FIFO]
- case: hostile-recorder-params-fifo
  cli: recorder
  make: [fifo, fifo.yaml]
  argv: [--ros-args, --params-file, '{tmp}/fifo.yaml']
  expect: [fifo.yaml, FIFO]
- case: hostile-launch-scenario-fifo
  cli: launch
  make: [fifo, fifo.yaml]
  argv: ['{tmp}/fifo.yaml', --out, '{tmp}/runs']
  expect: [fifo.yaml, FIFO]
- case: hostile-scenario-dev-zero
  cli: simulate
  argv: [/dev/zero]
  expect: [/dev/zero, cannot be read as a scenario file, character device]
- case: hostile-graph-dev-zero
  cli: simulate
  argv: [scenario_ok.yaml, --graph, /dev/zero]
  expect: [/dev/zero, graph file, character device]
- case: hostile-params-dev-zero
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, /dev/zero]
  expect: [/dev/zero, character device]
- case: hostile-scenario-link-to-dev-zero
  cli: simulate
  make: [zero, zero.yaml]
  argv: ['{tmp}/zero.yaml']
  expect: [zero.yaml, character device]
- case: hostile-scenario-directory
  cli: simulate
  make: [dir, dir.yaml]
  argv: ['{tmp}/dir.yaml']
  expect: [dir.yaml, cannot be read as a scenario file, a directory]
- case: hostile-leader-params-directory
  cli: leader
  argv: [--ros-args, --params-file, not_a_bag]
  expect: [not_a_bag, a directory]
- case: hostile-scenario-symlink-loop
  cli: simulate
  make: [loop, loop.yaml]
  argv: ['{tmp}/loop.yaml']
  expect: [loop.yaml, symlink loop]
- case: hostile-graph-symlink-loop
  cli: simulate
  make: [loop, loop.yaml]
  argv: [scenario_ok.yaml, --graph, '{tmp}/loop.yaml']
  expect: [loop.yaml, symlink loop]
- case: hostile-params-symlink-loop
  cli: agent
  make: [loop, loop.yaml]
  argv: [--agents, '1', --ros-args, --params-file, '{tmp}/loop.yaml']
  expect: [loop.yaml, symlink loop]
- case: hostile-scenario-path-through-a-file
  cli: simulate
  argv: [scenario_ok.yaml/sub]
  expect: [scenario_ok.yaml/sub, not a directory]
- case: hostile-scenario-huge
  cli: simulate
  make: [huge, huge.yaml]
  argv: ['{tmp}/huge.yaml']
  expect: [huge.yaml, 2 MiB, 1 MiB cap for a scenario file]
- case: hostile-graph-huge
  cli: simulate
  make: [huge, huge.yaml]
  argv: [scenario_ok.yaml, --graph, '{tmp}/huge.yaml']
  expect: [huge.yaml, 1 MiB cap for a graph file]
- case: hostile-params-huge
  cli: agent
  make: [huge, huge.yaml]
  argv: [--agents, '1', --ros-args, --params-file, '{tmp}/huge.yaml']
  expect: [huge.yaml, 1 MiB cap for a ROS params file]
- case: hostile-launch-scenario-huge
  cli: launch
  make: [huge, huge.yaml]
  argv: ['{tmp}/huge.yaml', --out, '{tmp}/runs']
  expect: [huge.yaml, 1 MiB cap]
- case: hostile-scenario-not-utf8
  cli: simulate
  argv: [scenario_not_utf8.yaml]
  expect: [scenario_not_utf8.yaml, not UTF-8 text]
- case: hostile-scenario-alias-bomb
  cli: simulate
  argv: [scenario_alias_bomb.yaml]
  expect: [scenario_alias_bomb.yaml, aliases expand to more than 10000 values]
- case: hostile-graph-alias-bomb
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_alias_bomb.yaml]
  expect: [graph_alias_bomb.yaml, aliases expand to more than 10000 values]
- case: hostile-params-alias-bomb
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_alias_bomb.yaml]
  expect: [params_agent_alias_bomb.yaml, aliases expand]
- case: hostile-launch-alias-bomb
  cli: launch
  argv: [scenario_alias_bomb.yaml, --out, '{tmp}/runs']
  expect: [scenario_alias_bomb.yaml, aliases expand]
- case: hostile-scenario-deep-nesting
  cli: simulate
  argv: [scenario_deep_nesting.yaml]
  expect: [scenario_deep_nesting.yaml, nests deeper than 64 levels]
- case: hostile-graph-deep-nesting
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_deep_nesting.yaml]
  expect: [graph_deep_nesting.yaml, nests deeper than 64 levels]
- case: hostile-params-deep-nesting
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_deep_nesting.yaml]
  expect: [params_agent_deep_nesting.yaml, nests deeper]
- case: hostile-scenario-unhashable-key
  cli: simulate
  argv: [scenario_unhashable_key.yaml]
  expect: [scenario_unhashable_key.yaml, 'a key is list [1, 2], which cannot be a key']
- case: hostile-graph-unhashable-key
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_unhashable_key.yaml]
  expect: [graph_unhashable_key.yaml, 'a key is dict {1: 2}']
- case: hostile-params-unhashable-key
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_unhashable_key.yaml]
  expect: [params_agent_unhashable_key.yaml, cannot be a key]
- case: hostile-scenario-int-too-big
  cli: simulate
  argv: [scenario_int_too_big.yaml]
  expect: [tuner.gamma, is out of range, an integer of about 400 digits]
- case: hostile-scenario-negative-int-too-big
  cli: simulate
  argv: [scenario_int_too_big_negative.yaml]
  expect: [timing.dt, is out of range]
- case: hostile-graph-int-too-big
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_int_too_big.yaml]
  expect: [weights.1.leader, an integer of about 400 digits, not a finite number]
- case: hostile-scenario-long-value
  cli: simulate
  argv: [scenario_long_value.yaml]
  expect: [reference.kind, "is 'ramprampramp", "…", step | square | sine | sines]
- case: hostile-scenario-long-key
  cli: simulate
  argv: [scenario_long_key.yaml]
  expect: [initial.kkkkkkkk, "…", is not a known key]
- case: hostile-scenario-graph-nul-byte
  cli: simulate
  argv: [scenario_graph_nul.yaml]
  expect: [scenario_graph_nul.yaml, a string holds the control character U+0000]
- case: hostile-recorder-bag-path-relative
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_foreign_dir.yaml]
  expect: [bag.path, is the relative path 'someones_bags', an absolute path]
  note: a foreign bag directory (absolute) is test_foreign_bag_directory_survives_the_recorder
- case: hostile-launch-domain-id-232
  cli: launch
  argv: [scenario_ok.yaml, --domain-id, '232', --out, '{tmp}/runs']
  expect: [--domain-id, 232 is too high, port 65649 > 65535, 0..231]
