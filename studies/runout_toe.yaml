# Two changes aimed at the toe's physics, on the primary runout and the connected front: SIMSAND's
# stiffness floor p_min tied to the spacing (the overburden of one particle, rho g dx: 67 / 42 /
# 33 Pa at 5 / 3.125 / 2.5 mm, against the default 100 Pa) and raised tenfold (1 kPa, above the toe's
# overburden at every spacing). a = 1.5, e0 = 0.95, fixed base, cfl 0.8 as
# studies/runout_convergence.yaml (whose ensembles are the default's control), two members per
# rung (member 1 with numerics.order_seed 1). docs/validation.md, *The toe, diagnosed*.
name: runout_toe
description: "a = 1.5, e0 = 0.95: p_min = rho g dx or 1 kPa at 5 / 3.125 / 2.5 mm, two storage orders each, cfl 0.8"
scene:
  scene: column
  spacing: 0.005
  material: {model: simsand, set: toyoura}
  numerics: {cfl: 0.8}
grid:
  aspect_ratio: [1.5]
  e0: [0.95]
variants:
  - {name: dx5_pmin_dx67_m0, spacing: 0.005, set: {material.parameters.min_pressure: 67.0}}
  - {name: dx5_pmin_dx67_m1, spacing: 0.005, numerics: {order_seed: 1}, set: {material.parameters.min_pressure: 67.0}}
  - {name: dx5_pmin1000_m0, spacing: 0.005, set: {material.parameters.min_pressure: 1000.0}}
  - {name: dx5_pmin1000_m1, spacing: 0.005, numerics: {order_seed: 1}, set: {material.parameters.min_pressure: 1000.0}}
  - {name: dx3.125_pmin_dx42_m0, spacing: 0.003125, set: {material.parameters.min_pressure: 42.0}}
  - {name: dx3.125_pmin_dx42_m1, spacing: 0.003125, numerics: {order_seed: 1}, set: {material.parameters.min_pressure: 42.0}}
  - {name: dx3.125_pmin1000_m0, spacing: 0.003125, set: {material.parameters.min_pressure: 1000.0}}
  - {name: dx3.125_pmin1000_m1, spacing: 0.003125, numerics: {order_seed: 1}, set: {material.parameters.min_pressure: 1000.0}}
  - {name: dx2.5_pmin_dx33_m0, spacing: 0.0025, set: {material.parameters.min_pressure: 33.0}}
  - {name: dx2.5_pmin_dx33_m1, spacing: 0.0025, numerics: {order_seed: 1}, set: {material.parameters.min_pressure: 33.0}}
  - {name: dx2.5_pmin1000_m0, spacing: 0.0025, set: {material.parameters.min_pressure: 1000.0}}
  - {name: dx2.5_pmin1000_m1, spacing: 0.0025, numerics: {order_seed: 1}, set: {material.parameters.min_pressure: 1000.0}}
reference_variant: dx2.5_pmin1000_m0
threads: 1
