# Bad-input corpus: case -> CLI -> argv (run in cases/; {tmp} = the test's tmp_path) -> phrases the
# one-line error must hold. Every case must exit 2, print one line on stderr, no traceback.
# CLIs: simulate, launch, make_graph, make_compose, analyze, replay, paper (scripts/*.py) and the
# nodes started by hand: agent, leader, recorder (python -m ...).
- case: graph-malformed
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_malformed.yaml]
  expect: [graph_malformed.yaml, not valid YAML, line 6]
- case: graph-duplicate-row
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_duplicate_row.yaml]
  expect: [graph_duplicate_row.yaml, duplicate key 2, line 7]
- case: graph-list
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_list.yaml]
  expect: [graph_list.yaml, (top level), must be a mapping, 'keys name, agents, weights']
- case: graph-unknown-key
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_unknown_key.yaml]
  expect: [graph_unknown_key.yaml, wieghts, not a known key, weights]
- case: graph-missing-weights
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_missing_weights.yaml]
  expect: [graph_missing_weights.yaml, weights, is missing]
- case: graph-agents-text
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_agents_text.yaml]
  expect: [graph_agents_text.yaml, agents, '''three''', an integer >= 1]
- case: graph-agents-zero
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_agents_zero.yaml]
  expect: [graph_agents_zero.yaml, agents, is 0, an integer >= 1]
- case: graph-self-loop
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_self_loop.yaml]
  expect: [graph_self_loop.yaml, weights.2.2, self-loop]
- case: graph-zero-weight
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_zero_weight.yaml]
  expect: [graph_zero_weight.yaml, weights.2.1, not positive, a number > 0]
- case: graph-negative-weight
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_negative_weight.yaml]
  expect: [graph_negative_weight.yaml, weights.2.3, not positive, a number > 0]
- case: graph-nan-weight
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_nan_weight.yaml]
  expect: [graph_nan_weight.yaml, weights.2.1, nan is not a finite number]
- case: graph-inf-weight
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_inf_weight.yaml]
  expect: [graph_inf_weight.yaml, weights.2.1, inf is not a finite number]
