# An unknown key at depth three (line 9): 'absolute' instead of 'abs'.
name: unknown-key
leader: {pose: [0, 0, 0], v: 1, omega: 0}
robots: [{id: 1, pose: [0, 0, 0]}]
graph: {edges: [[0, 1]]}
controller: {law: sampled, kv: 1, komega: 0.5, period: 0.04}
simulation:
  t_final: 10
  tolerances: {absolute: 1e-9}
