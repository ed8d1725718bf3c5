# Linear (hypo-)elasticity (core/include/sphsand/models/linear_elastic.hpp): the schema entry of
# its parameters; config.scene_schema() adds it to the scene schema as $defs.linear_elastic.
type: object
additionalProperties: false
properties:
  youngs_modulus: {unit: "Pa", type: number, exclusiveMinimum: 0, maximum: 1.0e12, description: "E (Pa)"}
  poisson_ratio: {unit: "-", type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5, description: "Poisson's ratio nu (-)"}
