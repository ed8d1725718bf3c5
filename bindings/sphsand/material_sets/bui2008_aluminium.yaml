# A named material set (see toyoura.yaml for the keys).
description: "aluminium bars of the 2D collapse experiments, Drucker-Prager"
source: "Bui, Fukagawa, Sako & Ohno (2008), Int. J. Numer. Anal. Meth. Geomech. 32, as quoted by Yin et al. (2018)"
model: drucker_prager
density: 2650.0
parameters:
  youngs_modulus: 5.84e6
  poisson_ratio: 0.3
  friction_angle: 19.8
  dilatancy_angle: 0.0
  cohesion: 0.0
