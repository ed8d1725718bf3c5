name: tiny
scene:
  scene: column
  spacing: 0.0125
  material: {model: simsand, set: toyoura}
  run: {t_end: 0.3, output_interval: 0.02, geostatic: {max_time: 0.2}}
grid:
  aspect_ratio: [0.5, 1.0]
  e0: [0.75, 1.05]
threads: 1
t_max: 4.0
t_samples: 41
