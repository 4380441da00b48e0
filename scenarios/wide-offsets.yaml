# Offsets large against the leader's turning radius: the leader circles at v0 = 1 m/s,
# omega0 = 0.5 rad/s (radius 2 m, a lap every 12.6 s), and three robots hold offsets of
# 6 to 8 m, three to four times that radius. The offsets are constant in the world frame
# (Remark 1), so the formation translates along the circle without turning: every robot
# drives a 2 m circle of its own, centred 6-8 m from the leader's, and the robots' circles do
# not overlap the leader's. What a study of such a formation must not get wrong: the
# distances between robots stay those of the offsets, not of a rotating body.
# A directed cycle 1→2→3→1 with the leader heard by robot 1. T0 = 0.05 s, 60 s.
name: wide-offsets
leader:
  pose: [0, -2, 0]
  v: "1"
  omega: "0.5"
robots:
  - {id: 1, pose: [5.2, -1.4, 0.6], offset: [6, 0]}
  - {id: 2, pose: [-0.9, 4.8, -0.7], offset: [0, 7]}
  - {id: 3, pose: [-7.6, -2.5, 1.4], offset: [-8, 0]}
graph:
  edges:   # [from, to, weight]
    - [0, 1, 1]
    - [1, 2, 1]
    - [2, 3, 1]
    - [3, 1, 1]
controller:
  law: sampled
  kv: 1
  komega: 0.5
  period: 0.05       # T0, seconds
simulation:
  t_final: 60
  output_period: 0.05
analysis:
  threshold: {relative: 0.001}   # 0.1 % of the formation's size (about 14.2 m)
