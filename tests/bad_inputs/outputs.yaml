# Output folders someone else prepared (issue 24, class 3; class 2 for generated files):
# case -> CLI -> argv (in cases/; {tmp} = the test's tmp_path) -> the exit code. `make` plants
# links ([link, name]: a symlink to {tmp}/victim.txt; [hardlink, name]: a hard link to it;
# [dir_link, name]: a symlink to {tmp}/victim_dir) at names netmrac writes. Afterwards the
# victims are unchanged, nothing is left outside {tmp}, every `replaced` path is a regular file
# netmrac wrote (the planted link replaced, never followed), and `yaml_keys: [file, [keys]]`
# says the generated YAML file has exactly these top-level keys (user text did not become
# syntax). `note` names the class (docs/reliability.md, "Trust at every edge").
- case: simulate-plot-folder-with-planted-links
  cli: simulate
  argv: [scenario_ok.yaml, --plot, '{tmp}/plots']
  make: [[link, plots/outputs.png], [link, plots/norms.png]]
  exit: 0
  replaced: [plots/outputs.png, plots/norms.png]
  note: links
- case: analyze-plot-folder-with-a-planted-link
  cli: analyze
  argv: [bag_ok_small, --plot, '{tmp}/plots']
  make: [[link, plots/gains.png]]
  exit: 0
  replaced: [plots/gains.png]
  note: links
- case: analyze-overlay-onto-a-planted-link
  cli: netmrac
  argv: [analyze, bag_ok_small, '{tmp}/copy', --plot, '{tmp}/plots']
  make: [[copy_bag, copy], [link, plots/overlay.png], [hardlink, plots/copy_errors.png]]
  exit: 0
  replaced: [plots/overlay.png, plots/copy_errors.png]
  note: links
- case: compose-params-with-planted-links
  cli: make_compose
  argv: [scenario_ok.yaml, -o, '{tmp}/c/compose.yaml']
  make: [[link, c/params/agents.yaml], [link, c/params/fastdds-profile.xml],
         [hardlink, c/params/graph.yaml]]
  exit: 0
  replaced: [c/params/agents.yaml, c/params/fastdds-profile.xml, c/params/graph.yaml]
  yaml_keys: [c/compose.yaml, [name, services, networks]]
  note: links
- case: graph-o-onto-a-hard-link
  cli: make_graph
  argv: [star, '3', -o, '{tmp}/g.yaml']
  make: [[hardlink, g.yaml]]
  exit: 0
  replaced: [g.yaml]
  yaml_keys: [g.yaml, [name, description, agents, weights]]
  note: links
- case: paper-out-with-a-planted-link
  cli: paper
  argv: [--defects, --out, '{tmp}/paper']
  make: [[link, paper/defects.md]]
  exit: 0
  replaced: [paper/defects.md]
  note: links
- case: compose-file-name-with-a-line-break
  cli: make_compose
  argv: [scenario_ok.yaml, -o, "{tmp}/c/x\ninclude: evil.yaml"]
  exit: 0
  yaml_keys: ["c/x\ninclude: evil.yaml", [name, services, networks]]
  note: user-text
- case: compose-network-host-header
  cli: netmrac
  argv: [compose, scenario_ok.yaml, -o, "{tmp}/c/a\u202eb.yaml", --network, host]
  exit: 0
  yaml_keys: ["c/a\u202eb.yaml", [name, services]]
  note: user-text
