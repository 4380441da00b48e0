# A copy of scenarios/hexagon.yaml for the tests of issue 19 (one divergence rule, the
# threshold, analyze that always answers), kept here so that they do not move with it.
#
# Six robots in a hexagon (offsets on a circle of radius 1.5 m) following a leader on a
# circle (v0 = 1.5 m/s, ω0 = 0.3 rad/s: radius 5 m, a lap every 2π/0.3 ≈ 20.9 s), over a
# directed ring 1→2→3→4→5→6→1 in which robots 1 and 4 hear the leader; T0 = 0.05 s,
# 150 s (about 7 laps). The scenario of issue 19: a study of one's own, not the paper's.
# Its error ends near 1e-2 m, above the fixed 1e-3 m settling criterion, and its several
# laps are what the formation figure must keep readable (docs/figures.md).
#
# The followers start scattered around the leader's start (0, -5), headings mixed, none in
# its place in the pattern.
name: hexagon
leader:
  pose: [0, -5, 0]
  v: "1.5"
  omega: "0.3"
robots:
  - {id: 1, pose: [-0.8, -6.2, 0.4], offset: [1.5, 0]}
  - {id: 2, pose: [0.6, -3.9, -0.5], offset: [0.75, 1.299038105676658]}
  - {id: 3, pose: [-1.9, -4.6, 1.2], offset: [-0.75, 1.299038105676658]}
  - {id: 4, pose: [1.4, -5.8, -1.0], offset: [-1.5, 0]}
  - {id: 5, pose: [-0.2, -2.9, 2.0], offset: [-0.75, -1.299038105676658]}
  - {id: 6, pose: [2.3, -4.4, 0.8], offset: [0.75, -1.299038105676658]}
graph:
  edges:   # [from, to, weight]: the ring, and the leader heard by robots 1 and 4
    - [1, 2, 1]
    - [2, 3, 1]
    - [3, 4, 1]
    - [4, 5, 1]
    - [5, 6, 1]
    - [6, 1, 1]
    - [0, 1, 1]
    - [0, 4, 1]
controller:
  law: sampled
  kv: 1
  komega: 0.5
  period: 0.05       # T0, seconds
simulation:
  t_final: 150       # seconds
  output_period: 0.05
