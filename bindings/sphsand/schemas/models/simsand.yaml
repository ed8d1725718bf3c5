# SIMSAND (Yin et al. 2018, Table 1; core/include/sphsand/models/simsand.hpp): the schema entry of
# its parameters. The defaults are the model's numerical safeguards (p_at as in the note of
# Table 1), not properties of a sand; a named set or the scene's parameters override them.
type: object
additionalProperties: false
properties:
  bulk_modulus_ref: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 1.0e5, description: "reference bulk modulus K0: K = K0 p_at (2.97 - e)^2 / (1 + e) (p'/p_at)^n (Yin et al. 2018, Table 1)"}
  poisson_ratio: {unit: "-", type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5, description: "Poisson's ratio nu, G from K"}
  elastic_exponent: {unit: "-", type: number, minimum: 0, exclusiveMaximum: 1, description: "elastic exponent n of the pressure dependence of K and G"}
  friction_angle_cs: {unit: "deg", type: number, exclusiveMinimum: 0, exclusiveMaximum: 60, description: "critical-state friction angle phi_mu (= phi_c)"}
  void_ratio_ref: {unit: "-", type: number, exclusiveMinimum: 0, exclusiveMaximum: 2.97, description: "reference void ratio e_ref of the critical-state line e_c = e_ref - lambda (p'/p_at)^xi"}
  csl_lambda: {unit: "-", type: number, minimum: 0, maximum: 1, description: "slope lambda of the critical-state line"}
  csl_xi: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 2, description: "exponent xi of the critical-state line"}
  dilatancy_constant: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 10, description: "dilatancy constant A_d of the flow rule dg/dp' = A_d (M_pt - q/p')"}
  hardening_constant: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 1, description: "plastic modulus constant k_p of the hardening H = M_p eps_d^p / (k_p + eps_d^p)"}
  interlocking_peak: {unit: "-", type: number, minimum: 0, maximum: 20, description: "interlocking exponent n_p of the peak friction tan phi_p = (e_c/e)^n_p tan phi_mu"}
  interlocking_pt: {unit: "-", type: number, minimum: 0, maximum: 20, description: "interlocking exponent n_d of the phase-transformation friction tan phi_pt = (e/e_c)^n_d tan phi_mu"}
  atmospheric_pressure: {unit: "Pa", type: number, minimum: 1.0e4, maximum: 1.0e6, default: 101.3e3, description: "atmospheric pressure p_at, the reference pressure"}
  initial_void_ratio: {unit: "-", type: number, exclusiveMinimum: 0.3, exclusiveMaximum: 2, description: "initial void ratio e0 (a study's grid sets it)"}
  min_pressure: {unit: "Pa", type: number, exclusiveMinimum: 0, maximum: 1.0e5, default: 100.0, description: "stiffness floor p_min (Pa)"}
  tension_cutoff: {unit: "Pa", type: number, minimum: 0, maximum: 1.0e5, default: 0.0, description: "apex p_t (Pa)"}
  void_ratio_lower: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 2.9, default: 0.3, description: "the void ratio is kept at or above this (-)"}
  void_ratio_upper: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 2.9, default: 1.6, description: "the void ratio is kept at or below this (-)"}
  yield_tolerance: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-9, description: "convergence of the return mapping: |f| below this times max(p', p_min) (-)"}
  max_substep_strain: {unit: "-", type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-4, description: "a step's strain increment is split into sub-steps of at most this per component (-)"}
  max_iterations: {unit: "count", type: integer, minimum: 1, maximum: 1000, default: 50, description: "iterations of the cutting-plane return, the fallback of a Newton return that fails at the finest sub-steps (64 times the increment's own; the Newton return stops at 12)"}
