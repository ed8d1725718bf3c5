# The default study (make study): the paper's full grid at a coarse spacing, 8 particles across
# the base of every column. A quick look: trends, not converged numbers (docs/validation.md).
name: quick
description: "Yin et al. (2018) grid, a x e0, SIMSAND Toyoura sand, 2D plane strain, dx = 12.5 mm"
scene:
  scene: column
  spacing: 0.0125
  material: {model: simsand, set: toyoura}
grid:
  aspect_ratio: [0.5, 1.0, 1.5, 3.0, 7.0, 9.0]
  e0: [0.75, 0.85, 0.95, 1.05]
threads: 1
