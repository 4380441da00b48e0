# Four robots in a line behind the leader (offsets 1, 2, 3 and 4 m along -x, constant in the
# world frame as Remark 1 has them) following a leader on a figure eight: v0 = 1 m/s and
# omega0(t) = 0.3*a*sin(0.3 t), so the heading swings as theta0(t) = -a*cos(0.3 t) + a,
# with a = 2.404825557695773, the first zero of the Bessel function J0: the mean of
# (cos theta0, sin theta0) over a period 2*pi/0.3 = 20.9 s is J0(a)*(...) = 0, so the
# path closes (Assumption 1: a bounded leader) and the turn changes sign every half period
# (a figure eight). omega0 is persistently exciting (Assumption 2).
#
# Graph: the leader heard by robots 1 and 2, a short cascade 1→3, 2→4 and the edge 1→2.
# T0 = 0.05 s, 60 s (about three figure eights).
name: line-figure-eight
leader:
  pose: [0, 0, 0]
  v: "1"
  omega: "0.3*2.404825557695773*sin(0.3*t)"
robots:
  - {id: 1, pose: [-1.4, 0.5, 0.3], offset: [-1, 0]}
  - {id: 2, pose: [-1.7, -0.6, -0.4], offset: [-2, 0]}
  - {id: 3, pose: [-3.3, 0.9, 0.8], offset: [-3, 0]}
  - {id: 4, pose: [-4.6, -0.2, -1.1], offset: [-4, 0]}
graph:
  edges:   # [from, to, weight]
    - [0, 1, 1]
    - [0, 2, 1]
    - [1, 2, 1]
    - [1, 3, 1]
    - [2, 4, 1]
controller:
  law: sampled
  kv: 1
  komega: 0.5
  period: 0.05       # T0, seconds
simulation:
  t_final: 60
  output_period: 0.05
analysis:
  threshold: {relative: 0.01}   # 1 % of the line's length (3 m): 0.03 m
