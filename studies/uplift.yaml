# The early uplift of the deposit height (Yin et al. 2018, Fig. 14 and conclusion 3): the paper
# lifts its right boundary plate, which drags the sand beside it; this study lifts the gate (the
# template removes it at once by default) over the low columns of Fig. 14 (a-c) at 5 mm, 2D.
# The lift speed is an assumption (the paper does not give it): the template's 1 m/s.
name: uplift
description: "Fig. 14 (a-c): a in {0.5, 1, 1.5} x e0 in {0.75, 0.85, 0.95, 1.05}, gate lifted at 1 m/s, dx = 5 mm"
scene:
  scene: column
  spacing: 0.005
  material: {model: simsand, set: toyoura}
  column: {gate: {mode: lift, speed: 1.0}}
grid:
  aspect_ratio: [0.5, 1.0, 1.5]
  e0: [0.75, 0.85, 0.95, 1.05]
threads: 1
