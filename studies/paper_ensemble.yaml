# The paper's grid (Yin et al. 2018, Table 3 and Figs. 11-14) with its uncertainty: every column run
# four times with the storage order seeded (a round-off ensemble), at 3.125 mm (32 particles across
# di), the coarsest spacing whose runout lies within the ensemble spread and about 2-4 % of the
# converged values of docs/validation.md, "Choosing a resolution"; cfl 0.8 as the ladders measured it.
# The report judges every density order of the paper's claims by the ensembles (holds / reversed /
# not resolved: a difference of two means beyond twice their combined standard error).
# Long: about 9 core-hours (4-5 h on two cores), most of it a = 7 and 9 (a = 9: about 1,000 s of
# CPU a member on the 2-core Intel Xeon VM under load).
name: paper_ensemble
description: "Yin et al. (2018) grid, a in {0.5, 1, 1.5, 3, 7, 9} x e0 in {0.75, 0.85, 0.95, 1.05}, dx = 3.125 mm, four-member round-off ensembles"
scene:
  scene: column
  spacing: 0.003125
  material: {model: simsand, set: toyoura}
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [0.5, 1.0, 1.5, 3.0, 7.0, 9.0]
  e0: [0.75, 0.85, 0.95, 1.05]
resolution:
  ensemble: 4
threads: 1
mem_mb: 4000
