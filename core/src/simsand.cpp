// SIMSAND: strength functions, analytic derivatives and the cutting-plane stress integration.
// Equations: simsand.hpp header comment; algorithm: physics.md 1.3 (Ortiz & Simo 1986).
#include "sphsand/models/simsand.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sphsand/tensor.hpp"

namespace sphsand {

namespace {
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}
}  // namespace

Simsand::Simsand(const SimsandParams& p) : p_(p) {
  require(p.bulk_modulus_ref > 0, "bulk_modulus_ref must be > 0");
  require(p.poisson_ratio > -1 && p.poisson_ratio < 0.5, "poisson_ratio must be in (-1, 0.5)");
  require(p.elastic_exponent >= 0 && p.elastic_exponent < 1, "elastic_exponent must be in [0, 1)");
  require(p.friction_angle_cs > 0 && p.friction_angle_cs < 60, "friction_angle_cs must be in (0, 60)");
  require(p.void_ratio_ref > 0 && p.void_ratio_ref < 2.97, "void_ratio_ref must be in (0, 2.97)");
  require(p.csl_lambda >= 0 && p.csl_xi > 0, "csl_lambda >= 0 and csl_xi > 0 required");
  require(p.dilatancy_constant > 0 && p.hardening_constant > 0,
          "dilatancy_constant and hardening_constant must be > 0");
  require(p.interlocking_peak >= 0 && p.interlocking_pt >= 0, "interlocking exponents must be >= 0");
  require(p.atmospheric_pressure > 0 && p.min_pressure > 0, "pressures must be > 0");
  require(p.void_ratio_lower > 0 && p.void_ratio_lower < p.void_ratio_upper &&
              p.void_ratio_upper < 2.97,
          "void ratio bounds must satisfy 0 < lower < upper < 2.97");
  require(p.initial_void_ratio >= p.void_ratio_lower && p.initial_void_ratio <= p.void_ratio_upper,
          "initial_void_ratio outside the void ratio bounds");
  require(p.tension_cutoff >= 0, "tension_cutoff must be >= 0");
  require(p.yield_tolerance > 0 && p.max_substep_strain > 0 && p.max_iterations > 0,
          "tolerances must be > 0");
  tan_mu_ = std::tan(p.friction_angle_cs * kPi / 180.0);
}

Simsand::Strength Simsand::strength(Real tan_phi, Real dtan_dp, Real s3) const {
  const Real T = tan_phi;
  const Real sec2 = 1.0 + T * T;
  const Real s = T / std::sqrt(sec2);
  const Real ds_dT = 1.0 / (sec2 * std::sqrt(sec2));
  const Real m0 = 6.0 * s / (3.0 - s);
  const Real dm0_ds = 18.0 / ((3.0 - s) * (3.0 - s));
  const Real c = (3.0 - s) / (3.0 + s);
  const Real dc_ds = -6.0 / ((3.0 + s) * (3.0 + s));
  const Real c4 = c * c * c * c;
  const Real B = 1.0 - s3 + c4 * (1.0 + s3);
  const Real g = std::sqrt(std::sqrt(2.0 * c4 / B));
  const Real dg_dc = g * (1.0 / c - c * c * c * (1.0 + s3) / B);
  const Real dg_ds3 = g * (1.0 - c4) / (4.0 * B);
  const Real dm_ds = dm0_ds * g + m0 * dg_dc * dc_ds;
  return {m0 * g, dm_ds * ds_dT * dtan_dp, m0 * dg_ds3};
}

