# A named material set: the model, its physical parameters and (optionally) the density.
# Built-in sets live in this folder; a scene may also name a set file of its own
# (material.set: path/to/my_sand.yaml) with the same keys.
description: "Toyoura sand, SIMSAND"
source: "Yin, Jin, Kotronis & Wu (2018), Int. J. Geomech. 18(11), Table 2"
model: simsand
parameters:
  bulk_modulus_ref: 130.0
  poisson_ratio: 0.2
  elastic_exponent: 0.5
  friction_angle_cs: 31.5
  void_ratio_ref: 0.977
  csl_lambda: 0.0596
  csl_xi: 0.365
  dilatancy_constant: 0.7
  hardening_constant: 0.0044
  interlocking_peak: 2.4
  interlocking_pt: 2.9