- case: graph-text-weight
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_text_weight.yaml]
  expect: [graph_text_weight.yaml, weights.2.1, '''half'' is not a finite number']
- case: graph-row-sum
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_row_sum.yaml]
  expect: [graph_row_sum.yaml, weights.3, sum to 1.25, summing to 1]
  note: with D = I an unbalanced network is a row not summing to 1 (Remark 2)
- case: graph-unreachable
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_unreachable.yaml]
  expect: [graph_unreachable.yaml, weights, '2, 3 not reachable from the leader', Remark 2]
- case: graph-missing-row
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_missing_row.yaml]
  expect: [graph_missing_row.yaml, weights, no row for agent(s) 3]
- case: graph-unknown-neighbour
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_unknown_neighbour.yaml]
  expect: [graph_unknown_neighbour.yaml, weights.3.7, unknown neighbour 7, agent id 1..3]
- case: graph-row-out-of-range
  cli: simulate
  argv: [scenario_ok.yaml, --graph, graph_row_out_of_range.yaml]
  expect: [graph_row_out_of_range.yaml, weights.4, not an agent id, 1..3]
- case: graph-file-missing
  cli: simulate
  argv: [scenario_ok.yaml, --graph, nowhere_graph.yaml]
  expect: [nowhere_graph.yaml, graph file does not exist]
- case: graph-file-is-directory
  cli: simulate
  argv: [scenario_ok.yaml, --graph, not_a_bag]
  expect: [not_a_bag, cannot be read as a graph file]
- case: scenario-malformed
  cli: simulate
  argv: [scenario_malformed.yaml]
  expect: [scenario_malformed.yaml, not valid YAML, line 10]
- case: scenario-duplicate-key
  cli: simulate
  argv: [scenario_duplicate_key.yaml]
  expect: [scenario_duplicate_key.yaml, duplicate key 'tuner', line 11]
- case: scenario-typo-gamam
  cli: simulate
  argv: [scenario_typo_gamam.yaml]
  expect: [scenario_typo_gamam.yaml, tuner.gamam, not a known key, 'kind, gamma, beta, mu']
- case: scenario-unknown-top
  cli: simulate
  argv: [scenario_unknown_top.yaml]
  expect: [scenario_unknown_top.yaml, intial, not a known key, initial]
- case: scenario-list
  cli: simulate
  argv: [scenario_list.yaml]
  expect: [scenario_list.yaml, (top level), must be a mapping]
- case: scenario-empty
  cli: simulate
  argv: [scenario_empty.yaml]
  expect: [scenario_empty.yaml, (top level), 'must be a mapping, got nothing']
- case: scenario-gamma-zero
  cli: simulate
  argv: [scenario_gamma_zero.yaml]
  expect: [scenario_gamma_zero.yaml, tuner.gamma, is 0, '> 0']
- case: scenario-gamma-negative
  cli: simulate
  argv: [scenario_gamma_negative.yaml]
  expect: [scenario_gamma_negative.yaml, tuner.gamma, is -0.5, '> 0']
- case: scenario-gamma-nan
  cli: simulate
  argv: [scenario_gamma_nan.yaml]
  expect: [scenario_gamma_nan.yaml, tuner.gamma, is nan, finite]
- case: scenario-gamma-inf
  cli: simulate
  argv: [scenario_gamma_inf.yaml]
  expect: [scenario_gamma_inf.yaml, tuner.gamma, is inf, finite]
- case: scenario-gamma-text
  cli: simulate
  argv: [scenario_gamma_text.yaml]
  expect: [scenario_gamma_text.yaml, tuner.gamma, must be a number, '''fast''']
- case: scenario-beta-negative
  cli: simulate
  argv: [scenario_beta_negative.yaml]
  expect: [scenario_beta_negative.yaml, tuner.beta, is -1, '> 0']
- case: scenario-mu-negative
  cli: simulate
  argv: [scenario_mu_negative.yaml]
  expect: [scenario_mu_negative.yaml, tuner.mu, is -0.1, '>= 0']
- case: scenario-tuner-kind
  cli: simulate
  argv: [scenario_tuner_kind.yaml]
  expect: [scenario_tuner_kind.yaml, tuner.kind, '''adam''', gradient | ht1 | ht2]
- case: scenario-tuner-kind-missing
  cli: simulate
  argv: [scenario_tuner_kind_missing.yaml]
  expect: [scenario_tuner_kind_missing.yaml, tuner.kind, is missing]
- case: scenario-plant-nmp
  cli: simulate
  argv: [scenario_plant_nmp.yaml]
  expect: [scenario_plant_nmp.yaml, plants.default.num, non-minimum-phase, Assumption 1]
- case: scenario-plant-reldeg2
  cli: simulate
  argv: [scenario_plant_reldeg2.yaml]
  expect: [scenario_plant_reldeg2.yaml, plants.default.num, relative degree 2, relative degree 1]
- case: scenario-plant-reldeg0
  cli: simulate
  argv: [scenario_plant_reldeg0.yaml]
  expect: [scenario_plant_reldeg0.yaml, plants.default.num, relative degree 0, relative degree 1]
- case: scenario-plant-nonmonic
  cli: simulate
  argv: [scenario_plant_nonmonic.yaml]
  expect: [scenario_plant_nonmonic.yaml, plants.default.den, not monic, first coefficient is 1]
- case: scenario-plant-kp-zero
  cli: simulate
  argv: [scenario_plant_kp_zero.yaml]
  expect: [scenario_plant_kp_zero.yaml, plants.default.num, k_p = 0]
- case: scenario-leader-unstable
  cli: simulate
  argv: [scenario_leader_unstable.yaml]
  expect: [scenario_leader_unstable.yaml, leader.den, not stable, negative real part]
- case: scenario-leader-nonmonic
  cli: simulate
  argv: [scenario_leader_nonmonic.yaml]
  expect: [scenario_leader_nonmonic.yaml, leader.den, not monic]
- case: scenario-dt-zero
  cli: simulate
  argv: [scenario_dt_zero.yaml]
  expect: [scenario_dt_zero.yaml, timing.dt, is 0, '> 0 and <= 0.1']
- case: scenario-dt-negative
  cli: simulate
  argv: [scenario_dt_negative.yaml]
  expect: [scenario_dt_negative.yaml, timing.dt, is -0.001, '> 0']
- case: scenario-dt-huge
  cli: simulate
  argv: [scenario_dt_huge.yaml]
  expect: [scenario_dt_huge.yaml, timing.dt, is 5, <= 0.1]
- case: scenario-delta-not-multiple
  cli: simulate
  argv: [scenario_delta_not_multiple.yaml]
  expect: [scenario_delta_not_multiple.yaml, timing.delta, not a multiple of dt, k * dt]
- case: scenario-duration-zero
  cli: simulate
  argv: [scenario_duration_zero.yaml]
  expect: [scenario_duration_zero.yaml, timing.duration, is 0, '> 0']
- case: scenario-duration-negative
  cli: simulate
  argv: [scenario_duration_negative.yaml]
  expect: [scenario_duration_negative.yaml, timing.duration, is -1, '> 0']
- case: scenario-too-many-steps
  cli: simulate
  argv: [scenario_too_many_steps.yaml]
  expect: [scenario_too_many_steps.yaml, timing.duration, integration steps, at most 1e+08]
- case: scenario-timing-missing
  cli: simulate
  argv: [scenario_timing_missing.yaml]
  expect: [scenario_timing_missing.yaml, timing, is missing]
- case: scenario-graph-missing
  cli: simulate
  argv: [scenario_graph_missing.yaml]
  expect: [scenario_graph_missing.yaml, graph, '''nowhere.yaml'', which does not exist', --graph FILE]
- case: scenario-agent-not-in-graph
  cli: simulate
  argv: [scenario_agent_not_in_graph.yaml]
  expect: [scenario_agent_not_in_graph.yaml, plants.agents.5, star_3.yaml does not have, agent ids 1..3]
- case: scenario-graph-agent-without-plant
  cli: simulate
  argv: [scenario_graph_agent_without_plant.yaml]
  expect: [scenario_graph_agent_without_plant.yaml, plants.default, agent(s) 3, star_3.yaml, plants.agents entry]
- case: scenario-reference-kind
  cli: simulate
  argv: [scenario_reference_kind.yaml]
  expect: [scenario_reference_kind.yaml, reference.kind, '''ramp''', step | square | sine | sines]
- case: scenario-filter-unstable
  cli: simulate
  argv: [scenario_filter_unstable.yaml]
  expect: [scenario_filter_unstable.yaml, 'filter.poles[0]', unstable, negative real poles]
- case: scenario-theta-length
  cli: simulate
  argv: [scenario_theta_length.yaml]
  expect: [scenario_theta_length.yaml, initial.theta, has 3 entries, 4 = 2n]
- case: scenario-bias-text
  cli: simulate
  argv: [scenario_bias_text.yaml]
  expect: [scenario_bias_text.yaml, adaptation.bias, '''maybe''', true | false]
- case: scenario-network-norm
  cli: launch
  argv: [scenario_network_norm.yaml, --out, '{tmp}/runs']
  expect: [scenario_network_norm.yaml, adaptation.normalisation, is network, agent]
- case: launch-scenario-typo-gamam
  cli: launch
  argv: [scenario_typo_gamam.yaml, --out, '{tmp}/runs']
  expect: [scenario_typo_gamam.yaml, tuner.gamam, not a known key]
- case: launch-scenario-dt-huge
  cli: launch
  argv: [scenario_dt_huge.yaml, --out, '{tmp}/runs']
  expect: [scenario_dt_huge.yaml, timing.dt, <= 0.1]
- case: simulate-scenario-missing
  cli: simulate
  argv: [nowhere_scenario.yaml]
  expect: [nowhere_scenario.yaml, scenario file does not exist]
- case: simulate-no-arguments
  cli: simulate
  argv: []
  expect: [arguments, 'required: scenario', see --help]
- case: simulate-unknown-option
  cli: simulate
  argv: [scenario_ok.yaml, --fast]
  expect: [arguments, 'unrecognized arguments: --fast']
- case: simulate-duration-negative
  cli: simulate
  argv: [scenario_ok.yaml, --duration, '-1']
  expect: [--duration, is -1, '> 0']
- case: simulate-duration-nan
  cli: simulate
  argv: [scenario_ok.yaml, --duration, nan]
  expect: [--duration, is nan, finite]
- case: simulate-duration-text
  cli: simulate
  argv: [scenario_ok.yaml, --duration, long]
  expect: [--duration, is 'long', a number]
- case: simulate-duration-not-rounds
  cli: simulate
  argv: [scenario_ok.yaml, --duration, '0.0123']
  expect: [--duration, whole number of rounds]
- case: launch-mode
  cli: launch
  argv: [scenario_ok.yaml, --mode, fast, --out, '{tmp}/runs']
  expect: [--mode, 'invalid choice: ''fast''']
- case: launch-group-negative
  cli: launch
  argv: [scenario_ok.yaml, --group, '-1', --out, '{tmp}/runs']
  expect: [--group, is -1, K in 1..1000]
- case: launch-domain-id-range
  cli: launch
  argv: [scenario_ok.yaml, --domain-id, '999', --out, '{tmp}/runs']
  expect: [--domain-id, 999 is not a valid ROS domain id, 0..232]
- case: launch-window-zero
  cli: launch
  argv: [scenario_ok.yaml, --window, '0', --out, '{tmp}/runs']
  expect: [--window, is 0, an integer in 1..4096]
- case: launch-timeout-zero
  cli: launch
  argv: [scenario_ok.yaml, --timeout, '0', --out, '{tmp}/runs']
  expect: [--timeout, is 0, '> 0']
- case: launch-timeout-nan
  cli: launch
  argv: [scenario_ok.yaml, --timeout, nan, --out, '{tmp}/runs']
  expect: [--timeout, is nan, finite]
- case: launch-duration-zero
  cli: launch
  argv: [scenario_ok.yaml, --duration, '0', --out, '{tmp}/runs']
  expect: [--duration, is 0, '> 0']
- case: launch-only-without-domain
  cli: launch
  argv: [scenario_ok.yaml, --only, leader, --out, '{tmp}/runs']
  expect: [--only, needs --domain-id]
- case: launch-only-bad-selection
  cli: launch
  argv: [scenario_ok.yaml, --only, 'agents:7-9', --domain-id, '77', --out, '{tmp}/runs']
  expect: [--only, '''agents:7-9'' names no agents of 1..3']
- case: launch-out-is-a-file
  cli: launch
  argv: [scenario_ok.yaml, --out, scenario_ok.yaml]
  expect: [--out, scenario_ok.yaml, not a directory]
- case: launch-scenario-missing
  cli: launch
  argv: [nowhere_scenario.yaml, --out, '{tmp}/runs']
  expect: [nowhere_scenario.yaml, does not exist]
- case: make-graph-zero-agents
  cli: make_graph
  argv: [star, '0']
  expect: [M, is 0, '>= 1']
- case: make-graph-topology
  cli: make_graph
  argv: [hexagon, '3']
  expect: [arguments, 'invalid choice: ''hexagon''']
- case: make-graph-seed-text
  cli: make_graph
  argv: [random, '3', --seed, x]
  expect: [--seed, 'invalid int value: ''x''']
- case: make-graph-unwritable
  cli: make_graph
  argv: [star, '3', -o, '{tmp}/no/such/dir/g.yaml']
  expect: [g.yaml, cannot write file]
- case: make-compose-bad-scenario
  cli: make_compose
  argv: [scenario_typo_gamam.yaml, -o, '{tmp}/c/compose.yaml']
  expect: [scenario_typo_gamam.yaml, tuner.gamam, not a known key]
- case: make-compose-domain-id
  cli: make_compose
  argv: [scenario_ok.yaml, --domain-id, '999', -o, '{tmp}/c/compose.yaml']
  expect: [--domain-id, '999']
- case: analyze-not-a-bag-directory
  cli: analyze
  argv: [not_a_bag]
  expect: [not_a_bag]
- case: analyze-not-a-bag-file
  cli: analyze
  argv: [not_a_bag.mcap]
  expect: [not_a_bag.mcap]
- case: analyze-bag-missing
  cli: analyze
  argv: [nowhere_bag]
  expect: [nowhere_bag]
- case: analyze-from-after-to
  cli: analyze
  argv: [not_a_bag, --from, '2', --to, '1']
  expect: [--to, before --from]
- case: replay-not-a-bag
  cli: replay
  argv: [not_a_bag]
  expect: [not_a_bag]
- case: replay-bag-missing
  cli: replay
  argv: [nowhere_bag]
  expect: [nowhere_bag]
- case: paper-table
  cli: paper
  argv: [--table, t9]
  expect: [--table, 'invalid choice: ''t9''']
- case: paper-error-form
  cli: paper
  argv: [--error-form, global]
  expect: [--error-form, 'invalid choice: ''global''']
- case: paper-out-is-a-file
  cli: paper
  argv: [--out, scenario_ok.yaml, --table, t2]
  expect: [--out, scenario_ok.yaml, not a directory]
- case: params-agent-gamma-negative
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_gamma_negative.yaml]
  expect: [params_agent_gamma_negative.yaml, agent_1, tuner.gamma, is -1, '> 0']
