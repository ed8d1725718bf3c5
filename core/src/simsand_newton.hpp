// SIMSAND's backward-Euler return as a resumable Newton solve (declared in simsand.hpp):
// begin_return() forms a sub-step's elastic trial, advance() one Newton step on (p', dlambda).
// Inline, because both the point update (simsand_return.cpp) and the block update
// (simsand_block.cpp) run it in their inner loops. The derivation is in simsand.hpp's header.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "sphsand/models/simsand.hpp"
#include "sphsand/tensor.hpp"
#include "simsand_counters.hpp"
#include "simsand_strength.hpp"

namespace sphsand {

inline void Simsand::set_phase_transformation(Radial& r, const LodeStrength& pt, Real tan_pt) const {
  r.m_pt = pt.m;
  r.dm_pt_dp = -pt.dm_dtan * p_.interlocking_pt * tan_pt * r.dlog_dp;
}

template <int N, bool WithPt>
inline void Simsand::radial_stages(const Real* p, const Real* e, const Real* s3, Radial* out) const {
  std::array<Real, N> pe, pr_xi, e_c, log_ratio;
  std::array<Real, 2 * N> tan_phi, lode;  // M_p of the points, then M_pt
  constexpr int n_strengths = WithPt ? 2 * N : N;
  for (int l = 0; l < N; ++l) pe[l] = std::max(p[l], p_.min_pressure);
  for (int l = 0; l < N; ++l) pr_xi[l] = std::exp(p_.csl_xi * std::log(pe[l] * inv_atmospheric_));
  for (int l = 0; l < N; ++l) e_c[l] = p_.void_ratio_ref - p_.csl_lambda * pr_xi[l];
  for (int l = 0; l < N; ++l) log_ratio[l] = std::log(e_c[l] / e[l]);
  for (int l = 0; l < N; ++l) {
    tan_phi[l] = std::exp(p_.interlocking_peak * log_ratio[l]) * tan_mu_;
    lode[l] = s3[l];
    if constexpr (WithPt) {
      tan_phi[N + l] = std::exp(-p_.interlocking_pt * log_ratio[l]) * tan_mu_;
      lode[N + l] = s3[l];
    }
  }
  std::array<LodeStrength, 2 * N> m;
  for (int k = 0; k < n_strengths; ++k) m[k] = lode_scaled_strength(tan_phi[k], lode[k]);
  for (int l = 0; l < N; ++l) {
    Radial& r = out[l];
    r.pe = pe[l];
    r.e_c = e_c[l];
    r.log_ratio = log_ratio[l];
    // d ln(e_c / e) / dp' (zero below the stiffness floor, where e_c is evaluated at p_min)
    r.dlog_dp = (p[l] > p_.min_pressure) ? -p_.csl_lambda * p_.csl_xi * pr_xi[l] / (pe[l] * e_c[l]) : 0.0;
    r.m_peak = m[l].m;
    r.dm_peak_dp = m[l].dm_dtan * p_.interlocking_peak * tan_phi[l] * r.dlog_dp;
    r.dm_peak_ds3 = m[l].dm_ds3;
    if constexpr (WithPt) set_phase_transformation(r, m[N + l], tan_phi[N + l]);
  }
}

// always_inline: GCC kept this one out of line in update_block's trial loop, a call per point
__attribute__((always_inline)) inline bool Simsand::begin_return(
    NewtonReturn& r, const Voigt6& sig, const Voigt6& deps, Real e, Real eps_d, Voigt6& sig_out,
    Real& eps_d_out) const {
  const Real p_start = mean(sig);
  const Moduli el = moduli(p_start, e);  // explicit moduli: the state at the start of the step
  const Real K = el.bulk, G = el.shear;
  const Real dv = trace(deps);
  r.void_ratio = std::min(std::max(e - (1.0 + e) * dv, p_.void_ratio_lower), p_.void_ratio_upper);
  r.p_trial = p_start + K * dv;
  r.s_trial = deviator(sig) + 2.0 * G * deviator(deps);
  const Real J2 = 0.5 * contract(r.s_trial, r.s_trial);
  r.q_trial = std::sqrt(3.0 * J2);
  r.shear = G;
  r.bulk_dilatancy = K * p_.dilatancy_constant;
  r.eps_d_start = eps_d;
  r.p = r.p_trial;
  r.dl = 0.0;
  r.iteration = 0;
  r.s3 = 0.0;
  if (r.p_trial <= p_.tension_cutoff) {  // tension cut-off: all the deviator goes, plastically
    eps_d_out = eps_d + r.q_trial / (3.0 * G);
    sig_out = p_.tension_cutoff * identity_voigt();
    return true;
  }
  if (J2 > 1e-300)
    r.s3 = std::clamp(1.5 * std::sqrt(3.0) * to_matrix(r.s_trial).determinant() / (J2 * std::sqrt(J2)),
                      -1.0, 1.0);
  return false;
}

inline Simsand::ReturnStep Simsand::advance(NewtonReturn& r, Radial& m, bool with_pt,
                                            Voigt6& sig_out, Real& eps_d_out) const {
  // Newton on R1 = p' - p'_trial + dlambda K A_d (M_pt - q/p') = 0 (the volumetric part of the
  // return) and R2 = f = q - H p' = 0, with q = q_trial - 3G dlambda, from the trial state.
  // Quadratic convergence takes 2-4 iterations; a return that needs more or would cross the
  // hydrostatic axis (q < 0) is handed to the cutting plane.
  constexpr int kNewtonIterations = 12;
  const Real kp = p_.hardening_constant, KA = r.bulk_dilatancy, G = r.shear;
  const Real p = r.p, dl = r.dl;
  const Real q = r.q_trial - 3.0 * G * dl;
  const Real kappa = r.eps_d_start + dl, k = kp + kappa;
  const Real chi = kappa / k, dchi = kp / (k * k);
  const Real r2 = q - m.m_peak * chi * p;
  const Real tol_f = p_.yield_tolerance * m.pe;
  if (r.iteration == 0 && r2 <= tol_f) {  // elastic
    SIMSAND_COUNT(substep_elastic);
    sig_out = r.s_trial + r.p_trial * identity_voigt();
    eps_d_out = r.eps_d_start;
    return ReturnStep::done;
  }
  SIMSAND_COUNT(newton_evaluations);
  if (!with_pt) add_phase_transformation(m, r.s3);
  const Real eta = q / m.pe;
  const Real r1 = p - r.p_trial + dl * KA * (m.m_pt - eta);
  if (std::abs(r2) <= tol_f && std::abs(r1) <= 1e-10 * m.pe) {
    SIMSAND_COUNT(substep_plastic);
    SIMSAND_HISTOGRAM(evaluations_per_solve, r.iteration + 1);
    sig_out = r.s_trial * (q / r.q_trial) + p * identity_voigt();
    eps_d_out = kappa;
    return ReturnStep::done;
  }
  const Real deta_dp = (p > p_.min_pressure) ? -eta / m.pe : 0.0;
  const Real j11 = 1.0 + dl * KA * (m.dm_pt_dp - deta_dp);
  const Real j12 = KA * (m.m_pt - eta) + dl * KA * 3.0 * G / m.pe;
  const Real j21 = -chi * (m.m_peak + p * m.dm_peak_dp);
  const Real j22 = -3.0 * G - m.m_peak * p * dchi;
  const Real det = j11 * j22 - j12 * j21;
  if (!(std::abs(det) > 0.0)) return ReturnStep::failed;
  r.p = p + (j12 * r2 - j22 * r1) / det;
  r.dl = dl + (j21 * r1 - j11 * r2) / det;
  if (r.p <= p_.tension_cutoff) {  // the return heads into tension: the apex (docs/method.md),
    SIMSAND_COUNT(newton_to_apex);
    SIMSAND_HISTOGRAM(evaluations_per_solve, r.iteration + 1);
    eps_d_out = r.eps_d_start + r.q_trial / (3.0 * G);  // as the cutting plane (Ortiz & Simo 1986)
    sig_out = p_.tension_cutoff * identity_voigt();      // 1.3 does
    return ReturnStep::done;
  }
  if (!(r.dl >= 0.0) || !(r.q_trial - 3.0 * G * r.dl >= 0.0)) return ReturnStep::failed;
  return (++r.iteration == kNewtonIterations) ? ReturnStep::failed : ReturnStep::pending;
}

}  // namespace sphsand
