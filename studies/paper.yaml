# The paper's grid (Yin et al. 2018, Table 3 and Figs. 11-14) at its 2 mm spacing, 2D plane strain.
name: paper
description: "Yin et al. (2018): a in {0.5, 1, 1.5, 3, 7, 9} x e0 in {0.75, 0.85, 0.95, 1.05}, dx = 2 mm"
scene:
  scene: column
  spacing: 0.002
  material: {model: simsand, set: toyoura}
  # four times the default time-step factor, measured at 2 mm: the runout moves by less than the
  # spread of the storage order (a = 1.5: -2.4 % on the mean of two orders that lie 14 % apart;
  # a = 7: +1.9 %; heights within 0.7 %) and the steps quarter. Coarser runs keep cfl 0.2
  # (docs/validation.md, The time step)
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [0.5, 1.0, 1.5, 3.0, 7.0, 9.0]
  e0: [0.75, 0.85, 0.95, 1.05]
threads: 1  # two 1-thread jobs on two cores: 1.21-1.24x the grid throughput of one 2-thread job (docs/performance.md)
mem_mb: 8000
