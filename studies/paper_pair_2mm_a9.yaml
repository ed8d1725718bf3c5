# The paper's grid at its own 2 mm with two round-off members a column, a = 9.0: one of the
# three parts (paper_pair_2mm_low, _a7, _a9) of the check that the density orders judged at
# 3.125 mm (paper_ensemble.yaml) hold at the paper's spacing; why the grid is split and how the
# parts join: docs/studies.md, *A grid longer than a sitting*.
# Cost measured: 14,569 s of CPU, 2 h 7 min on two cores (docs/performance.md).
name: paper_pair_2mm_a9
description: "Yin et al. (2018) grid, a in {9} x e0 in {0.75, 0.85, 0.95, 1.05}, dx = 2 mm, two-member round-off ensembles"
scene:
  scene: column
  spacing: 0.002
  material: {model: simsand, set: toyoura}
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [9.0]
  e0: [0.75, 0.85, 0.95, 1.05]
resolution:
  ensemble: 2
threads: 1
mem_mb: 8000