- case: params-agent-typo
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_typo.yaml]
  expect: [params_agent_typo.yaml, agent_1, tuner.gamam, not a known parameter]
- case: params-agent-dt-text
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_dt_text.yaml]
  expect: [params_agent_dt_text.yaml, agent_1, timing.dt, must be a number, '''fast''']
- case: params-agent-nan
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_nan.yaml]
  expect: [params_agent_nan.yaml, agent_1, disturbance.input, is nan, finite]
- case: params-agent-missing
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_missing.yaml]
  expect: [params_agent_missing.yaml, agent_1, plant.num, is missing]
- case: params-agent-nmp
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_nmp.yaml]
  expect: [params_agent_nmp.yaml, agent_1, plant.num, non-minimum-phase]
- case: params-agent-wrong-id
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_wrong_id.yaml]
  expect: [params_agent_wrong_id.yaml, agent_1, agent_id, is 2, the node's own id]
- case: params-agent-window-zero
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_window_zero.yaml]
  expect: [params_agent_window_zero.yaml, agent_1, sync.window, is 0, an integer >= 1]
- case: params-agent-weights
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_weights.yaml]
  expect: [params_agent_weights.yaml, agent_1, in_weights, '1.25', summing to 1]
- case: params-agent-malformed
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_malformed.yaml]
  expect: [params_agent_malformed.yaml, not valid YAML, line 7]
