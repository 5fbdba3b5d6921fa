# Numbers that are valid one by one but that no run can integrate (found by a field fuzzer:
# every leaf of a scenario and a graph set to hostile values). Classes (note): coefficients
# (a leading coefficient too small for finite roots), rk4-step (a stable pole that RK4 makes
# grow at timing.dt), signal-level (a level past MAX_SIGNAL, the divergence bound at once),
# sampling (a reference the step cannot resolve). Same rules as manifest_classes.yaml.
- case: scenario-leader-leading-coefficient-tiny
  cli: simulate
  argv:
  - scenario_leader_lead_tiny.yaml
  expect:
  - leader.num[0]
  - too small
  - '|c_k / c_0| <= 1e+06'
  note: coefficients
- case: scenario-plant-leading-coefficient-tiny
  cli: simulate
  argv:
  - scenario_plant_lead_tiny.yaml
  expect:
  - plants.agents.2.num[0]
  - too small
  note: coefficients
- case: scenario-leader-pole-too-fast-for-dt
  cli: simulate
  argv:
  - scenario_leader_stiff.yaml
  expect:
  - timing.dt
  - too coarse for the pole
  - leader.den
  - RK4
  note: rk4-step
- case: scenario-filter-pole-too-fast-for-dt
  cli: simulate
  argv:
  - scenario_filter_stiff.yaml
  expect:
  - timing.dt
  - filter.poles
  - <= 0.000557
  note: rk4-step
- case: scenario-plant-pole-too-fast-for-dt
  cli: simulate
  argv:
  - scenario_plant_stiff.yaml
  expect:
  - timing.dt
  - plants.agents.3.den
  - '-3924'
  note: rk4-step
- case: scenario-disturbance-huge
  cli: simulate
  argv:
  - scenario_disturbance_huge.yaml
  expect:
  - disturbance.input
  - <= 1e+06
  note: signal-level
- case: scenario-plant-disturbance-huge
  cli: simulate
  argv:
  - scenario_plant_disturbance_huge.yaml
  expect:
  - plants.agents.1.output_disturbance
  - '>= -1e+06'
  note: signal-level
- case: scenario-reference-offset-huge
  cli: simulate
  argv:
  - scenario_reference_offset_huge.yaml
  expect:
  - reference.offset
  - <= 1e+06
  note: signal-level
- case: scenario-plant-state-huge
  cli: simulate
  argv:
  - scenario_plant_state_huge.yaml
  expect:
  - initial.plant_state[1]
  - <= 1e+06
  note: signal-level
- case: scenario-theta-huge
  cli: simulate
  argv:
  - scenario_theta_huge.yaml
  expect:
  - initial.theta[1]
  - <= 1e+06
  note: signal-level
- case: scenario-sine-above-nyquist
  cli: simulate
  argv:
  - scenario_sine_above_nyquist.yaml
  expect:
  - reference.frequency_hz
  - Nyquist
  - at most 500 Hz
  note: sampling
- case: scenario-sines-above-nyquist
  cli: simulate
  argv:
  - scenario_sines_above_nyquist.yaml
  expect:
  - reference.components[1].frequency_hz
  - Nyquist
  note: sampling
- case: scenario-square-period-tiny
  cli: simulate
  argv:
  - scenario_square_period_tiny.yaml
  expect:
  - reference.period
  - two steps
  note: sampling
- case: params-agent-disturbance-huge
  cli: agent
  argv:
  - --agents
  - '1'
  - --ros-args
  - --params-file
  - params_agent_disturbance_huge.yaml
  expect:
  - params_agent_disturbance_huge.yaml
  - agent_1
  - disturbance.input
  - <= 1e+06
  note: signal-level
- case: params-agent-filter-pole-too-fast
  cli: agent
  argv:
  - --agents
  - '1'
  - --ros-args
  - --params-file
  - params_agent_filter_stiff.yaml
  expect:
  - params_agent_filter_stiff.yaml
  - agent_1
  - timing.dt
  - filter.poles
  note: rk4-step
- case: params-agent-plant-leading-coefficient-tiny
  cli: agent
  argv:
  - --agents
  - '1'
  - --ros-args
  - --params-file
  - params_agent_plant_lead_tiny.yaml
  expect:
  - params_agent_plant_lead_tiny.yaml
  - agent_1
  - plant.num[0]
  - too small
  note: coefficients
- case: params-leader-pole-too-fast
  cli: leader
  argv:
  - --ros-args
  - --params-file
  - params_leader_stiff.yaml
  expect:
  - params_leader_stiff.yaml
  - timing.dt
  - leader.den
  - too coarse
  note: rk4-step
- case: params-leader-sine-above-nyquist
  cli: leader
  argv:
  - --ros-args
  - --params-file
  - params_leader_sine_above_nyquist.yaml
  expect:
  - params_leader_sine_above_nyquist.yaml
  - reference.frequencies_hz[0]
  - Nyquist
  note: sampling
