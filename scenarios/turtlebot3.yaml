# The paper's example (scenarios/paper.yaml) on TurtleBot3 Burger bases (docs/drive.md).
#
# Scaled to what a Burger can do: its wheels (r = 0.033 m, turning at most 6.67 rad/s) give
# 0.22 m/s straight and 2.75 rad/s in place, any (v, omega) with
# |v|/0.22 + |omega|/2.75 <= 1. The leader's reference keeps the paper's form, slower:
# v0 <= 0.107 m/s and omega0 <= 0.5 rad/s (circles of about 0.2 m), which needs a wheel at
# most (2*0.107 + 0.5*0.16)/(2*0.033) = 4.5 rad/s, two thirds of the limit, so the robots
# have speed left to catch up. Offsets and initial poses are the paper's times 0.4: a square
# formation 0.4 m from its centre (neighbours 0.57 m apart), robots starting within 0.5 m of
# the origin, the leader 1 m below it.
#
# The law asks for far more than the wheels give at first (robots up to 1.4 m from their
# places): the run saturates for the first seconds and still converges, later than without
# saturation (docs/drive.md gives the numbers). The paper's initial poses put robots 1 and 3
# close: summary.json's `bodies` reports their close approaches. To see what saturation
# costs, run it with wheels that never saturate:
#   cotrack run scenarios/turtlebot3.yaml
#   cotrack run scenarios/turtlebot3.yaml --set 'drive={wheel_radius: 0.033, axle_length: 0.16, max_wheel_speed: 1e9}'
name: turtlebot3
leader:
  pose: [0, -1, 0]
  v: "0.1 + 0.01/sqrt(t + 2)"
  omega: "0.5 - 0.05/sqrt(t + 2)"
robots:
  - {id: 1, pose: [-0.132, -0.16, -pi/6], offset: [-0.4, 0]}
  - {id: 2, pose: [0.368, 0.08, pi/3], offset: [0, 0.4]}
  - {id: 3, pose: [-0.06, 0.352, 2*pi/3], offset: [0.4, 0]}
  - {id: 4, pose: [-0.472, 0.4, pi/2], offset: [0, -0.4]}
graph:
  edges:   # the paper's graph
    - [0, 1, 1]
    - [1, 2, 1]
    - [2, 3, 1]
    - [3, 4, 1]
    - [4, 1, 1]
    - [1, 3, 1]
controller:
  law: sampled
  kv: 1
  komega: 0.5
  period: 0.1        # T0: a Burger's cmd_vel at 10 Hz
simulation:
  t_final: 150
  output_period: 0.1
drive: turtlebot3-burger   # r = 0.033 m, axle 0.160 m, wheels up to 0.22/0.033 rad/s, clip
safety: {radius: 0.105}    # the Burger's footprint: 138 mm x 178 mm, a disc of 0.105 m
arena: {x: [-1, 1], y: [-1.5, 0.5]}  # a 2 m x 2 m room