- case: params-file-missing
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, nowhere_params.yaml]
  expect: [nowhere_params.yaml, does not exist]
- case: params-not-ros-params
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, graph_ok.yaml]
  expect: [graph_ok.yaml, not a ROS 2 params file, ros__parameters]
- case: params-mixed-array
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_mixed_array.yaml]
  expect: [params_agent_mixed_array.yaml, rejected by ROS, same type]
- case: agent-ids-text
  cli: agent
  argv: [--agents, x, --ros-args, --params-file, params_agent_ok.yaml]
  expect: [--agents, '''x''', 'ids like 3, 1-4']
- case: agent-ids-missing
  cli: agent
  argv: [--ros-args, --params-file, params_agent_ok.yaml]
  expect: [arguments, --agents]
- case: agent-no-section
  cli: agent
  argv: [--agents, '2', --ros-args, --params-file, params_agent_ok.yaml]
  expect: [params_agent_ok.yaml, agent_2, is missing]
- case: params-leader-unstable
  cli: leader
  argv: [--ros-args, --params-file, params_leader_unstable.yaml]
  expect: [params_leader_unstable.yaml, leader.den, not stable]
- case: params-leader-mode
  cli: leader
  argv: [--ros-args, --params-file, params_leader_mode.yaml]
  expect: [params_leader_mode.yaml, mode, '''turbo''', sync | realtime]
