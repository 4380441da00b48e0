# A minimal valid scenario, loaded by scenario_file_test.cpp through load_scenario_file.
name: fixture
leader: {pose: [0, 0, 0], v: 1, omega: "0.5*cos(t)"}
robots:
  - {id: 1, pose: [1, 0, 0]}
graph: {edges: [[0, 1]]}
controller: {law: continuous, kv: 1, komega: 1}
simulation: {t_final: 5}
