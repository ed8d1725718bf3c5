# Drucker-Prager of Bui et al. (2008) (core/include/sphsand/models/drucker_prager.hpp): the schema
# entry of its parameters; config.scene_schema() adds it to the scene schema as $defs.drucker_prager.
type: object
additionalProperties: false
properties:
  youngs_modulus: {unit: "Pa", type: number, exclusiveMinimum: 0, maximum: 1.0e12, description: "E (Pa)"}
  poisson_ratio: {unit: "-", type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5, description: "Poisson's ratio nu (-)"}
  friction_angle: {unit: "deg", type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, description: "friction angle phi"}
  dilatancy_angle: {unit: "deg", type: number, minimum: 0, exclusiveMaximum: 90, default: 0, description: "dilatancy angle psi, at most phi"}
  cohesion: {unit: "Pa", type: number, minimum: 0, default: 0, description: "cohesion c"}