- case: params-leader-typo
  cli: leader
  argv: [--ros-args, --params-file, params_leader_typo.yaml]
  expect: [params_leader_typo.yaml, timing.dtt, not a known parameter]
- case: params-recorder-missing
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_missing.yaml]
  expect: [params_recorder_missing.yaml, bag.path, is missing]
- case: params-recorder-mode
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_mode.yaml]
  expect: [params_recorder_mode.yaml, mode, '''live''', sync | realtime]
- case: params-agent-scalar-for-list
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_scalar_list.yaml]
  expect: [params_agent_scalar_list.yaml, agent_1, plant.x0, must be a list, float 0.5]
- case: params-agent-dt-above-max
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_dt_above_max.yaml]
  expect: [params_agent_dt_above_max.yaml, agent_1, timing.dt, is 0.5, '<= 0.1']
- case: params-leader-dt-above-delta
  cli: leader
  argv: [--ros-args, --params-file, params_leader_dt_above_delta.yaml]
  expect: [params_leader_dt_above_delta.yaml, timing.delta, not a multiple of dt = 0.01 s, k * dt for an integer k >= 1]
- case: params-leader-delta-not-multiple
  cli: leader
  argv: [--ros-args, --params-file, params_leader_delta_not_multiple.yaml]
  expect: [params_leader_delta_not_multiple.yaml, timing.delta, is 0.0025 s, not a multiple of dt = 0.002 s]
- case: params-leader-ready-nodes-text
  cli: leader
  argv: [--ros-args, --params-file, params_leader_ready_text.yaml]
  expect: [params_leader_ready_text.yaml, ready_nodes, must be a list, '''agent_1''']
- case: params-leader-sines-lengths
  cli: leader
  argv: [--ros-args, --params-file, params_leader_sines_lengths.yaml]
  expect: [params_leader_sines_lengths.yaml, reference.frequencies_hz, has 1 entries, reference.amplitudes has 3, one frequency and one phase per amplitude]
- case: params-recorder-topics-text
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_topics_text.yaml]
  expect: [params_recorder_topics_text.yaml, topics, must be a list, '''/leader/r''']
- case: params-recorder-topics-empty
  cli: recorder
  argv: [--ros-args, --params-file, params_recorder_topics_empty.yaml]
  expect: [params_recorder_topics_empty.yaml, topics, an empty list or null, leave it out]
- case: params-agent-neighbours-empty
  cli: agent
  argv: [--agents, '1', --ros-args, --params-file, params_agent_neighbours_empty.yaml]
  expect: [params_agent_neighbours_empty.yaml, in_neighbours, an empty list or null]
