# The speed-accuracy trade on the paper's fixed base: the a = 0.5, 1.5 and 7 columns at
# e0 = 0.95 over the spacing, the artificial viscosity at two spacings, and the causes of the
# remaining difference from Lube et al. (2005), one at a time at 5 mm; each variant's final
# runout and height against the finest run, with its wall time (results/convergence/
# convergence.csv and figures/pareto.png). Long: the finest runs take hours (docs/validation.md).
name: convergence
description: "a = 0.5, 1.5 and 7, e0 = 0.95, fixed base: spacing 10 to 1.25 mm, artificial viscosity, gate, base, CFL, round-off"
scene:
  scene: column
  spacing: 0.005
  material: {model: simsand, set: toyoura}
grid:
  aspect_ratio: [0.5, 1.5, 7.0]
  e0: [0.95]
variants:
  - {name: dx10, spacing: 0.010}
  - {name: dx5, spacing: 0.005}
  # 4 mm is not a whole number of spacings across the a = 0.5 and 1.5 columns (12.5 and 37.5 rows)
  - {name: dx4, spacing: 0.004, aspect_ratio: [7.0]}
  - {name: dx3.125, spacing: 0.003125}
  - {name: dx2.5, spacing: 0.0025}
  - {name: dx2, spacing: 0.002}
  - {name: dx1.25, spacing: 0.00125, aspect_ratio: [1.5]}
  # the artificial viscosity's share at two spacings (alpha = 0.1 is the default: dx5, dx2.5)
  - {name: dx5_alpha0.05, numerics: {viscosity_alpha: 0.05}, aspect_ratio: [1.5, 7.0]}
  - {name: dx5_alpha0.2, numerics: {viscosity_alpha: 0.2}, aspect_ratio: [1.5, 7.0]}
  - {name: dx2.5_alpha0.05, spacing: 0.0025, numerics: {viscosity_alpha: 0.05}, aspect_ratio: [1.5, 7.0]}
  - {name: dx2.5_alpha0.2, spacing: 0.0025, numerics: {viscosity_alpha: 0.2}, aspect_ratio: [1.5, 7.0]}
  - {name: dx2_alpha0.05, spacing: 0.002, numerics: {viscosity_alpha: 0.05}, aspect_ratio: [1.5]}
  # the causes of the difference from Lube, one at a time at 5 mm
  - {name: dx5_gate_lift, description: "the gate lifted at 1 m/s instead of removed at once (Lube et al. lifted theirs; the speed is an assumption)", column: {gate: {mode: lift, speed: 1.0}}, aspect_ratio: [1.5, 7.0]}
  - {name: dx5_coulomb_base, description: "the Coulomb 0.28 floor of sphsand 0.1.0 instead of the fixed base", column: {base: {condition: coulomb}}, aspect_ratio: [1.5, 7.0]}
  - {name: dx5_min_pressure10, description: "SIMSAND's stiffness floor p_min at 10 Pa instead of 100 Pa (the rule at the free surface)", set: {material.parameters.min_pressure: 10.0}, aspect_ratio: [1.5, 7.0]}
  - {name: dx5_min_pressure1000, description: "SIMSAND's stiffness floor p_min at 1 kPa instead of 100 Pa (the rule at the free surface)", set: {material.parameters.min_pressure: 1000.0}, aspect_ratio: [1.5, 7.0]}
  - {name: dx5_min_pressure10_viscosity_floor, description: "p_min at 10 Pa with the viscosity's wave speed floored at 36 m/s (SIMSAND's c at 100 Pa, e = 0.95): the floor's route through the material alone", set: {material.parameters.min_pressure: 10.0, numerics.viscosity_wave_speed_floor: 36.0}, aspect_ratio: [1.5, 7.0]}
  - {name: dx5_viscosity_floor, description: "the viscosity's wave speed floored at 36 m/s at the default p_min of 100 Pa (the control of the variant above)", set: {numerics.viscosity_wave_speed_floor: 36.0}, aspect_ratio: [1.5, 7.0]}
  - {name: dx10_3d, description: "the paper's 3D slab (5 cm thick, symmetry planes)", spacing: 0.010, dimension: 3, aspect_ratio: [1.5]}
  - {name: dx10_3d_side_walls, description: "the 5 cm slab between Coulomb side walls (mu = tan(phi_c/2)) at 10 mm", spacing: 0.010, dimension: 3, column: {side_walls: {condition: coulomb}}, aspect_ratio: [1.5]}
  - {name: dx10_cfl0.8, description: "the 2D column at 10 mm and cfl 0.8 (the control of the two slabs below)", spacing: 0.010, numerics: {cfl: 0.8}, aspect_ratio: [1.5, 7.0]}
  - {name: dx10_3d_cfl0.8, description: "the paper's 3D slab (5 cm thick, symmetry planes) at 10 mm and cfl 0.8", spacing: 0.010, dimension: 3, numerics: {cfl: 0.8}, aspect_ratio: [1.5, 7.0]}
  - {name: dx10_3d_side_walls_cfl0.8, description: "the 5 cm slab between Coulomb side walls (mu = tan(phi_c/2)) at 10 mm and cfl 0.8: a = 7 at a quarter of the default's steps", spacing: 0.010, dimension: 3, column: {side_walls: {condition: coulomb}}, numerics: {cfl: 0.8}, aspect_ratio: [1.5, 7.0]}
  - {name: dx5_3d, description: "the paper's 3D slab (5 cm thick, symmetry planes) at 5 mm", dimension: 3, aspect_ratio: [1.5]}
  - {name: dx5_3d_side_walls, description: "the 5 cm slab between Coulomb side walls (mu = tan(phi_c/2)), as in a quasi-2D experiment", dimension: 3, column: {side_walls: {condition: coulomb}}, aspect_ratio: [1.5]}
  - {name: dx5_cfl0.8, description: "the 2D column at 5 mm and cfl 0.8 (the control of the two slabs below)", numerics: {cfl: 0.8}, aspect_ratio: [1.5]}
  - {name: dx5_3d_cfl0.8, description: "the paper's 3D slab (5 cm thick, symmetry planes) at 5 mm and cfl 0.8", dimension: 3, numerics: {cfl: 0.8}, aspect_ratio: [1.5]}
  - {name: dx5_3d_side_walls_cfl0.8, description: "the 5 cm slab between Coulomb side walls (mu = tan(phi_c/2)) at 5 mm and cfl 0.8", dimension: 3, column: {side_walls: {condition: coulomb}}, numerics: {cfl: 0.8}, aspect_ratio: [1.5]}
  # the number of steps: twice the default CFL factor 0.2
  - {name: dx5_cfl0.4, numerics: {cfl: 0.4}, aspect_ratio: [1.5, 7.0]}
  # round-off ensemble: the re-sort interval changes only the storage order of the particles,
  # hence the order of every sum, not the scheme: the spread is a final runout's reproducibility
  - {name: dx5_sort10, numerics: {sort_interval: 10}, aspect_ratio: [1.5]}
  - {name: dx5_sort20, numerics: {sort_interval: 20}, aspect_ratio: [1.5]}
  - {name: dx5_sort100, numerics: {sort_interval: 100}, aspect_ratio: [1.5]}
  - {name: dx2.5_sort10, spacing: 0.0025, numerics: {sort_interval: 10}, aspect_ratio: [1.5]}
threads: 1
t_max: 8.0
