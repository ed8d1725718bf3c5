# The paper's grid (Yin et al. 2018, Table 3 and Figs. 11-14) at its own 2 mm spacing with two
# round-off members a column (the storage order seeded), a = 0.5, 1, 1.5, 3: the check that the density
# orders judged at 3.125 mm with four members (paper_ensemble.yaml) hold at the paper's spacing.
# The 2 mm grid is split by aspect ratio into paper_pair_2mm_low, _a7 and _a9 so that each part
# finishes in one sitting on a 2-core machine (the whole grid takes 10 core-hours); every density
# order is judged within one a, so no verdict needs two parts. Two members give each mean a
# standard error from one difference, itself uncertain (one degree of freedom), so the report's
# rule (a difference beyond twice the combined standard error) decides more readily here than
# with four: read these verdicts as a check of the 3.125 mm ones, not in their place.
# Cost: about 1.3 core-hours (2 x 2,427 s of one core on the 2 mm grid of docs/performance.md), some 40 minutes on two cores.
name: paper_pair_2mm_low
description: "Yin et al. (2018) grid, a in {0.5, 1, 1.5, 3} x e0 in {0.75, 0.85, 0.95, 1.05}, dx = 2 mm, two-member round-off ensembles"
scene:
  scene: column
  spacing: 0.002
  material: {model: simsand, set: toyoura}
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [0.5, 1.0, 1.5, 3.0]
  e0: [0.75, 0.85, 0.95, 1.05]
resolution:
  ensemble: 2
threads: 1
mem_mb: 8000
