# Classes found by a fourth outside attack (docs/reliability.md): recursive aliases (a YAML
# node that contains its own alias hung the expansion check), integers past Python's
# 4300-digit limit, strings holding control characters or lone surrogates (escapes),
# JSON nested too deeply, payloads that are not their topic's type, and numbers or names
# with no cap (Delta, gains, agent ids, m, subscriber counts, node and topic names, docker
# user and image, replay's subscriber count). Same rules as manifest_classes.yaml.
- case: recursive-alias-simulate
  cli: simulate
  argv: [scenario_alias_recursive.yaml]
  expect: [scenario_alias_recursive.yaml, a recursive document]
  note: recursive-alias
- case: recursive-alias-in-a-section-launch
  cli: launch
  argv: [scenario_alias_recursive_map.yaml, --out, '{tmp}/runs']
  expect: [scenario_alias_recursive_map.yaml, a recursive document]
  note: recursive-alias
- case: recursive-alias-compose
  cli: make_compose
  argv: [scenario_alias_recursive.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_alias_recursive.yaml, a recursive document]
  note: recursive-alias
- case: recursive-alias-analyze-scenario
  cli: analyze
  argv: [bag_ok_small, --scenario, scenario_alias_recursive.yaml]
  expect: [scenario_alias_recursive.yaml, a recursive document]
  note: recursive-alias
- case: recursive-alias-graph
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_alias_recursive.yaml]
  expect: [graph_alias_recursive.yaml, a recursive document]
  note: recursive-alias
- case: recursive-alias-make-graph-free-agent-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_alias_recursive.yaml]
  expect: [params_agent_alias_recursive.yaml, a recursive document]
  note: recursive-alias
- case: integer-past-the-digit-limit-simulate
  cli: simulate
  argv: [scenario_int_5000_digits.yaml]
  expect: [scenario_int_5000_digits.yaml, too long to read, 4300 digits]
  note: huge-integer
- case: integer-past-the-digit-limit-launch
  cli: launch
  argv: [scenario_int_5000_digits.yaml, --out, '{tmp}/runs']
  expect: [scenario_int_5000_digits.yaml, too long to read]
  note: huge-integer
- case: control-character-in-a-name-compose
  cli: make_compose
  argv: [scenario_name_control.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_name_control.yaml, the control character U+001B]
  note: not-text
- case: nul-in-a-name-simulate
  cli: simulate
  argv: [scenario_name_nul.yaml]
  expect: [scenario_name_nul.yaml, the control character U+0000]
  note: not-text
- case: surrogate-in-a-name-simulate
  cli: simulate
  argv: [scenario_name_surrogate.yaml]
  expect: [scenario_name_surrogate.yaml, Unicode character escape]
  note: not-text
- case: surrogate-in-a-name-launch
  cli: launch
  argv: [scenario_name_surrogate.yaml, --out, '{tmp}/runs']
  expect: [scenario_name_surrogate.yaml, Unicode character escape]
  note: not-text
- case: recorder-run-info-nested-too-deeply
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_info_deep.yaml]
  expect: [params_recorder_info_deep.yaml, run.info_json, nests too deeply]
  note: deep-json
- case: recorder-run-info-surrogate
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_info_surrogate.yaml]
  expect: [params_recorder_info_surrogate.yaml, run.info_json, a lone surrogate U+D800]
  note: not-text
- case: recorder-delta-huge
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_delta_huge.yaml]
  expect: [params_recorder_delta_huge.yaml, timing.delta, '<= 1e+07']
  note: caps
- case: recorder-topic-not-a-ros-name
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_topic_bad_name.yaml]
  expect: [params_recorder_topic_bad_name.yaml, 'topics[0]', topic names matching]
  note: names
- case: scenario-gamma-huge
  cli: simulate
  argv: [scenario_gamma_huge.yaml]
  expect: [scenario_gamma_huge.yaml, tuner.gamma, '<= 1e+06']
  note: caps
- case: scenario-beta-huge-launch
  cli: launch
  argv: [scenario_beta_huge.yaml, --out, '{tmp}/runs']
  expect: [scenario_beta_huge.yaml, tuner.beta, '<= 1e+06']
  note: caps
- case: agent-ids-twice
  cli: agent
  argv: [--agents, '1,1', --ros-args, --params-file, params_agent_ok.yaml]
  expect: [--agents, names agent 1 more than once]
  note: caps
- case: agent-ids-range-huge
  cli: agent
  argv: [--agents, 1-1000000000000, --ros-args, --params-file, params_agent_ok.yaml]
  expect: [--agents, agent ids in 1..1000]
  note: caps
- case: agent-m-huge
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_m_huge.yaml]
  expect: [params_agent_m_huge.yaml, m, an integer in 1..1000]
  note: caps
- case: leader-subscribers-huge
  cli: leader
  argv: [--ros-args, --params-file, params_leader_subscribers_huge.yaml]
  expect: [params_leader_subscribers_huge.yaml, r_subscribers, an integer in 0..1001]
  note: caps
- case: leader-ready-node-not-a-ros-name
  cli: leader
  argv: [--ros-args, --params-file, params_leader_ready_bad_name.yaml]
  expect: [params_leader_ready_bad_name.yaml, 'ready_nodes[0]', node names matching]
  note: names
- case: compose-user-huge
  cli: make_compose
  argv: [scenario_ok.yaml, --user, '99999999999999999999', -o, '{tmp}/c/compose.yaml']
  expect: [--user, UID or UID:GID in 0..]
  note: caps
- case: compose-image-empty
  cli: make_compose
  argv: [scenario_ok.yaml, --image, '', -o, '{tmp}/c/compose.yaml']
  expect: [--image, a Docker image reference]
  note: names
- case: replay-wait-count-huge
  cli: replay
  argv: [bag_ok_small, --wait-subscribers, '1000000000']
  expect: [--wait-subscribers, N in 0..1000]
  note: caps
- case: analyze-payload-not-cdr
  cli: analyze
  argv: [bag_payload_not_cdr.mcap]
  expect: [bag_payload_not_cdr.mcap, /leader/r, is not a CDR JointState]
  note: payload
- case: replay-payload-without-a-stamp
  cli: replay
  argv: [bag_payload_empty.mcap, --discovery-time, '0.1']
  expect: [/leader/r, holds no stamp]
  note: payload
