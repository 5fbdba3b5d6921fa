# The classes of issue 24 (trust at every edge) for the entry points that meet them; `note`
# names the class (docs/reliability.md, "Trust at every edge"). Same rules as the other
# manifests: exit 2, one line, no traceback, a line of at most LINE characters; `env` sets
# variables for the command, `make` kinds are those of test_bad_inputs.py (damaged bags,
# planted links to {tmp}/victim.txt or {tmp}/victim_dir, which must stay unchanged).
# Class 1 (recorded data) and class 6 (restarts) are fault tests in tests/reliability.

# -- class 2: user text never becomes syntax (names are one line of printable text) --------
- case: name-newline-compose
  cli: make_compose
  argv: [scenario_name_newline.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_name_newline.yaml, 'name:', 'holds a line break (U+000A)', one line of printable text]
  note: user-text
- case: name-newline-simulate
  cli: simulate
  argv: [scenario_name_newline.yaml]
  expect: [scenario_name_newline.yaml, 'name:', line break]
  note: user-text
- case: name-newline-launch
  cli: launch
  argv: [scenario_name_newline.yaml, --out, '{tmp}/runs']
  expect: [scenario_name_newline.yaml, 'name:', line break]
  note: user-text
- case: name-newline-netmrac-compose
  cli: netmrac
  argv: [compose, scenario_name_newline.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_name_newline.yaml, 'name:', line break]
  note: user-text
- case: name-bidi-compose
  cli: make_compose
  argv: [scenario_name_bidi.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_name_bidi.yaml, '\u202e', format character U+202E, RIGHT-TO-LEFT OVERRIDE]
  note: user-text
- case: name-bidi-launch
  cli: launch
  argv: [scenario_name_bidi.yaml, --out, '{tmp}/runs']
  expect: [scenario_name_bidi.yaml, format character U+202E]
  note: user-text
- case: name-tab
  cli: simulate
  argv: [scenario_name_tab.yaml]
  expect: [scenario_name_tab.yaml, 'holds a tab (U+0009)']
  note: user-text
- case: name-zero-width-joiner
  cli: simulate
  argv: [scenario_name_zero_width.yaml]
  expect: [scenario_name_zero_width.yaml, format character U+200D, ZERO WIDTH JOINER]
  note: user-text
- case: name-line-separator
  cli: make_compose
  argv: [scenario_name_line_separator.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_name_line_separator.yaml, line separator (U+2028)]
  note: user-text
- case: name-blank
  cli: simulate
  argv: [scenario_name_empty.yaml]
  expect: [scenario_name_empty.yaml, 'name:', not empty]
  note: user-text
- case: description-bidi
  cli: simulate
  argv: [scenario_description_bidi.yaml]
  expect: [scenario_description_bidi.yaml, 'description:', format character U+202E]
  note: user-text
- case: graph-name-newline-simulate
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_name_newline.yaml]
  expect: [graph_name_newline.yaml, 'name:', line break]
  note: user-text
