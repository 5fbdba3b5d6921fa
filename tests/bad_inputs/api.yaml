# The Python API is an edge like the command line (issue 24, classes 4 and 5): each snippet
# must raise netmrac.ConfigError whose message is one line with "(allowed: ...)" and the
# expected phrases -- never an AttributeError, IndexError, RecursionError, a PyYAML error or a
# quietly wrong result. Names in the snippets: nm (netmrac), np (numpy), s (paper_m1 over
# 0.5 s), traj (nm.simulate(s)), tmp (a fresh folder), victim (a file outside it).
# `note` names the class (docs/reliability.md, "Trust at every edge").
- case: simulate-none
  code: nm.simulate(None)
  expect: ["simulate: scenario: is None", a Scenario]
  note: api-types
- case: simulate-a-name
  code: nm.simulate("paper_m1")
  expect: [is 'paper_m1', "load it first: load_scenario('paper_m1')"]
  note: api-types
- case: simulate-a-dict
  code: 'nm.simulate({"name": "x"})'
  expect: [a dict, a Scenario]
  note: api-types
- case: batch-with-a-name
  code: nm.simulate_batch([s, "x"])
  expect: ["simulate_batch: scenarios[1]: is 'x'"]
  note: api-types
- case: batch-not-a-list
  code: nm.simulate_batch(s)
  expect: ["simulate_batch: scenarios:", a list of Scenario]
  note: api-types
- case: batch-errors-word
  code: nm.simulate_batch([s], errors="ignore")
  expect: ["simulate_batch: errors: is 'ignore'", "'raise' | 'return'"]
  note: api-types
- case: batch-summarise-not-callable
  code: nm.simulate_batch([s], summarise="norms")
  expect: ["summarise: is 'norms', not callable"]
  note: api-types
- case: load-scenario-none
  code: nm.load_scenario(None)
  expect: ["scenario path: is None", shipped_scenarios()]
  note: api-types
- case: load-scenario-dot-path
  code: nm.load_scenario("./default")
  expect: [default, scenario file does not exist]
  note: paths-not-names
- case: load-graph-number
  code: nm.load_graph(5)
  expect: ["graph path: is 5"]
  note: api-types
- case: load-run-none
  code: nm.load_run(None)
  expect: [is not the path of a bag]
  note: api-types
- case: with-complex
  code: 's.with_(tuner={"gamma": 1j})'
  expect: ["Scenario.with_: tuner.gamma: is 1j, a complex"]
  note: api-values
- case: with-callable
  code: 's.with_(tuner={"gamma": print})'
  expect: ["tuner.gamma:", builtin_function_or_method]
  note: api-values
- case: with-set
  code: 's.with_(filter={"poles": {-1.0}})'
  expect: ["filter.poles:", a set]
  note: api-values
- case: with-bytes-name
  code: 's.with_(name=b"x")'
  expect: ["name:", a bytes]
  note: api-values
- case: with-recursive-dict
  code: |
    d = {}
    d["a"] = d
    s.with_(tuner=d)
  expect: [nests deeper than 64 levels]
  note: api-values
- case: with-5000-deep-dict
  code: |
    deep = cur = {}
    for _ in range(5000):
        cur["a"] = {}
        cur = cur["a"]
    s.with_(reference=deep)
  expect: [nests deeper than 64 levels]
  note: api-values
- case: with-tuple-key
  code: 's.with_(plants={"agents": {(1, 2): {}}})'
  expect: ["plants.agents:", "has the key (1, 2)"]
  note: api-values
- case: with-decimal-is-a-number
  code: |
    from decimal import Decimal
    s.with_(tuner={"gamma": Decimal("-1")})
  expect: [tuner.gamma]
  note: api-values
- case: with-name-nul
  code: 's.with_(name="a\0b")'
  expect: ["name:", control character U+0000, one line of printable text]
  note: user-text
- case: with-name-newline
  code: 's.with_(name="a\ninclude: x")'
  expect: ["name:", line break]
  note: user-text
- case: with-name-bidi
  code: 's.with_(name="run\u202eexe")'
  expect: ["name:", U+202E]
  note: user-text
- case: with-unknown-section
  code: 's.with_(tunner={"gamma": 1.0})'
  expect: ["tunner: is not a scenario section"]
  note: api-values
- case: graph-name-newline
  code: 'nm.Graph(name="g\nagents: 9", m=1, weights={1: {"leader": 1.0}})'
  expect: ["name:", line break]
  note: user-text
- case: graph-weights-are-read-only
  code: |
    g = nm.star_graph(3)
    try:
        g.weights[1]["leader"] = 5.0
    except TypeError as exc:
        assert "read-only" in str(exc)
    assert g.weights[1]["leader"] == 0.5
    nm.Graph(name="x", m=3, weights={**g.weights, 1: {**g.weights[1], "leader": 5.0}})
  expect: ["weights.1", sum to]
  note: api-values
- case: window-reversed
  code: traj.window(0.4, 0.1)
  expect: ["Trajectory.window: t1: is 0.1 s, before t0 = 0.4 s"]
  note: window
- case: window-nan
  code: traj.window(float("nan"))
  expect: ["Trajectory.window: t0: is nan", a finite time]
  note: window
- case: window-outside
  code: traj.window(10, 20)
  expect: ["[10, 20] s holds no sample", the run covers 0..0.5 s]
  note: window
- case: window-text
  code: traj.window("1")
  expect: ["t0: is '1'"]
  note: window
- case: norms-of-nan
  code: |
    import dataclasses
    e = traj.e.copy()
    e[7, 0] = np.nan
    dataclasses.replace(traj, e=e).norms()
  expect: ["trajectory: e: holds nan of agent 1 at t = 0.007 s", finite samples]
  note: samples
- case: norms-of-nothing
  code: |
    import dataclasses
    dataclasses.replace(traj, t=traj.t[:0], e=traj.e[:0]).norms()
  expect: [holds no sample]
  note: window
- case: plot-theta-star-shape
  code: traj.plot("gains", theta_star=[1, 2])
  expect: ["Trajectory.plot: theta_star: has shape (2,)", "(m, p) = (1, 4)"]
  note: api-values
- case: plot-theta-star-text
  code: traj.plot("gains", theta_star="theta")
  expect: ["theta_star: is 'theta'"]
  note: api-values
- case: plot-empty
  code: |
    import dataclasses
    dataclasses.replace(traj, t=traj.t[:0]).plot()
  expect: ["Trajectory.plot: the trajectory holds no sample"]
  note: window
- case: save-plots-prefix-leaves-the-folder
  code: traj.save_plots(tmp, prefix="../x")
  expect: ["prefix:", "holds a path separator '/'"]
  note: links
- case: save-plots-prefix-nul
  code: traj.save_plots(tmp, prefix="a\0")
  expect: ["prefix:", NUL]
  note: links
- case: save-graph-onto-a-link
  code: |
    (tmp / "g.yaml").symlink_to(victim)
    nm.save_graph(nm.star_graph(3), tmp / "g.yaml")
  expect: ["save_graph path:", is a symbolic link]
  note: links
- case: save-graph-not-a-graph
  code: nm.save_graph("star_3", tmp / "g.yaml")
  expect: ["save_graph: graph: is 'star_3'"]
  note: api-types
- case: plot-unknown-figure
  code: traj.plot("output")
  expect: ["plot: which: names the unknown figure 'output'", outputs, errors]
  note: api-values
- case: plot-which-number
  code: traj.plot(5)
  expect: ["names the unknown figure 5"]
  note: api-values
