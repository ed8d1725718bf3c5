# Scene schema of sphsand (JSON Schema 2020-12, written in YAML). The single place where every
# scene key is typed, ranged and documented; the Python boundary (sphsand.config) and the
# Snakemake workflow (study.schema.yaml beside it refers to it) validate against it.
# Units: SI (m, s, kg, Pa); angles in degrees.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: sphsand scene
type: object
additionalProperties: false
required: [material]
properties:
  name: {type: string, description: "free label of the scene"}
  scene:
    description: "scene template: 'custom' (bodies and walls given here), 'column' or 'channel'"
    enum: [custom, column, channel]
    default: custom
  dimension: {enum: [2, 3], default: 2, description: "2 = plane strain, 3 = 3D"}
  spacing: {unit: "m", type: number, exclusiveMinimum: 0, maximum: 1, description: "initial particle spacing dx (m); a template refuses one that does not divide the sides of its material (the lattice fills whole rows), a custom box is filled to the nearest whole number of rows"}
  gravity:
    unit: "m/s^2"
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 3
    description: "gravity vector (m/s^2); default (0, -9.81) in 2D, (0, 0, -9.81) in 3D"
  domain:
    type: object
    additionalProperties: false
    required: [lower, upper]
    description: "box a material particle must stay in (m); leaving it stops the run"
    properties:
      lower: {unit: "m", $ref: "#/$defs/point", description: "the lowest corner"}
      upper: {unit: "m", $ref: "#/$defs/point", description: "the highest corner"}
  material: {$ref: "#/$defs/material"}
  bodies:
    type: array
    minItems: 1
    items: {$ref: "#/$defs/body"}
    description: "material blocks filled with particles on a lattice of the given spacing"
  walls:
    type: array
    maxItems: 8
    description: "rigid planar walls of dummy particles (at most 8); a template builds its own"
    items: {$ref: "#/$defs/wall"}
    default: []
  column: {$ref: "#/$defs/column"}
  channel: {$ref: "#/$defs/channel"}
  geostatic_stress: {$ref: "#/$defs/geostatic_stress"}
  probe: {$ref: "#/$defs/probe"}
  numerics: {$ref: "#/$defs/numerics"}
  run: {$ref: "#/$defs/run"}
  output: {$ref: "#/$defs/output"}