Simsand::Moduli Simsand::moduli(Real p, Real e) const {
  const Real pe = std::max(p, p_.min_pressure);
  const Real log_pr = std::log(pe / p_.atmospheric_pressure);
  const Real bulk = p_.bulk_modulus_ref * p_.atmospheric_pressure * (2.97 - e) * (2.97 - e) /
                    (1.0 + e) * std::exp(p_.elastic_exponent * log_pr);
  return {bulk, 3.0 * bulk * (1.0 - 2.0 * p_.poisson_ratio) / (2.0 * (1.0 + p_.poisson_ratio))};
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
  out.pe = std::max(r.p, p_.min_pressure);
  const Real pe = out.pe;
  r.eta = r.q / pe;
  const Real log_pr = std::log(pe / p_.atmospheric_pressure);
  const Real pr_xi = std::exp(p_.csl_xi * log_pr);
  r.e_c = p_.void_ratio_ref - p_.csl_lambda * pr_xi;
  out.log_ratio = std::log(r.e_c / e);
  const Real tan_p = std::exp(p_.interlocking_peak * out.log_ratio) * tan_mu_;
  const Real dec_dp = (r.p > p_.min_pressure) ? -p_.csl_lambda * p_.csl_xi * pr_xi / pe : 0.0;
  const Real dtan_dp = p_.interlocking_peak * tan_p / r.e_c * dec_dp;
  const Strength mp = strength(tan_p, dtan_dp, r.s3);
  r.m_peak = mp.m;
  out.dm_dp = mp.dm_dp;
  out.dm_ds3 = mp.dm_ds3;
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
  full.gradient = -full.chi * r.m_peak * I / 3.0 - r.p * full.chi * full.dm_dp * I / 3.0;
  if (r.q > 1e-12 * full.pe) {
    full.gradient += 1.5 * s / r.q;
    if (std::abs(r.s3) < 1.0) {
      const Mat3 sm = to_matrix(s);
      const Voigt6 t = deviator(to_voigt(sm * sm));
      const Real j2_15 = full.J2 * std::sqrt(full.J2);
      const Voigt6 ds3 = 1.5 * std::sqrt(3.0) * (t / j2_15 - 1.5 * full.J3 / (j2_15 * full.J2) * s);
      full.gradient -= r.p * full.chi * full.dm_ds3 * ds3;
    }
  }
}

