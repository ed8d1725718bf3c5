// SIMSAND stress integration: elastic trial and the backward-Euler return as a Newton solve on
// (p', dlambda) along the radial path (the derivation is in simsand.hpp's header comment), with
// automatic sub-stepping. Soil-mechanics convention (compression positive) throughout.
#include <algorithm>
#include <cmath>

#include "sphsand/models/simsand.hpp"
#include "sphsand/tensor.hpp"
#include "simsand_strength.hpp"

namespace sphsand {

Simsand::Radial Simsand::radial(Real p, Real e, Real s3, bool with_pt) const {
  Radial r{};
  r.pe = std::max(p, p_.min_pressure);
  const Real pr_xi = std::exp(p_.csl_xi * std::log(r.pe * inv_atmospheric_));
  const Real e_c = p_.void_ratio_ref - p_.csl_lambda * pr_xi;
  r.e_c = e_c;
  r.log_ratio = std::log(e_c / e);
  // d ln(e_c / e) / dp' (zero below the stiffness floor, where e_c is evaluated at p_min)
  r.dlog_dp = (p > p_.min_pressure) ? -p_.csl_lambda * p_.csl_xi * pr_xi / (r.pe * e_c) : 0.0;
  const Real tan_p = std::exp(p_.interlocking_peak * r.log_ratio) * tan_mu_;
  const LodeStrength peak = lode_scaled_strength(tan_p, s3);
  r.m_peak = peak.m;
  r.dm_peak_dp = peak.dm_dtan * p_.interlocking_peak * tan_p * r.dlog_dp;
  r.dm_peak_ds3 = peak.dm_ds3;
  if (with_pt) add_phase_transformation(r, s3);  // independent of M_p: the two overlap
  return r;
}

void Simsand::add_phase_transformation(Radial& r, Real s3) const {
  const Real tan_pt = std::exp(-p_.interlocking_pt * r.log_ratio) * tan_mu_;
  const LodeStrength pt = lode_scaled_strength(tan_pt, s3);
  r.m_pt = pt.m;
  r.dm_pt_dp = -pt.dm_dtan * p_.interlocking_pt * tan_pt * r.dlog_dp;
}

bool Simsand::substep(Voigt6& sig, const Voigt6& deps, Real& e, Real& eps_d) const {
  const Voigt6 I = identity_voigt();
  const Voigt6 sig_start = sig;
  const Real e_start = e, eps_d_start = eps_d;
  auto fallback = [&]() {  // the cutting plane takes the sub-step from its start
    sig = sig_start;
    e = e_start;
    eps_d = eps_d_start;
    return substep_cutting_plane(sig, deps, e, eps_d);
  };
  const Real p_start = mean(sig);
  const Moduli el = moduli(p_start, e);  // explicit moduli: the state at the start of the step
  const Real K = el.bulk, G = el.shear;
  const Real dv = trace(deps);
  e = std::min(std::max(e - (1.0 + e) * dv, p_.void_ratio_lower), p_.void_ratio_upper);
  const Real p_trial = p_start + K * dv;
  const Voigt6 s_trial = deviator(sig) + 2.0 * G * deviator(deps);
  const Real J2 = 0.5 * contract(s_trial, s_trial);
  const Real q_trial = std::sqrt(3.0 * J2);
  auto to_apex = [&]() {  // tension cut-off: all the deviator goes, plastically
    eps_d += q_trial / (3.0 * G);
    sig = p_.tension_cutoff * I;
  };
  if (p_trial <= p_.tension_cutoff) {
    to_apex();
    return true;
  }
  Real s3 = 0.0;
  if (J2 > 1e-300)
    s3 = std::clamp(1.5 * std::sqrt(3.0) * to_matrix(s_trial).determinant() / (J2 * std::sqrt(J2)),
                    -1.0, 1.0);
  const Real kp = p_.hardening_constant, KA = K * p_.dilatancy_constant;
  // Newton on R1 = p' - p'_trial + dlambda K A_d (M_pt - q/p') = 0 (the volumetric part of the
  // return) and R2 = f = q - H p' = 0, with q = q_trial - 3G dlambda, from the trial state.
  // Quadratic convergence takes 2-4 iterations; a return that needs more or would cross the
  // hydrostatic axis (q < 0) is handed to the cutting plane.
  constexpr int kNewtonIterations = 12;
  Real p = p_trial, dl = 0.0;
  for (int it = 0; it < kNewtonIterations; ++it) {
    Radial r = radial(p, e, s3, it > 0);
    const Real q = q_trial - 3.0 * G * dl;
    const Real kappa = eps_d + dl, k = kp + kappa;
    const Real chi = kappa / k, dchi = kp / (k * k);
    const Real r2 = q - r.m_peak * chi * p;
    const Real tol_f = p_.yield_tolerance * r.pe;
    if (it == 0) {
      if (r2 <= tol_f) {  // elastic
        sig = s_trial + p_trial * I;
        return true;
      }
      add_phase_transformation(r, s3);
    }
    const Real eta = q / r.pe;
    const Real r1 = p - p_trial + dl * KA * (r.m_pt - eta);
    if (std::abs(r2) <= tol_f && std::abs(r1) <= 1e-10 * r.pe) {
      sig = s_trial * (q / q_trial) + p * I;
      eps_d = kappa;
      return true;
    }
    const Real deta_dp = (p > p_.min_pressure) ? -eta / r.pe : 0.0;
    const Real j11 = 1.0 + dl * KA * (r.dm_pt_dp - deta_dp);
    const Real j12 = KA * (r.m_pt - eta) + dl * KA * 3.0 * G / r.pe;
    const Real j21 = -chi * (r.m_peak + p * r.dm_peak_dp);
    const Real j22 = -3.0 * G - r.m_peak * p * dchi;
    const Real det = j11 * j22 - j12 * j21;
    if (!(std::abs(det) > 0.0)) return fallback();
    p += (j12 * r2 - j22 * r1) / det;
    dl += (j21 * r1 - j11 * r2) / det;
    if (p <= p_.tension_cutoff) {  // the return heads into tension: the apex (physics.md 1.4),
      to_apex();                   // as the cutting plane of physics.md 1.3 does
      return true;
    }
    if (!(dl >= 0.0) || !(q_trial - 3.0 * G * dl >= 0.0)) return fallback();
  }
  return fallback();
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

}  // namespace sphsand