$defs:
  point:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 3
  positive: {type: number, exclusiveMinimum: 0}

  material:
    type: object
    additionalProperties: false
    required: [model]
    properties:
      model:
        enum: []  # config.scene_schema(): the names of schemas/models/*.yaml
        description: "constitutive model"
      set:
        type: string
        minLength: 1
        description: "named parameter set: a built-in one (toyoura: SIMSAND Toyoura sand of Yin et al. 2018; bui2008_aluminium: the Drucker-Prager aluminium bars of Bui et al. 2008), or the path of a YAML set file of one's own ending in .yaml (keys model, parameters, density, description, source; relative to the working directory); `parameters` override its entries"
      density:
        unit: "kg/m^3"
        type: number
        minimum: 100
        maximum: 20000
        description: "initial density (kg/m^3); for a model with an initial void ratio e0 (simsand) default specific_gravity * 1000 / (1 + e0)"
      specific_gravity: {unit: "-", type: number, minimum: 1.5, maximum: 4.0, default: 2.65, description: "G_s of the grains"}
      parameters: {type: object, default: {}, description: "model parameters (see the model's block)"}
    allOf: []  # config.scene_schema(): each model's parameters checked against its entry

  body:
    type: object
    additionalProperties: false
    oneOf:
      - required: [box]
      - required: [disc]
    properties:
      disc:
        type: object
        additionalProperties: false
        required: [centre, radius]
        description: "2D disc (lattice points within the radius), or a ring with inner_radius"
        properties:
          centre: {unit: "m", $ref: "#/$defs/point", description: "centre of the disc"}
          radius: {unit: "m", type: number, exclusiveMinimum: 0, description: "outer radius (m)"}
          inner_radius: {unit: "m", type: number, minimum: 0, default: 0, description: "points at distance >= inner_radius from the centre (a ring)"}
      box:
        type: object
        description: "an axis-aligned box from lower to upper (m), filled on the lattice"
        additionalProperties: false
        required: [lower, upper]
        properties:
          lower: {unit: "m", $ref: "#/$defs/point", description: "the lowest corner"}
          upper: {unit: "m", $ref: "#/$defs/point", description: "the highest corner"}
      velocity: {unit: "m/s", $ref: "#/$defs/point", description: "initial velocity (m/s)"}
      angular_velocity: {unit: "rad/s", type: number, description: "initial rigid rotation about the box centre (rad/s, 2D)"}

  wall:
    type: object
    additionalProperties: false
    required: [name, normal, span]
    properties:
      name: {type: string, minLength: 1, description: "the wall's name (records and messages)"}
      normal: {unit: "-", $ref: "#/$defs/point", description: "unit normal pointing into the material"}
      span:
        unit: "m"
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/$defs/point"}
        description: "two opposite corners of the wall on its plane (m)"
      condition: {enum: [no_slip, free_slip, coulomb], default: coulomb, description: "no_slip: a fixed boundary of the material (mirrored velocity, the material's shear); free_slip: a symmetry plane; coulomb: a rigid plate with Coulomb friction `friction` (docs/method.md, Walls)"}
      friction: {unit: "-", type: number, minimum: 0, maximum: 10, default: 0.28, description: "Coulomb friction coefficient mu of a coulomb wall"}
      velocity: {unit: "m/s", $ref: "#/$defs/point", description: "prescribed velocity (m/s), default zero"}
      motion_start: {unit: "s", type: number, minimum: 0, default: 0, description: "time the motion starts (s, after release)"}
      motion_end: {unit: "s", type: [number, "null"], minimum: 0, default: null, description: "time the prescribed motion stops (s); null: never"}
      removal_time: {unit: "s", type: [number, "null"], minimum: 0, default: null, description: "time the wall is removed (s, after release)"}
      layers: {unit: "count", type: integer, minimum: 1, maximum: 8, default: 3, description: "layers of dummy particles behind the wall (3 cover the support 2h at h/dx = 1.5)"}
      role: {enum: [fixed, gate], default: fixed, description: "a label of what the wall is for, carried into the record; it changes nothing: a wall's behaviour comes from velocity, motion_start, motion_end and removal_time (times count from the release, so every wall stands during the geostatic stage)"}

  geostatic_stress:
    type: object
    additionalProperties: false
    description: "custom scenes: start from the geostatic state, vertical stress -rho g (surface - z) and K0 times it in every horizontal direction (a column or channel template sets its own); pair it with run.geostatic to let it settle"
    properties:
      surface: {unit: "m", type: number, description: "height z of the free surface the depth is measured from (m); default: the top of the bodies (the highest particle + spacing/2)"}
      k0: {unit: "-", type: number, minimum: 0, maximum: 5, description: "lateral earth pressure coefficient K0 (-); default Jaky's 1 - sin(phi_c) for a frictional model, nu / (1 - nu) for a linear elastic one"}

  probe:
    type: object
    additionalProperties: false
    required: [reference_length]
    description: "custom scenes: record the flow front d and the deposit height h as for a column, with runout (d - L)/L and height h/L (docs/outputs.md); a template sets its own"
    properties:
      origin: {unit: "m", $ref: "#/$defs/point", description: "where the front is measured from along the flow axis and the height from, upwards (m); default: the bodies' rear end along the flow axis and their bottom"}
      flow_axis: {enum: [x, -x, y, -y], default: x, description: "the direction the material runs out in (y: 3D only)"}
      reference_length: {unit: "m", type: number, exclusiveMinimum: 0, description: "L, the initial length of the material along the flow axis (m); the runout is (d - L)/L and the height h/L"}
      initial_height: {unit: "m", type: number, exclusiveMinimum: 0, description: "the material's initial height above the origin, for the record's time scale tc = sqrt(height / g) (m); default: the top of the bodies above the origin"}

  column:
    type: object
    additionalProperties: false
    required: [aspect_ratio]
    description: "granular column against a back wall, held by a gate (Yin et al. 2018, Figs. 7-14)"
    properties:
      aspect_ratio: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 20, description: "a = hi / di"}
      base_length: {unit: "m", type: number, exclusiveMinimum: 0, maximum: 10, default: 0.1, description: "di (m)"}
      slab_thickness: {unit: "m", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05, description: "3D slab thickness (m)"}
      runout_room: {unit: "di", type: number, exclusiveMinimum: 0, maximum: 100, description: "length of base ahead of the gate in units of di; default from the Lube law"}
      base: {$ref: "#/$defs/base"}
      wall_friction: {unit: "-", type: number, minimum: 0, maximum: 10, description: "Coulomb mu of the back wall and the gate (-); default tan(phi_c/2)"}
      gate: {$ref: "#/$defs/gate"}
      side_walls: {$ref: "#/$defs/side_walls"}

  channel:
    type: object
    additionalProperties: false
    description: "rectangular channel of Bui et al. (2008): the right wall moves away"
    properties:
      length: {unit: "m", type: number, exclusiveMinimum: 0, maximum: 10, default: 0.2, description: "length of the block (m)"}
      height: {unit: "m", type: number, exclusiveMinimum: 0, maximum: 10, default: 0.1, description: "height of the block (m); a study's grid sets it to a x length"}
      wall_speed: {unit: "m/s", type: number, exclusiveMinimum: 0, maximum: 100, default: 1.0, description: "speed of the moving wall away from the block"}
      runout_room: {unit: "length", type: number, exclusiveMinimum: 0, maximum: 100, default: 2.5, description: "base length ahead of the moving wall in units of length"}
      wall_friction: {unit: "-", type: number, minimum: 0, maximum: 10, description: "Coulomb mu of the fixed and the moving wall (-); default tan(phi_c/2)"}
      base: {$ref: "#/$defs/base"}

  base:
    type: object
    additionalProperties: false
    default: {}
    description: "the floor of a column or channel. Default: the paper's fixed base (Yin et al. 2018: 'the bottom surface was set as a fixed boundary'), sand that does not slip on it and whose shear traction is what the adjacent sand carries; 'coulomb' makes it a rigid plate with Coulomb friction"
    properties:
      condition:
        enum: [no_slip, coulomb, free_slip]
        default: no_slip
        description: "no_slip: the fixed base (dummies mirror the velocity and carry the sand's stress, shear included); coulomb: a plate with Coulomb friction `friction`; free_slip: frictionless"
      friction: {unit: "-", type: number, minimum: 0, maximum: 10, description: "Coulomb mu of the base (-), with condition 'coulomb' only; default tan(phi_c/2)"}

  side_walls:
    type: object
    additionalProperties: false
    default: {}
    description: "3D only (dimension: 3): the two planes y = 0 and y = slab_thickness that bound the slab. Default: the paper's symmetry planes (frictionless); 'coulomb' makes them the side walls of a quasi-2D experiment (Lube et al. 2005 ran their columns in a channel) with Coulomb friction"
    properties:
      condition:
        enum: [free_slip, coulomb, no_slip]
        default: free_slip
        description: "free_slip: symmetry planes; coulomb: plates with Coulomb friction `friction`; no_slip: the sand sticks"
      friction: {unit: "-", type: number, minimum: 0, maximum: 10, description: "Coulomb mu of the side walls (-), with condition 'coulomb' only; default tan(phi_c/2), as the plates"}

  gate:
    type: object
    description: "how the column's gate opens at the release"
    additionalProperties: false
    default: {}
    properties:
      mode: {enum: [remove, lift, slide], default: remove, description: "remove: the gate vanishes at t = 0; lift: it rises at `speed`; slide: it moves away horizontally at `speed`"}
      speed: {unit: "m/s", type: number, exclusiveMinimum: 0, maximum: 100, default: 1.0, description: "lift/slide speed (m/s)"}

  numerics:
    type: object
    description: "the numerical method: kernel, time step, artificial viscosity and stress, gradient correction, neighbour search, threads (docs/method.md)"
    additionalProperties: false
    default: {}
    properties:
      kernel: {enum: [wendland_c2, cubic_spline], default: wendland_c2, description: "smoothing kernel"}
      h_over_dx: {unit: "-", type: number, minimum: 1.0, maximum: 2.5, default: 1.5, description: "smoothing length ratio h/dx"}
      cfl: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.2, description: "time step factor: dt = cfl h / max(c + |v|) (-)"}
      force_factor: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.25, description: "force criterion of the time step: dt <= force_factor sqrt(h / max|a|) (-)"}
      max_dt: {unit: "s", type: [number, "null"], exclusiveMinimum: 0, default: null, description: "upper bound of dt (s)"}
      time_step: {unit: "s", type: [number, "null"], exclusiveMinimum: 0, maximum: 1, default: null, description: "fixed time step (s) instead of the adaptive one (cfl, force_factor, max_dt); checked every step against the acoustic limit h/(c+|v|): the run stops (refused at the start) when it exceeds it"}
      viscosity_alpha: {unit: "-", type: number, minimum: 0, maximum: 10, default: 0.1, description: "Monaghan artificial viscosity, linear term (-)"}
      viscosity_beta: {unit: "-", type: number, minimum: 0, maximum: 10, default: 0.0, description: "Monaghan artificial viscosity, quadratic term (-)"}
      viscosity_wave_speed_floor: {unit: "m/s", type: number, minimum: 0, maximum: 10000, default: 0.0, description: "floor of the wave speed in the artificial viscosity, c_i -> max(c_i, floor) (m/s; 0 = none): a diagnostic that holds the viscosity of the free-surface particles while a model's stiffness floor changes; the time step keeps the model's own wave speed"}
      viscosity_shear_switch: {type: boolean, default: false, description: "Balsara's (1995) switch: the artificial viscosity of a pair scaled by the mean of its two particles' f = |div v| / (|div v| + |curl v| + 1e-4 c/h), from the last step's velocity gradient, so that it acts in compression and fades in shear"}
      artificial_stress: {type: boolean, default: false, description: "the artificial stress of Gray, Monaghan & Swift (2001) against the tensile instability"}
      artificial_stress_epsilon: {unit: "-", type: number, minimum: 0, maximum: 1, default: 0.3, description: "its factor epsilon (-)"}
      artificial_stress_exponent: {unit: "-", type: number, minimum: 1, maximum: 10, default: 4.0, description: "its exponent n on W(r) / W(dx) (-)"}
      gradient_correction: {type: boolean, default: true, description: "Bonet & Lok (1999) corrected velocity gradient (objective under rigid rotation near free surfaces)"}
      correction_floor: {unit: "-", type: number, minimum: 0, maximum: 1, default: 0.2, description: "the Bonet-Lok correction applies where the smallest singular value of the moment matrix M is at least this (M = I with a full support, 0.5 at a flat free surface, 0.25 at a corner); below it the plain gradient (an ill-conditioned correction feeds energy into thin fronts and spray)"}
      damping: {unit: "1/s", type: number, minimum: 0, default: 0.0, description: "viscous damping during the whole run (1/s)"}
      sort_interval: {unit: "steps", type: integer, minimum: 0, maximum: 100000, default: 50, description: "re-sort the material particles by cell every n steps (memory locality; 0 = never). Changes the cost and the summation order (round-off), not the scheme"}
      order_seed: {unit: "-", type: [integer, "null"], minimum: 0, maximum: 4294967295, default: null, description: "a seeded random permutation of the material particles' storage order at the start (null = the lattice order): changes only the order of floating-point sums (round-off), not the scheme or the initial state; the record keeps the lattice order. What a study's `resolution.ensemble` varies between members"}
      neighbour_skin: {unit: "-", type: number, minimum: 0, maximum: 1, default: 0.05, description: "Verlet skin as a fraction of the kernel support 2h: neighbour candidates within (1 + skin) 2h are reused until a particle has moved skin h (0 = rebuilt every step). Changes the cost, not the result"}
      max_particles: {unit: "count", type: integer, minimum: 1, maximum: 1000000000, default: 5000000, description: "refuse scenes with more material particles (a guard against a mistyped spacing exhausting memory)"}
      threads: {unit: "count", type: integer, minimum: 0, maximum: 1024, default: 0, description: "OpenMP threads, 0 = environment default"}

  run:
    type: object
    description: "how long and in which stages the scene runs, and when it stops"
    additionalProperties: false
    default: {}
    properties:
      t_end: {unit: "s", type: number, exclusiveMinimum: 0, maximum: 1.0e4, default: 1.0, description: "end time (s, after release)"}
      output_interval: {unit: "s", type: number, exclusiveMinimum: 0, maximum: 1.0e3, default: 0.01, description: "time-series interval (s)"}
      max_steps: {unit: "count", type: integer, minimum: 1, maximum: 1000000000000, default: 1000000000, description: "the run stops after this many steps (stop reason max_steps)"}
      checkpoint_interval: {unit: "s", type: number, minimum: 0, maximum: 1.0e6, default: 600, description: "wall-clock seconds between checkpoints of the release stage, written at output times when the run has a checkpoint path (CLI --checkpoint, the workflow); 0 = only on SIGTERM"}
      geostatic:
        type: object
        additionalProperties: false
        description: "damped gravity stage before the release; off when absent"
        properties:
          damping_ratio: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 10, default: 0.5, description: "zeta: c_d = 2 zeta omega_1, omega_1 = pi c / (2 H) the lowest column mode"}
          kinetic_tolerance: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-6, description: "stop when KE < tolerance * m g H"}
          max_time: {unit: "s", type: number, exclusiveMinimum: 0, maximum: 1.0e3, default: 2.0, description: "the longest the stage may take before the run stops (failed)"}
      rest:
        type: object
        additionalProperties: false
        description: "stop at rest: KE below fraction * released potential energy for hold_time"
        properties:
          fraction: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-4, description: "kinetic energy below this fraction of the released potential energy counts as rest (-)"}
          hold_time: {unit: "s", type: number, exclusiveMinimum: 0, maximum: 100, default: 0.1, description: "how long the kinetic energy must stay below the fraction; a template sets 0.25 tc"}
      energy_growth_limit: {unit: "-", type: number, exclusiveMinimum: 0, default: 0.05, description: "guard: KE may exceed the released PE by at most this fraction"}

  output:
    type: object
    description: "what is recorded beyond the time series: particle snapshots, the runout measures' deposit thickness"
    additionalProperties: false
    default: {}
    properties:
      snapshots: {unit: "s", type: array, items: {type: number, minimum: 0}, default: [], description: "snapshot times (s, after release)"}
      final_snapshot: {type: boolean, default: true, description: "add the final state to the snapshots"}
      particles_interval: {unit: "s", type: number, exclusiveMinimum: 0, description: "a snapshot every this many seconds from the release (t = 0 included), and with `sphsand run --out RUN.nc` the particles for ParaView: a VTU file per snapshot and a .pvd time series in RUN_particles/ (docs/outputs.md); default: none"}
      front_thickness: {unit: "m", type: number, exclusiveMinimum: 0, maximum: 10, description: "h_c of the runout measures `runout_thickness` (the farthest point where the deposit is at least h_c thick) and `runout_extrapolated` (its surface between h_c and 2 h_c continued to zero thickness) (m); default 0.015 (docs/outputs.md: resolved by at least three particles at 5 mm and finer)"}
