# Study schema (JSON Schema 2020-12 in YAML): a grid of aspect ratio x initial void ratio over
# one scene template. The scene of every grid point is then validated against the scene
# schema beside this file (scene.schema.yaml) by sphsand.study, the same validation
# `python -m sphsand run` applies. The Snakemake workflow and `sphsand status` both use this file.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: sphsand study
type: object
additionalProperties: false
required: [name, scene, grid]
properties:
  name: {type: string, pattern: "^[A-Za-z0-9_-]+$", description: "study name: results go to results/<name>/"}
  description: {type: string}
  scene:
    type: object
    description: "scene template (a scene; the grid sets column.aspect_ratio and the initial void ratio)"
  grid:
    type: object
    additionalProperties: false
    required: [aspect_ratio, e0]
    description: "the grid: aspect_ratio x e0, and optionally any other scene key by its dotted path (e.g. `column.gate.speed: [0.5, 1, 2]`, `material.parameters.friction_angle_cs: [30, 31]`); every combination of the dotted keys' values becomes a variant named `<path>-<value>` (joined by `_`), so collapse.nc gets a variant dimension"
    patternProperties:
      "^[a-z_0-9]+([.][a-z_0-9]+)+$":
        type: array
        minItems: 1
        uniqueItems: true
        description: "the values of one scene key, given by its dotted path"
    properties:
      aspect_ratio:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 20}
      e0:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0.3, exclusiveMaximum: 2}
  variants:
    type: array
    minItems: 1
    description: "optional third grid axis: named overrides of the scene template (spacing, dimension, numerics, a template block, any key by dotted path), for convergence and speed-accuracy studies; every grid point runs once per variant"
    items:
      type: object
      additionalProperties: false
      required: [name]
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
        description: {type: string}
        spacing: {type: number, exclusiveMinimum: 0, description: "particle spacing (m)"}
        dimension: {enum: [2, 3]}
        numerics: {type: object, description: "merged into the template's numerics (scene schema)"}
        column: {type: object, description: "merged into the column template's keys (scene schema), e.g. base, gate, wall_friction"}
        channel: {type: object, description: "merged into the channel template's keys (scene schema)"}
        aspect_ratio: {type: array, minItems: 1, items: {type: number}, description: "run this variant only at these aspect ratios of the grid"}
        set: {type: object, description: "scene keys by dotted path and their values in this variant, e.g. `column.gate.speed: 2.0` or `material.parameters.dilatancy_constant: 3.0` (applied last; not the grid's axes column.aspect_ratio, channel.height or material.parameters.initial_void_ratio)"}
  reference_variant: {type: string, description: "the variant the others are compared with (the finest); default: the one with the smallest spacing"}
  threads: {type: integer, minimum: 1, maximum: 256, default: 1, description: "OpenMP threads per run"}
  mem_mb: {type: integer, minimum: 100, default: 2000}
  runtime: {type: integer, minimum: 1, description: "minutes per run asked of a cluster; default: from the cost model of each grid point (sphsand.study.estimated_core_seconds), three times its estimate, at least 10"}
  resolution:
    type: object
    additionalProperties: false
    minProperties: 1
    description: "a spacing ladder, a round-off ensemble or both: every grid point runs at every spacing (coarse first) and n times per spacing; collapse.nc gets a spacing dimension and the limit of the final measures as the spacing goes to zero, with an error bar, the observed order and a flag (Richardson extrapolation, docs/validation.md), and a member dimension with the ensemble's mean, standard deviation, min, max and count; not together with variants"
    properties:
      ladder:
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        description: "particle spacings (m), any order; three or more give an observed order"
      ensemble:
        type: integer
        minimum: 2
        maximum: 64
        description: "members per grid point (and rung): member 0 in the lattice order, member k with numerics.order_seed = k (the same physics, another order of the floating-point sums); their spread is the round-off uncertainty of a single run"
  t_samples: {type: integer, minimum: 2, maximum: 100000, default: 161, description: "points of the common t/tc axis"}
  t_max: {type: number, exclusiveMinimum: 0, maximum: 100, default: 8.0, description: "end of the common t/tc axis"}