void Simsand::add_flow(Full& full) const {
  SimsandPoint& r = full.point;
  const Real tan_pt = std::exp(-p_.interlocking_pt * full.log_ratio) * tan_mu_;
  r.m_pt = strength(tan_pt, 0.0, r.s3).m;
  full.flow = p_.dilatancy_constant * (r.m_pt - r.eta) * identity_voigt() / 3.0;
  if (r.q > 1e-12 * full.pe) full.flow += 1.5 * full.deviator / r.q;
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

bool Simsand::substep(Voigt6& sig, const Voigt6& deps, Real& e, Real& eps_d) const {
  const Moduli start = moduli(mean(sig), e);
  const Real K = start.bulk, G = start.shear;
  const Voigt6 I = identity_voigt();
  const Real dv = trace(deps);
  Real e_new = e - (1.0 + e) * dv;
  e_new = std::min(std::max(e_new, p_.void_ratio_lower), p_.void_ratio_upper);
  Voigt6 trial = sig + 2.0 * G * deviator(deps) + K * dv * I;
  auto to_apex = [&](const Voigt6& from) {
    const Voigt6 dep = deviator(from) / (2.0 * G);
    eps_d += std::sqrt(2.0 / 3.0 * contract(dep, dep));
    sig = p_.tension_cutoff * I;
    e = e_new;
  };
  if (mean(trial) <= p_.tension_cutoff) {
    to_apex(trial);
    return true;
  }
  sig = trial;
  const Real eps_d0 = eps_d;
  for (int it = 0; it < p_.max_iterations; ++it) {
    Full full = yield_state(sig, e_new, eps_d);
    const SimsandPoint& r = full.point;
    if (r.f <= p_.yield_tolerance * std::max(r.p, p_.min_pressure)) {
      e = e_new;
      if (it > 0) return backward_euler(sig, trial, e_new, eps_d0, eps_d, K, G, full);
      return true;
    }
    add_gradient(full);
    add_flow(full);
    const Voigt6 Dm = 2.0 * G * deviator(full.flow) + K * trace(full.flow) * I;
    const Real denom = contract(full.gradient, Dm) + r.p * full.hardening_modulus;
    if (!(denom > 0.0)) return false;
    const Real dl = r.f / denom;
    sig -= dl * Dm;
    eps_d += dl;
    if (mean(sig) <= p_.tension_cutoff) {
      to_apex(sig);
      return true;
    }
  }
  return false;
}

bool Simsand::backward_euler(Voigt6& sig, const Voigt6& trial, Real e, Real eps_d0, Real& eps_d,
                             Real K, Real G, Full start) const {
  // The cutting plane takes the flow direction at the trial state, which overshoots the stress
  // ratio by 3G d(eps_d)/p' (large at low p'), and can then get the sign of the dilatancy
  // A_d (M_pt - eta) wrong near the phase-transformation line. Refine to the backward-Euler
  // return sigma = trial - dlambda D:m(sigma), f(sigma, eps_d0 + dlambda) = 0, by a fixed point
  // on m started from the cutting-plane result, with a scalar Newton solve for dlambda.
  const Voigt6 I = identity_voigt();
  Real dlambda = eps_d - eps_d0;
  add_flow(start);  // the cutting-plane end point, already evaluated at (sig, e, eps_d)
  Voigt6 m = start.flow;
  for (int outer = 0; outer < 20; ++outer) {
    const Voigt6 Dm = 2.0 * G * deviator(m) + K * trace(m) * I;
    Voigt6 s_new = sig;
    Full full;
    for (int it = 0;; ++it) {
      s_new = trial - dlambda * Dm;
      if (mean(s_new) <= p_.tension_cutoff) return false;
      full = yield_state(s_new, e, eps_d0 + dlambda);
      const SimsandPoint& r = full.point;
      if (std::abs(r.f) <= p_.yield_tolerance * std::max(r.p, p_.min_pressure)) break;
      if (it + 1 >= p_.max_iterations) return false;
      add_gradient(full);
      const Real slope = contract(full.gradient, Dm) + r.p * full.hardening_modulus;
      if (!(slope > 0)) return false;
      dlambda += r.f / slope;
      if (!(dlambda >= 0)) return false;
    }
    const Real change = (s_new - sig).cwiseAbs().maxCoeff();
    sig = s_new;
    eps_d = eps_d0 + dlambda;
    // converged: the stress no longer changes, and it lies on the yield surface (last check)
    if (change <= 1e-10 * std::max(std::abs(mean(sig)), p_.min_pressure)) return true;
    add_flow(full);  // the flow direction at the new end point (its invariants are evaluated)
    m = full.flow;
  }
  return false;
}

void Simsand::update_point(Voigt6& stress, const Voigt6& strain_increment, State& state) const {
  const Voigt6 sig0 = -stress;            // sigma' = -sigma: compression positive from here on
  const Voigt6 deps = -strain_increment;  // compression positive strain increment
  const Real largest = deps.cwiseAbs().maxCoeff();
  int n_sub = std::max(1, static_cast<int>(std::ceil(largest / p_.max_substep_strain)));
  for (int level = 0; level < 4; ++level, n_sub *= 4) {
    Voigt6 sig = sig0;
    Real e = state[0], eps_d = state[1];
    bool ok = true;
    for (int k = 0; k < n_sub && ok; ++k) ok = substep(sig, deps / n_sub, e, eps_d);
    if (ok || level == 3) {
      if (!ok) {  // last resort: project radially onto the yield surface at fixed p'
        const SimsandPoint r = evaluate(sig, e, eps_d);
        const Real target = std::max(r.hardening * r.p, 0.0);
        if (r.q > target && r.q > 0) {
          const Voigt6 s = deviator(sig) * (target / r.q);
          sig = s + r.p * identity_voigt();
        }
      }
      stress = -sig;
      state[0] = e;
      state[1] = eps_d;
      return;
    }
  }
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
