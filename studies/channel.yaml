# The rectangular channel of Bui et al. (2008) as simulated by Yin et al. (2018), Figs. 2-6:
# 20 cm x 10 cm of SIMSAND Toyoura sand, right wall moving away at 1 m/s, four e0.
name: channel
description: "Yin et al. (2018) channel: 0.2 x 0.1 m, right wall at 1 m/s, e0 = 0.75-1.05"
scene:
  scene: channel
  spacing: 0.005
  material: {model: simsand, set: toyoura}
  channel: {length: 0.2, wall_speed: 1.0}
  output: {snapshots: [0.0, 0.05, 0.1, 0.3, 0.6]}
grid:
  aspect_ratio: [0.5]
  e0: [0.75, 0.85, 0.95, 1.05]
threads: 1
