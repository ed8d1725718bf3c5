# The paper's grid (Yin et al. 2018, Table 3 and Figs. 11-14) at its own 2 mm spacing with two
# round-off members a column (the storage order seeded): the check that the density orders judged
# at 3.125 mm with four members (paper_ensemble.yaml) hold at the paper's spacing. Two members give
# each mean a standard error from one difference, itself uncertain (one degree of freedom), so the
# report's rule (a difference beyond twice the combined standard error) decides more readily
# here than with four: read these verdicts as a check of the 3.125 mm ones, not in their place.
# Long: twice the single 2 mm grid, which took 5.0 core-hours on a 2-core AMD EPYC VM
# (docs/performance.md); `sphsand status` estimates about 17 for the two members, so some 10-17
# core-hours, 5-9 h on two cores, most of it a = 7 and 9.
name: paper_pair_2mm
description: "Yin et al. (2018) grid, a in {0.5, 1, 1.5, 3, 7, 9} x e0 in {0.75, 0.85, 0.95, 1.05}, dx = 2 mm, two-member round-off ensembles"
scene:
  scene: column
  spacing: 0.002
  material: {model: simsand, set: toyoura}
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [0.5, 1.0, 1.5, 3.0, 7.0, 9.0]
  e0: [0.75, 0.85, 0.95, 1.05]
resolution:
  ensemble: 2
threads: 1
mem_mb: 8000
