# 20 robots on a ring of offsets around the paper's leader, heard along a chain 0→1→…→20 with
# robot 11 pinned too: the fleet of docs/runtime.md's real-time measurement
# (cotrack launch scenarios/chain20.yaml --duration 20 --out DIR).
name: chain20
leader: {pose: [0, -6.25, 0], v: "4 + 1/sqrt(100*t+200)", omega: "0.8 - 1/sqrt(400*t+800)"}
robots:
  - {id: 1, pose: [1.427, -5.786, 0], offset: [0.951, 0.309]}
  - {id: 2, pose: [1.214, -5.368, 0], offset: [0.809, 0.588]}
  - {id: 3, pose: [0.882, -5.036, 0], offset: [0.588, 0.809]}
  - {id: 4, pose: [0.464, -4.823, 0], offset: [0.309, 0.951]}
  - {id: 5, pose: [0.000, -4.750, 0], offset: [0.000, 1.000]}
  - {id: 6, pose: [-0.464, -4.823, 0], offset: [-0.309, 0.951]}
  - {id: 7, pose: [-0.882, -5.036, 0], offset: [-0.588, 0.809]}
  - {id: 8, pose: [-1.214, -5.368, 0], offset: [-0.809, 0.588]}
  - {id: 9, pose: [-1.427, -5.786, 0], offset: [-0.951, 0.309]}
  - {id: 10, pose: [-1.500, -6.250, 0], offset: [-1.000, 0.000]}
  - {id: 11, pose: [-1.427, -6.714, 0], offset: [-0.951, -0.309]}
  - {id: 12, pose: [-1.214, -7.132, 0], offset: [-0.809, -0.588]}
  - {id: 13, pose: [-0.882, -7.464, 0], offset: [-0.588, -0.809]}
  - {id: 14, pose: [-0.464, -7.677, 0], offset: [-0.309, -0.951]}
  - {id: 15, pose: [-0.000, -7.750, 0], offset: [-0.000, -1.000]}
  - {id: 16, pose: [0.464, -7.677, 0], offset: [0.309, -0.951]}
  - {id: 17, pose: [0.882, -7.464, 0], offset: [0.588, -0.809]}
  - {id: 18, pose: [1.214, -7.132, 0], offset: [0.809, -0.588]}
  - {id: 19, pose: [1.427, -6.714, 0], offset: [0.951, -0.309]}
  - {id: 20, pose: [1.500, -6.250, 0], offset: [1.000, -0.000]}
graph: {edges: [[0, 1, 1], [1, 2, 1], [2, 3, 1], [3, 4, 1], [4, 5, 1], [5, 6, 1], [6, 7, 1], [7, 8, 1], [8, 9, 1], [9, 10, 1], [10, 11, 1], [11, 12, 1], [12, 13, 1], [13, 14, 1], [14, 15, 1], [15, 16, 1], [16, 17, 1], [17, 18, 1], [18, 19, 1], [19, 20, 1], [0, 11, 1]]}
controller: {law: sampled, kv: 1.0, komega: 0.5, period: 0.04}
simulation: {t_final: 20, output_period: 0.04}
