# The runout and height against SIMSAND's sub-step bound (material.parameters.max_substep_strain,
# the largest strain-increment component a sub-step of the stress update takes), with round-off
# members (the storage order seeded, numerics.order_seed = k for member k > 0): whether the default
# bound's error is inside the ensembles' spread. a = 1.5 at 3.125 mm, bounds 1e-4 (the default)
# to 5e-6, four members each; a = 3 at 3.125 mm with the bound 1e-5, two members (the paper grid's
# four at the default are the control, --control below); a = 1.5 at 2 mm, bounds 1e-4 and 1e-5,
# one member; a = 0.5, 1.5 and 3 at 5 mm, bounds 1e-4 to 1e-5, two members. e0 = 0.75 and 1.05,
# cfl 0.8, the fixed base, one thread a run, as the grids.
# docs/validation.md, "The stress update's sub-step bound and the runout":
#   python -m analysis.substep_bound results/substep_bound/collapse.nc --control results/paper_ensemble/collapse.nc
# Long: 2.5 core-hours measured (2.46 h of run wall time, about 1.3 h on two cores).
name: substep_bound
description: "a = 1.5 and 3, e0 = 0.75 and 1.05: SIMSAND's sub-step bound 1e-4 to 5e-6 at 3.125 mm (four members) and 2 mm, cfl 0.8"
scene:
  scene: column
  spacing: 0.003125
  material: {model: simsand, set: toyoura}
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [0.5, 1.5, 3.0]
  e0: [0.75, 1.05]
variants:
  - {name: dx3.125_b1e-4_m0, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx3.125_b1e-4_m1, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx3.125_b1e-4_m2, aspect_ratio: [1.5], numerics: {order_seed: 2}, set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx3.125_b1e-4_m3, aspect_ratio: [1.5], numerics: {order_seed: 3}, set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx3.125_b5e-5_m0, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx3.125_b5e-5_m1, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx3.125_b5e-5_m2, aspect_ratio: [1.5], numerics: {order_seed: 2}, set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx3.125_b5e-5_m3, aspect_ratio: [1.5], numerics: {order_seed: 3}, set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx3.125_b2e-5_m0, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx3.125_b2e-5_m1, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx3.125_b2e-5_m2, aspect_ratio: [1.5], numerics: {order_seed: 2}, set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx3.125_b2e-5_m3, aspect_ratio: [1.5], numerics: {order_seed: 3}, set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx3.125_b1e-5_m0, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx3.125_b1e-5_m1, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx3.125_b1e-5_m2, aspect_ratio: [1.5], numerics: {order_seed: 2}, set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx3.125_b1e-5_m3, aspect_ratio: [1.5], numerics: {order_seed: 3}, set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx3.125_b5e-6_m0, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 5.0e-6}}
  - {name: dx3.125_b5e-6_m1, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 5.0e-6}}
  - {name: dx3.125_b5e-6_m2, aspect_ratio: [1.5], numerics: {order_seed: 2}, set: {material.parameters.max_substep_strain: 5.0e-6}}
  - {name: dx3.125_b5e-6_m3, aspect_ratio: [1.5], numerics: {order_seed: 3}, set: {material.parameters.max_substep_strain: 5.0e-6}}
  - {name: dx3.125_b1e-5_a3_m0, aspect_ratio: [3.0], set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx3.125_b1e-5_a3_m1, aspect_ratio: [3.0], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx2_b1e-4_m0, spacing: 0.002, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx2_b1e-5_m0, spacing: 0.002, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx5_b1e-4_a0.5_m0, spacing: 0.005, aspect_ratio: [0.5], set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx5_b1e-4_a0.5_m1, spacing: 0.005, aspect_ratio: [0.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx5_b5e-5_a0.5_m0, spacing: 0.005, aspect_ratio: [0.5], set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx5_b5e-5_a0.5_m1, spacing: 0.005, aspect_ratio: [0.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx5_b2e-5_a0.5_m0, spacing: 0.005, aspect_ratio: [0.5], set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx5_b2e-5_a0.5_m1, spacing: 0.005, aspect_ratio: [0.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx5_b1e-5_a0.5_m0, spacing: 0.005, aspect_ratio: [0.5], set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx5_b1e-5_a0.5_m1, spacing: 0.005, aspect_ratio: [0.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx5_b1e-4_a1.5_m0, spacing: 0.005, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx5_b1e-4_a1.5_m1, spacing: 0.005, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx5_b5e-5_a1.5_m0, spacing: 0.005, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx5_b5e-5_a1.5_m1, spacing: 0.005, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx5_b2e-5_a1.5_m0, spacing: 0.005, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx5_b2e-5_a1.5_m1, spacing: 0.005, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx5_b1e-5_a1.5_m0, spacing: 0.005, aspect_ratio: [1.5], set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx5_b1e-5_a1.5_m1, spacing: 0.005, aspect_ratio: [1.5], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx5_b1e-4_a3_m0, spacing: 0.005, aspect_ratio: [3.0], set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx5_b1e-4_a3_m1, spacing: 0.005, aspect_ratio: [3.0], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-4}}
  - {name: dx5_b5e-5_a3_m0, spacing: 0.005, aspect_ratio: [3.0], set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx5_b5e-5_a3_m1, spacing: 0.005, aspect_ratio: [3.0], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 5.0e-5}}
  - {name: dx5_b2e-5_a3_m0, spacing: 0.005, aspect_ratio: [3.0], set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx5_b2e-5_a3_m1, spacing: 0.005, aspect_ratio: [3.0], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 2.0e-5}}
  - {name: dx5_b1e-5_a3_m0, spacing: 0.005, aspect_ratio: [3.0], set: {material.parameters.max_substep_strain: 1.0e-5}}
  - {name: dx5_b1e-5_a3_m1, spacing: 0.005, aspect_ratio: [3.0], numerics: {order_seed: 1}, set: {material.parameters.max_substep_strain: 1.0e-5}}
reference_variant: dx3.125_b5e-6_m0
threads: 1
mem_mb: 4000
