# The speed-accuracy trade (issue 6): the a = 1.5 and a = 7 columns at e0 = 0.95, over the
# spacing and every numerics lever the engine offers; each variant's final runout and height
# against the finest run, with its wall time (results/convergence/convergence.csv and
# figures/pareto.png). Long: the finest runs take hours (README, Performance).
name: convergence
description: "a = 1.5 and 7, e0 = 0.95: spacing 10 to 1.25 mm, CFL, kernel, h/dx, gradient correction, sorting, neighbour skin, 2D vs 3D"
scene:
  scene: column
  spacing: 0.005
  material: {model: simsand, set: toyoura}
grid:
  aspect_ratio: [1.5, 7.0]
  e0: [0.95]
variants:
  - {name: dx10, spacing: 0.010}
  - {name: dx5, spacing: 0.005}
  - {name: dx4, spacing: 0.004}
  - {name: dx2.5, spacing: 0.0025}
  - {name: dx2, spacing: 0.002}
  - {name: dx1.25, spacing: 0.00125, aspect_ratio: [1.5]}
  - {name: dx5_cfl0.4, description: "twice the default CFL factor 0.2", numerics: {cfl: 0.4}}
  - {name: dx5_cfl0.8, numerics: {cfl: 0.8}}
  # the kernel, support and gradient levers on the a = 1.5 column (the CFL factor, which sets
  # the number of steps, on both)
  - {name: dx5_cubic, description: "cubic B-spline instead of Wendland C2", numerics: {kernel: cubic_spline}, aspect_ratio: [1.5]}
  - {name: dx5_hdx1.3, description: "smaller support: fewer neighbours", numerics: {h_over_dx: 1.3}, aspect_ratio: [1.5]}
  - {name: dx5_hdx2.0, numerics: {h_over_dx: 2.0}, aspect_ratio: [1.5]}
  - {name: dx5_plain, description: "no Bonet-Lok gradient correction", numerics: {gradient_correction: false}, aspect_ratio: [1.5]}
  - {name: dx5_nosort, description: "no re-sorting of particles by cell", numerics: {sort_interval: 0}, aspect_ratio: [1.5]}
  # round-off ensemble: the re-sort interval changes only the storage order of the particles,
  # hence the order of every sum (round-off), not the scheme: the spread of these runs is the
  # reproducibility of a final runout at that spacing
  - {name: dx10_sort10, spacing: 0.010, numerics: {sort_interval: 10}, aspect_ratio: [1.5]}
  - {name: dx10_sort20, spacing: 0.010, numerics: {sort_interval: 20}, aspect_ratio: [1.5]}
  - {name: dx10_sort100, spacing: 0.010, numerics: {sort_interval: 100}, aspect_ratio: [1.5]}
  - {name: dx10_nosort, spacing: 0.010, numerics: {sort_interval: 0}, aspect_ratio: [1.5]}
  - {name: dx5_sort10, numerics: {sort_interval: 10}, aspect_ratio: [1.5]}
  - {name: dx5_sort20, numerics: {sort_interval: 20}, aspect_ratio: [1.5]}
  - {name: dx5_sort100, numerics: {sort_interval: 100}, aspect_ratio: [1.5]}
  - {name: dx2.5_nosort, spacing: 0.0025, numerics: {sort_interval: 0}, aspect_ratio: [1.5]}
  - {name: dx5_skin0, description: "neighbour candidates rebuilt every step (no Verlet skin): the same result, bit for bit", numerics: {neighbour_skin: 0.0}, aspect_ratio: [1.5]}
  - {name: dx10_3d, description: "the paper's 3D slab (5 cm thick, symmetry planes)", spacing: 0.010, dimension: 3, aspect_ratio: [1.5]}
threads: 1
t_max: 8.0
