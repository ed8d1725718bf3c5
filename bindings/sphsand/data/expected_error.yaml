# The error of a single run's final runout and height at its resolution (particles across
# the base, di/dx), signed (value - reference) / reference, from the convergence study of
# sphsand: the column template, e0 = 0.95, default numerics, the paper's fixed base.
# Written by sphsand.paper.accuracy from individual runs of the convergence study's scenes (one thread, 2-core Intel Xeon VM); docs/validation.md shows it as a table.
measure: runout_connected  # the front the runout columns are of (sphsand.probes.RUNOUT_MEASURES)
basis: relative to the finest run or the limit of each measured aspect ratio (the table says which)
columns:
  0.5:
    particles_across: [8.0, 10.0, 20.0, 25.0, 40.0, 50.0]
    reference:
      runout: {value: 0.683, kind: finest run (2 mm)}
      height: {value: 0.4988, kind: finest run (2 mm)}
    runout: [-0.4528, -0.3923, -0.2372, -0.2341, -0.0775, 0.0]
    height: [-0.0011, 0.0005, 0.0003, -0.0391, 0.0001, 0.0]
  1.5:
    particles_across: [8.0, 10.0, 20.0, 25.0, 40.0, 50.0, 80.0]
    reference:
      runout: {value: 2.3997, kind: finest run (1.25 mm)}
      height: {value: 1.1077, kind: limit}
    runout: [-0.2944, -0.2716, -0.0836, -0.1565, -0.0428, 0.1081, 0.0]
    height: [0.0193, 0.0066, -0.0106, -0.0024, -0.0172, -0.0078, -0.0015]
  7.0:
    particles_across: [8.0, 10.0, 20.0]
    reference:
      runout: {value: 8.2753, kind: finest run (5 mm)}
      height: {value: 1.9808, kind: finest run (5 mm)}
    runout: [-0.1194, -0.0217, 0.0]
    height: [-0.0034, 0.0122, 0.0]
