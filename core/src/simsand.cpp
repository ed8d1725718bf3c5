// SIMSAND: strength functions and their analytic derivatives, the initial state and the wave
// speed. Equations: simsand.hpp header comment; the stress integration is in simsand_return.cpp.
#include "sphsand/models/simsand.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sphsand/tensor.hpp"

namespace sphsand {


Simsand::Simsand(const SimsandParams& p) : p_(p) {
  require_parameter(p.bulk_modulus_ref > 0, "bulk_modulus_ref", p.bulk_modulus_ref, "> 0");
  require_parameter(p.poisson_ratio > -1 && p.poisson_ratio < 0.5, "poisson_ratio", p.poisson_ratio, "in (-1, 0.5)");
  require_parameter(p.elastic_exponent >= 0 && p.elastic_exponent < 1, "elastic_exponent", p.elastic_exponent,
                    "in [0, 1)");
  require_parameter(p.friction_angle_cs > 0 && p.friction_angle_cs < 60, "friction_angle_cs", p.friction_angle_cs,
                    "in (0, 60) degrees");
  require_parameter(p.void_ratio_ref > 0 && p.void_ratio_ref < 2.97, "void_ratio_ref", p.void_ratio_ref,
                    "in (0, 2.97)");
  require_parameter(p.csl_lambda >= 0, "csl_lambda", p.csl_lambda, ">= 0");
  require_parameter(p.csl_xi > 0, "csl_xi", p.csl_xi, "> 0");
  require_parameter(p.dilatancy_constant > 0, "dilatancy_constant", p.dilatancy_constant, "> 0");
  require_parameter(p.hardening_constant > 0, "hardening_constant", p.hardening_constant, "> 0");
  require_parameter(p.interlocking_peak >= 0, "interlocking_peak", p.interlocking_peak, ">= 0");
  require_parameter(p.interlocking_pt >= 0, "interlocking_pt", p.interlocking_pt, ">= 0");
  require_parameter(p.atmospheric_pressure > 0, "atmospheric_pressure", p.atmospheric_pressure, "> 0 Pa");
  require_parameter(p.min_pressure > 0, "min_pressure", p.min_pressure, "> 0 Pa");
  require_parameter(p.void_ratio_lower > 0 && p.void_ratio_lower < p.void_ratio_upper, "void_ratio_lower",
                    p.void_ratio_lower, "in (0, void_ratio_upper = " + parameter_text(p.void_ratio_upper) + ")");
  require_parameter(p.void_ratio_upper < 2.97, "void_ratio_upper", p.void_ratio_upper, "< 2.97");
  require_parameter(p.initial_void_ratio >= p.void_ratio_lower && p.initial_void_ratio <= p.void_ratio_upper,
                    "initial_void_ratio", p.initial_void_ratio,
                    "within the void ratio bounds [" + parameter_text(p.void_ratio_lower) + ", " +
                        parameter_text(p.void_ratio_upper) + "]");
  require_parameter(p.tension_cutoff >= 0, "tension_cutoff", p.tension_cutoff, ">= 0 Pa");
  require_parameter(p.yield_tolerance > 0, "yield_tolerance", p.yield_tolerance, "> 0");
  require_parameter(p.max_substep_strain > 0, "max_substep_strain", p.max_substep_strain, "> 0");
  require_parameter(p.max_iterations > 0, "max_iterations", p.max_iterations, "> 0");
  tan_mu_ = std::tan(p.friction_angle_cs * kPi / 180.0);
  square_root_stiffness_ = (p.elastic_exponent == 0.5);
  inv_atmospheric_ = 1.0 / p.atmospheric_pressure;
  shear_over_bulk_ = 3.0 * (1.0 - 2.0 * p.poisson_ratio) / (2.0 * (1.0 + p.poisson_ratio));
}

Simsand::Moduli Simsand::moduli(Real p, Real e) const {
  const Real pe = std::max(p, p_.min_pressure);
  const Real pr = pe * inv_atmospheric_;
  const Real pr_n = square_root_stiffness_ ? std::sqrt(pr) : std::exp(p_.elastic_exponent * std::log(pr));
  const Real bulk = p_.bulk_modulus_ref * p_.atmospheric_pressure * (2.97 - e) * (2.97 - e) /
                    (1.0 + e) * pr_n;
  return {bulk, shear_over_bulk_ * bulk};
}

Simsand::Full Simsand::yield_state(const Voigt6& sig, Real e, Real eps_d) const {
  Full out;
  SimsandPoint& r = out.point;
  r.p = mean(sig);
  out.deviator = deviator(sig);
  const Voigt6& s = out.deviator;
  out.J2 = 0.5 * contract(s, s);
  r.q = std::sqrt(3.0 * out.J2);
  out.J3 = to_matrix(s).determinant();
  r.s3 = 0.0;
  if (out.J2 > 1e-300)
    r.s3 = std::clamp(1.5 * std::sqrt(3.0) * out.J3 / (out.J2 * std::sqrt(out.J2)), -1.0, 1.0);
  out.strengths = radial(r.p, e, r.s3, false);
  r.eta = r.q / out.strengths.pe;
  r.e_c = out.strengths.e_c;
  r.m_peak = out.strengths.m_peak;
  const Real k = p_.hardening_constant + eps_d;
  out.chi = eps_d / k;
  r.hardening = r.m_peak * out.chi;
  r.f = r.q - r.hardening * r.p;
  out.hardening_modulus = r.m_peak * p_.hardening_constant / (k * k);
  return out;
}

void Simsand::add_gradient(Full& full) const {
  const SimsandPoint& r = full.point;
  const Voigt6 I = identity_voigt();
  const Voigt6& s = full.deviator;
  const Radial& m = full.strengths;
  full.gradient = -full.chi * r.m_peak * I / 3.0 - r.p * full.chi * m.dm_peak_dp * I / 3.0;
  if (r.q > 1e-12 * m.pe) {
    full.gradient += 1.5 * s / r.q;
    if (std::abs(r.s3) < 1.0) {
      const Mat3 sm = to_matrix(s);
      const Voigt6 t = deviator(to_voigt(sm * sm));
      const Real j2_15 = full.J2 * std::sqrt(full.J2);
      const Voigt6 ds3 = 1.5 * std::sqrt(3.0) * (t / j2_15 - 1.5 * full.J3 / (j2_15 * full.J2) * s);
      full.gradient -= r.p * full.chi * m.dm_peak_ds3 * ds3;
    }
  }
}

void Simsand::add_flow(Full& full) const {
  SimsandPoint& r = full.point;
  add_phase_transformation(full.strengths, r.s3);
  r.m_pt = full.strengths.m_pt;
  full.flow = p_.dilatancy_constant * (r.m_pt - r.eta) * identity_voigt() / 3.0;
  if (r.q > 1e-12 * full.strengths.pe) full.flow += 1.5 * full.deviator / r.q;
}

SimsandPoint Simsand::evaluate(const Voigt6& sig, Real e, Real eps_d) const {
  Full full = yield_state(sig, e, eps_d);
  add_flow(full);
  const Moduli el = moduli(full.point.p, e);
  full.point.bulk = el.bulk;
  full.point.shear = el.shear;
  return full.point;
}

Voigt6 Simsand::yield_gradient(const Voigt6& sig, Real e, Real eps_d) const {
  Full full = yield_state(sig, e, eps_d);
  add_gradient(full);
  return full.gradient;
}

Voigt6 Simsand::flow_direction(const Voigt6& sig, Real e) const {
  Full full = yield_state(sig, e, 0.0);
  add_flow(full);
  return full.flow;
}

Real Simsand::hardening_modulus(const Voigt6& sig, Real e, Real eps_d) const {
  return yield_state(sig, e, eps_d).hardening_modulus;
}

State Simsand::initial_state(const Voigt6& stress, Real) const {
  State st{};
  st[0] = p_.initial_void_ratio;
  const SimsandPoint r = evaluate(-stress, p_.initial_void_ratio, 0.0);
  if (r.q <= 0) return st;
  const Real eta = r.q / std::max(r.p, p_.min_pressure);
  st[1] = (eta < 0.999 * r.m_peak) ? p_.hardening_constant * eta / (r.m_peak - eta)
                                    : 1000.0 * p_.hardening_constant;
  return st;
}

Real Simsand::wave_speed_point(const Voigt6& stress, const State& state, Real density) const {
  const Moduli r = moduli(-mean(stress), state[0]);
  return std::sqrt((r.bulk + 4.0 * r.shear / 3.0) / density);
}

}  // namespace sphsand
