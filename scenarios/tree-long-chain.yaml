# Ten robots on a directed tree with a long chain: the leader is heard by robot 1 only;
# robot 1 feeds a chain of seven (1→2→3→4→5→6→7→8) and a short branch (1→9→10). Robot 8
# is eight hops from the leader, so errors travel far before they settle: the paper's
# Assumption 3 (a spanning tree from the leader) holds with the least redundancy there is.
# The leader turns with a persistently exciting omega0 = 0.4 + 0.2*sin(0.5 t) at 2 m/s.
# Offsets: the chain on a line to the left of the leader, the branch to its right.
# T0 = 0.04 s, 80 s.
name: tree-long-chain
leader:
  pose: [0, 0, 0]
  v: "2"
  omega: "0.4 + 0.2*sin(0.5*t)"
robots:
  - {id: 1, pose: [-0.8, 0.3, 0.2], offset: [-1, 0]}
  - {id: 2, pose: [-1.6, 1.2, -0.3], offset: [-1, 1]}
  - {id: 3, pose: [-1.1, 2.3, 0.5], offset: [-1, 2]}
  - {id: 4, pose: [-0.7, 2.6, -0.6], offset: [-1, 3]}
  - {id: 5, pose: [-1.4, 4.4, 0.1], offset: [-1, 4]}
  - {id: 6, pose: [-0.9, 5.2, 0.9], offset: [-1, 5]}
  - {id: 7, pose: [-1.2, 6.3, -0.2], offset: [-1, 6]}
  - {id: 8, pose: [-1.5, 6.8, 0.4], offset: [-1, 7]}
  - {id: 9, pose: [-1.3, -0.7, -0.5], offset: [-1, -1]}
  - {id: 10, pose: [-0.6, -2.4, 0.7], offset: [-1, -2]}
graph:
  edges:   # [from, to, weight]: a tree rooted at the leader
    - [0, 1, 1]
    - [1, 2, 1]
    - [2, 3, 1]
    - [3, 4, 1]
    - [4, 5, 1]
    - [5, 6, 1]
    - [6, 7, 1]
    - [7, 8, 1]
    - [1, 9, 1]
    - [9, 10, 1]
controller:
  law: sampled
  kv: 1
  komega: 0.5
  period: 0.04       # T0, seconds
simulation:
  t_final: 80
  output_period: 0.04
analysis:
  threshold: {relative: 0.01}   # 1 % of the formation's size (9 m): 0.09 m