- case: graph-name-newline-compose
  cli: make_compose
  argv: [scenario_ok.yaml, --graph, graph_name_newline.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [graph_name_newline.yaml, 'name:', line break]
  note: user-text
- case: graph-name-bidi-launch
  cli: launch
  argv: [scenario_ok.yaml, --graph, graph_name_bidi.yaml, --out, '{tmp}/runs']
  expect: [graph_name_bidi.yaml, format character U+202E]
  note: user-text
- case: name-newline-analyze-scenario
  cli: analyze
  argv: [bag_ok_small, --scenario, scenario_name_newline.yaml]
  expect: [scenario_name_newline.yaml, line break]
  note: user-text

# -- class 3: nothing is written through a planted link ------------------------------------
- case: graph-o-onto-a-link
  cli: make_graph
  argv: [star, '3', -o, '{tmp}/g.yaml']
  expect: [-o, g.yaml, is a symbolic link, never writes through a link]
  note: links
  make: [link, g.yaml]
- case: netmrac-graph-o-onto-a-link
  cli: netmrac
  argv: [graph, path, '4', -o, '{tmp}/g.yaml']
  expect: [-o, is a symbolic link]
  note: links
  make: [link, g.yaml]
- case: compose-o-onto-a-link
  cli: make_compose
  argv: [scenario_ok.yaml, -o, '{tmp}/compose.yaml']
  expect: [-o, compose.yaml, is a symbolic link]
  note: links
  make: [link, compose.yaml]
- case: compose-params-is-a-link
  cli: make_compose
  argv: [scenario_ok.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [-o, c/params, is a symbolic link, never writes through a link]
  note: links
  make: [dir_link, c/params]
- case: compose-out-is-a-link
  cli: netmrac
  argv: [compose, scenario_ok.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [-o, c/out, is a symbolic link]
  note: links
  make: [dir_link, c/out]

# -- class 4: no quiet wrong numbers ---------------------------------------------------------
- case: bag-nan-sample
  cli: analyze
  argv: ['{tmp}/bag']
  expect: [bag, /agent_2/state, message 41, holds nan in field 'y', finite values]
  note: samples
  make: [bag_nan, bag]
- case: bag-nan-sample-json
  cli: analyze
  argv: ['{tmp}/bag', --json]
  expect: [/agent_2/state, holds nan]
  note: samples
  make: [bag_nan, bag]
- case: bag-inf-sample
  cli: analyze
  argv: ['{tmp}/bag']
  expect: [/leader/r, message 31, holds inf in field 'r']
  note: samples
  make: [bag_inf, bag]
- case: bag-huge-sample
  cli: analyze
  argv: ['{tmp}/bag']
  expect: [round 40 (t = 0.2 s), /agent_2/state, holds a damaged sample, the graph is right]
  note: samples
  make: [bag_huge, bag]
- case: bag-swapped-stamps
  cli: analyze
  argv: ['{tmp}/bag']
  expect: [/leader/r, message 42, out of order]
  note: samples
  make: [bag_swapped, bag]
- case: bag-nanosec-analyze
  cli: analyze
  argv: ['{tmp}/bag']
  expect: [/agent_2/state, message 41, nanosec is 1200000000, not below 10^9]
  note: samples
  make: [bag_nanosec, bag]
- case: bag-nanosec-replay
  cli: replay
  argv: ['{tmp}/bag', --rate, '1000']
  expect: [/agent_2/state, 1200000000 ns, not below 10^9]
  note: samples
  make: [bag_nanosec, bag]
- case: bag-nan-sample-netmrac
  cli: netmrac
  argv: [analyze, '{tmp}/bag', --md]
  expect: [/agent_2/state, holds nan]
  note: samples
  make: [bag_nan, bag]
- case: window-from-nan
  cli: analyze
  argv: [bag_ok_small, --from, nan]
  expect: ['--from:', is nan, a finite number]
  note: window
- case: window-to-inf
  cli: analyze
  argv: [bag_ok_small, --to, inf]
  expect: ['--to:', is inf, a finite number]
  note: window
- case: window-outside
  cli: analyze
  argv: [bag_ok_small, --from, '100']
  expect: [bag_ok_small, has no samples in the window]
  note: window
- case: dot-path-is-a-path
  cli: simulate
  argv: [./default]
  expect: [default, scenario file does not exist]
  note: paths-not-names
- case: dot-path-is-a-path-graph
  cli: simulate
  argv: [scenario_ok.yaml, --graph, ./star_5]
  expect: [star_5, graph file does not exist]
  note: paths-not-names
- case: dot-path-is-a-path-netmrac
  cli: netmrac
  argv: [launch, ./paper_m1, --out, '{tmp}/runs']
  expect: [paper_m1, scenario file does not exist]
  note: paths-not-names
- case: env-domain-negative-replay
  cli: replay
  argv: [bag_ok_small]
  env: {ROS_DOMAIN_ID: '-1'}
  expect: ['ROS_DOMAIN_ID:', is -1, an integer in 0..231]
  note: environment
- case: env-domain-too-high-replay
  cli: replay
  argv: [bag_ok_small]
  env: {ROS_DOMAIN_ID: '999'}
  expect: ['ROS_DOMAIN_ID:', is 999, cannot map it to UDP ports]
  note: environment
- case: env-domain-text-replay
  cli: replay
  argv: [bag_ok_small]
  env: {ROS_DOMAIN_ID: abc}
  expect: ['ROS_DOMAIN_ID:', "'abc'", not an integer]
  note: environment
- case: env-domain-negative-leader
  cli: leader
  argv: [--ros-args, --params-file, params_agent_ok.yaml]
  env: {ROS_DOMAIN_ID: '-1'}
  expect: ['ROS_DOMAIN_ID:', is -1, an integer in 0..232]
  note: environment
- case: env-domain-text-agent
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_ok.yaml]
  env: {ROS_DOMAIN_ID: abc}
  expect: ['ROS_DOMAIN_ID:', not an integer]
  note: environment
- case: env-domain-too-high-recorder
  cli: recorder
  argv: [--ros-args, --params-file, params_agent_ok.yaml]
  env: {ROS_DOMAIN_ID: '999'}
  expect: ['ROS_DOMAIN_ID:', is 999]
  note: environment

# -- class 5: no tracebacks from bags or the environment ------------------------------------
- case: bag-state-without-y
  cli: analyze
  argv: ['{tmp}/bag']
  expect: [/agent_1/state, lack the field(s) y, "'why, e, u"]
  note: samples
  make: [bag_no_y, bag]
- case: env-rmw-replay
  cli: replay
  argv: [bag_ok_small]
  env: {RMW_IMPLEMENTATION: rmw_cyclonedds_cpp}
  expect: ['RMW_IMPLEMENTATION:', "'rmw_cyclonedds_cpp'", rmw_fastrtps_cpp]
  note: environment
- case: env-rmw-agent
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_ok.yaml]
  env: {RMW_IMPLEMENTATION: rmw_connextdds}
  expect: ['RMW_IMPLEMENTATION:', rmw_connextdds]
  note: environment
- case: env-ascii-console
  cli: simulate
  argv: [scenario_unicode_key.yaml]
  env: {PYTHONIOENCODING: ascii}
  expect: [scenario_unicode_key.yaml, 't\xfcn\xe9r', is not a known key]
  note: environment
- case: env-ascii-console-netmrac
  cli: netmrac
  argv: [simulate, scenario_unicode_key.yaml]
  env: {PYTHONIOENCODING: ascii}
  expect: ['t\xfcn\xe9r']
  note: environment

# -- class 7: messages say what happened; options that cannot mean anything are refused ----
- case: yaml-merge-key
  cli: simulate
  argv: [scenario_merge_key.yaml]
  expect: [scenario_merge_key.yaml, line 4, merge key (<<) is not expanded, write the keys out]
  note: messages
- case: yaml-foreign-tag
  cli: make_compose
  argv: [scenario_foreign_tag.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_foreign_tag.yaml, python/object/apply, is not read by netmrac]
  note: messages
- case: plants-key-float
  cli: simulate
  argv: [scenario_plants_key_float.yaml]
  expect: [plants.agents.2.0, the key 2.0 (float) is not an agent id]
  note: messages
- case: plants-key-text
  cli: launch
  argv: [scenario_plants_key_text.yaml, --out, '{tmp}/runs']
  expect: [plants.agents.2, "the key '2' (str) is not an agent id"]
  note: messages
- case: description-list
  cli: simulate
  argv: [scenario_description_list.yaml]
  expect: [scenario_description_list.yaml, 'description:', must be text]
  note: messages
- case: graph-description-list
  cli: make_compose
  argv: [scenario_ok.yaml, --graph, graph_description_list.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [graph_description_list.yaml, 'description:', must be text]
  note: messages
- case: plot-empty-simulate
  cli: simulate
  argv: [scenario_ok.yaml, --plot, '']
  expect: ['--plot:', "''", is an empty file name]
  note: options
- case: plot-empty-analyze
  cli: analyze
  argv: [bag_ok_small, --plot, '']
  expect: ['--plot:', is an empty file name]
  note: options
- case: only-empty
  cli: launch
  argv: [scenario_ok.yaml, --out, '{tmp}/runs', --domain-id, '200', --only, '']
  expect: ['--only:', holds an empty name]
  note: options
- case: only-trailing-comma
  cli: launch
  argv: [scenario_ok.yaml, --out, '{tmp}/runs', --domain-id, '200', --only, 'leader,']
  expect: ['--only:', holds an empty name]
  note: options
- case: only-twice
  cli: launch
  argv: [scenario_ok.yaml, --out, '{tmp}/runs', --domain-id, '200', --only, 'leader,leader']
  expect: ['--only:', names leader more than once]
  note: options
- case: only-agent-twice
  cli: netmrac
  argv: [launch, scenario_ok.yaml, --out, '{tmp}/runs', --domain-id, '200', --only, 'agents:1-2,agent_2']
  expect: ['--only:', names agent_2 more than once]
  note: options
- case: group-huge-launch
  cli: launch
  argv: [scenario_ok.yaml, --out, '{tmp}/runs', --group, '100000000000000000000']
  expect: ['--group:', is 100000000000000000000, 1..1000]
  note: options
- case: group-huge-compose
  cli: make_compose
  argv: [scenario_ok.yaml, -o, '{tmp}/c/compose.yaml', --group, '100000000000000000000']
  expect: ['--group:', 1..1000]
  note: options
- case: group-negative-compose
  cli: netmrac
  argv: [compose, scenario_ok.yaml, -o, '{tmp}/c/compose.yaml', --group, '-1']
  expect: ['--group:', is -1]
  note: options
