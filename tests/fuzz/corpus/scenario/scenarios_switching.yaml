# The paper's example (scenarios/paper.yaml) on a switching graph: the leader's link to
# robot 1, the only robot that hears the leader, drops out for the first second of every
# period of `repeat` seconds.
#
#   mode 0, from 0 s:  1→2, 2→3, 3→4, 4→1, 1→3   the paper's graph without 0→1:
#                      no spanning tree from the leader (nobody hears it)
#   mode 1, from 1 s:  0→1, 1→2, 2→3, 3→4, 4→1, 1→3   the paper's graph
#   repeat: P          at P, 2P, ... mode 0 starts again
#
# So the leader is unheard 1 s out of every P s: the time without a spanning tree is
# about t_final/P seconds (cotrack run prints it; summary.json
# network.time_without_spanning_tree_s), a fraction 1/P of the run. The union of the two
# modes is the paper's graph, which has a spanning tree (Assumption 3 for the union).
# During an outage every robot still knows v0(t), ω0(t) exactly and the followers still
# hear each other; what they lose is the pinning to the leader's pose.
#
#   cotrack run scenarios/switching.yaml                          # P = 4 s, 25 % outage
#   cotrack sweep scenarios/switching.yaml --param graph.schedule.repeat=1.1:20:12:log \
#       --runs 1 --seed 1 --out switching.csv                      # docs/robustness.md
name: switching
leader:
  pose: [0, -6.25, 0]
  v: "4 + 1/sqrt(100*t + 200)"
  omega: "0.8 - 1/sqrt(400*t + 800)"
robots:
  - {id: 1, pose: [-0.33, -0.4, -pi/6], offset: [-1, 0]}
  - {id: 2, pose: [0.92, 0.2, pi/3], offset: [0, 1]}
  - {id: 3, pose: [-0.15, 0.88, 2*pi/3], offset: [1, 0]}
  - {id: 4, pose: [-1.18, 1, pi/2], offset: [0, -1]}
graph:
  schedule:
    modes:
      - from: 0     # leader link down: no spanning tree from the leader
        edges: [[1, 2, 1], [2, 3, 1], [3, 4, 1], [4, 1, 1], [1, 3, 1]]
      - from: 1     # the paper's graph
        edges: [[0, 1, 1], [1, 2, 1], [2, 3, 1], [3, 4, 1], [4, 1, 1], [1, 3, 1]]
    repeat: 4       # seconds; swept in docs/robustness.md
controller:
  law: sampled
  kv: 1
  komega: 0.5
  period: 0.04
simulation:
  t_final: 100
  output_period: 0.04
  tolerances: {abs: 1e-12, rel: 1e-12}
