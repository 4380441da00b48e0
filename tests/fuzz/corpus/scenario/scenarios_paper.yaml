# The numerical example of Section IV of the paper (Xu, Su, Cai: "Cooperative global
# K-exponential tracking control of multiple mobile robots").
#
# Table I gives the initial poses and the formation offsets p_i0; the text gives the
# leader's velocities, the gains and the sampling period.
#
# The paper's graph (its Fig. 1) is not in the source text. cotrack uses
#   0→1, 1→2, 2→3, 3→4, 4→1, 1→3   (weight 1 each; a→b: b receives from a)
# which is directed, unbalanced (robot 3 hears two robots, robot 2 one), cyclic
# (1→2→3→4→1) and in which only robot 1 hears the leader: the case the paper claims
# beyond balanced, undirected, tree or acyclic graphs of earlier work.
name: paper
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
  edges:   # [from, to, weight]
    - [0, 1, 1]
    - [1, 2, 1]
    - [2, 3, 1]
    - [3, 4, 1]
    - [4, 1, 1]
    - [1, 3, 1]
controller:
  law: sampled       # continuous | sampled | naive-hold
  kv: 1
  komega: 0.5
  period: 0.04       # T0, seconds
simulation:
  t_final: 100       # seconds
  output_period: 0.04
  tolerances: {abs: 1e-12, rel: 1e-12}
