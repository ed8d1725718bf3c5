# The error of a single run's final runout and height at its resolution (particles across
# the base, di/dx), signed (value - reference) / reference, from the convergence study of
# sphsand: the column template, e0 = 0.95, default numerics, the paper's fixed base.
# Written by sphsand.accuracy from individual runs of the convergence study's scenes (one thread, 2-core Intel Xeon VM); docs/validation.md shows it as a table.
basis: relative to finest run (10 mm) or finest run (2 mm) or finest run (5 mm) of each aspect ratio
aspect_ratio: [0.5, 1.5, 7.0]
particles_across: [8.0, 10.0]
runout:
- [-0.2827, -0.2033]
- [-0.3632, -0.3426]
- [-0.0999, 0.0]
height:
- [-0.0014, 0.0002]
- [0.0273, 0.0145]
- [-0.0154, 0.0]
reference:
  0.5:
    runout: {value: 0.521, kind: finest run (5 mm)}
    height: {value: 0.499, kind: finest run (5 mm)}
  1.5:
    runout: {value: 2.6591, kind: finest run (2 mm)}
    height: {value: 1.0991, kind: finest run (2 mm)}
  7.0:
    runout: {value: 8.096, kind: finest run (10 mm)}
    height: {value: 2.005, kind: finest run (10 mm)}
