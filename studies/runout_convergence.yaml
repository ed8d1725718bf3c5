# The runout's convergence with its round-off uncertainty: a = 0.5, 1.5 and 7 at e0 = 0.95 on
# the fixed base, 10 to 2 mm (every rung a whole number of spacings across the columns: 4 mm is not, for
# a = 0.5 and 1.5, so 3.125 mm stands in its place), four members per rung (the storage order seeded), at the paper
# study's time-step factor. Every runout measure's ensemble mean, spread and ladder limit:
# docs/validation.md, "The runout: which measure converges" (analysis/runout_convergence.py).
# Long: about 7 core-hours (3.5 h on two cores), most of it the a = 7 column at 2 mm.
name: runout_convergence
description: "a = 0.5, 1.5, 7, e0 = 0.95, fixed base: spacing 10 to 2 mm, four-member round-off ensembles, cfl 0.8"
scene:
  scene: column
  spacing: 0.005
  material: {model: simsand, set: toyoura}
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [0.5, 1.5, 7.0]
  e0: [0.95]
resolution:
  ladder: [0.010, 0.005, 0.003125, 0.0025, 0.002]
  ensemble: 4
threads: 1
mem_mb: 4000
