# Robots 3 and 4 only hear each other: no spanning tree from the leader (Assumption 3).
name: unreachable
leader: {pose: [0, 0, 0], v: 1, omega: 0}
robots:
  - {id: 1, pose: [0, 0, 0]}
  - {id: 2, pose: [0, 0, 0]}
  - {id: 3, pose: [0, 0, 0]}
  - {id: 4, pose: [0, 0, 0]}
graph:
  edges:
    - [0, 1]
    - [1, 2]
    - [3, 4]
    - [4, 3]
controller: {law: sampled, kv: 1, komega: 0.5, period: 0.04}
simulation: {t_final: 10}
