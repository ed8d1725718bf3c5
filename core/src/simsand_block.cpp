// SIMSAND's stress update for a block of points (the engine's stress step hands over
// kBalanceBlock particles at a time, model.hpp). The return is the one of Simsand::substep
// (simsand_return.cpp): elastic trial, then the backward-Euler Newton solve on (p', dlambda).
// One return is a chain of dependent exp, log, sqrt and division latencies (about 300 cycles an
// evaluation of M_p and M_pt) that keeps a core mostly idle; here the block's pending solves
// are evaluated kLanes at a time, so the independent chains of several points overlap in the
// pipeline. Each point goes through exactly the arithmetic of update_point, so the result is
// the same to the last bit. A point that needs sub-steps, or whose Newton solve hands over to
// the cutting plane, is done by update_point itself (rare: under 1 % of the updates).
#include <algorithm>
#include <array>
#include <cmath>

#include "sphsand/models/simsand.hpp"
#include "sphsand/tensor.hpp"
#include "simsand_strength.hpp"

namespace sphsand {

namespace {
constexpr int kLanes = 4;
}  // namespace

void Simsand::radial_lanes(const Real* p, const Real* e, const Real* s3, Radial* out) const {
  // radial(p, e, s3, true) for kLanes points: every stage a loop over the lanes, so that the
  // lanes' independent calls follow one another
  std::array<Real, kLanes> pe, pr_xi, e_c, log_ratio;
  std::array<Real, 2 * kLanes> tan_phi, lode;  // M_p of the lanes, then M_pt
  for (int l = 0; l < kLanes; ++l) pe[l] = std::max(p[l], p_.min_pressure);
  for (int l = 0; l < kLanes; ++l) pr_xi[l] = std::exp(p_.csl_xi * std::log(pe[l] * inv_atmospheric_));
  for (int l = 0; l < kLanes; ++l) e_c[l] = p_.void_ratio_ref - p_.csl_lambda * pr_xi[l];
  for (int l = 0; l < kLanes; ++l) log_ratio[l] = std::log(e_c[l] / e[l]);
  for (int l = 0; l < kLanes; ++l) {
    tan_phi[l] = std::exp(p_.interlocking_peak * log_ratio[l]) * tan_mu_;
    tan_phi[kLanes + l] = std::exp(-p_.interlocking_pt * log_ratio[l]) * tan_mu_;
    lode[l] = s3[l];
    lode[kLanes + l] = s3[l];
  }
  std::array<LodeStrength, 2 * kLanes> m;
  for (int k = 0; k < 2 * kLanes; ++k) m[k] = lode_scaled_strength(tan_phi[k], lode[k]);
  for (int l = 0; l < kLanes; ++l) {
    Radial& r = out[l];
    r.pe = pe[l];
    r.e_c = e_c[l];
    r.log_ratio = log_ratio[l];
    r.dlog_dp = (p[l] > p_.min_pressure) ? -p_.csl_lambda * p_.csl_xi * pr_xi[l] / (pe[l] * e_c[l]) : 0.0;
    r.m_peak = m[l].m;
    r.dm_peak_dp = m[l].dm_dtan * p_.interlocking_peak * tan_phi[l] * r.dlog_dp;
    r.dm_peak_ds3 = m[l].dm_ds3;
    r.m_pt = m[kLanes + l].m;
    r.dm_pt_dp = -m[kLanes + l].dm_dtan * p_.interlocking_pt * tan_phi[kLanes + l] * r.dlog_dp;
  }
}

void Simsand::update_block(std::ptrdiff_t n, Voigt6* stress, const Voigt6* strain_increment,
                           State* state) const {
  struct Solve {  // one point's pending Newton solve (the names of Simsand::substep)
    std::ptrdiff_t point;
    Voigt6 s_trial;
    Real p_trial, q_trial, s3, G, KA, e, eps_d, p, dl;
    int iteration;
  };
  const Voigt6 I = identity_voigt();
  std::array<Solve, kBalanceBlock> pending;
  std::array<bool, kBalanceBlock> by_point{};  // sub-steps or the fallback: update_point
  int n_pending = 0;
  auto finish = [&](std::ptrdiff_t k, const Voigt6& sig, Real e, Real eps_d) {
    stress[k] = -sig;
    state[k][0] = e;
    state[k][1] = eps_d;
  };
  for (std::ptrdiff_t k = 0; k < n; ++k) {  // the trial states, as substep begins them
    const Voigt6 sig = -stress[k];
    const Voigt6 deps = -strain_increment[k];
    if (deps.cwiseAbs().maxCoeff() > p_.max_substep_strain) {
      by_point[k] = true;
      continue;
    }
    Real e = state[k][0];
    const Real p_start = mean(sig);
    const Moduli el = moduli(p_start, e);
    const Real K = el.bulk, G = el.shear;
    const Real dv = trace(deps);
    e = std::min(std::max(e - (1.0 + e) * dv, p_.void_ratio_lower), p_.void_ratio_upper);
    const Real p_trial = p_start + K * dv;
    const Voigt6 s_trial = deviator(sig) + 2.0 * G * deviator(deps);
    const Real J2 = 0.5 * contract(s_trial, s_trial);
    const Real q_trial = std::sqrt(3.0 * J2);
    if (p_trial <= p_.tension_cutoff) {  // the apex, as in substep
      finish(k, p_.tension_cutoff * I, e, state[k][1] + q_trial / (3.0 * G));
      continue;
    }
    Real s3 = 0.0;
    if (J2 > 1e-300)
      s3 = std::clamp(1.5 * std::sqrt(3.0) * to_matrix(s_trial).determinant() / (J2 * std::sqrt(J2)),
                      -1.0, 1.0);
    pending[n_pending++] = {k, s_trial, p_trial, q_trial, s3, G, K * p_.dilatancy_constant,
                            e, state[k][1], p_trial, 0.0, 0};
  }
  constexpr int kNewtonIterations = 12;  // as in substep
  const Real kp = p_.hardening_constant;
  while (n_pending > 0) {
    int kept = 0;
    for (int first = 0; first < n_pending; first += kLanes) {
      const int lanes = std::min(kLanes, n_pending - first);
      std::array<Real, kLanes> p, e, s3;
      for (int l = 0; l < kLanes; ++l) {  // short groups repeat their first point
        const Solve& v = pending[first + (l < lanes ? l : 0)];
        p[l] = v.p;
        e[l] = v.e;
        s3[l] = v.s3;
      }
      std::array<Radial, kLanes> radial_of;
      radial_lanes(p.data(), e.data(), s3.data(), radial_of.data());
      for (int l = 0; l < lanes; ++l) {
        Solve v = pending[first + l];
        const Radial& r = radial_of[l];
        const Real q = v.q_trial - 3.0 * v.G * v.dl;
        const Real kappa = v.eps_d + v.dl, kk = kp + kappa;
        const Real chi = kappa / kk, dchi = kp / (kk * kk);
        const Real r2 = q - r.m_peak * chi * v.p;
        const Real tol_f = p_.yield_tolerance * r.pe;
        if (v.iteration == 0 && r2 <= tol_f) {  // elastic
          finish(v.point, v.s_trial + v.p_trial * I, v.e, v.eps_d);
          continue;
        }
        const Real eta = q / r.pe;
        const Real r1 = v.p - v.p_trial + v.dl * v.KA * (r.m_pt - eta);
        if (std::abs(r2) <= tol_f && std::abs(r1) <= 1e-10 * r.pe) {
          finish(v.point, v.s_trial * (q / v.q_trial) + v.p * I, v.e, kappa);
          continue;
        }
        const Real deta_dp = (v.p > p_.min_pressure) ? -eta / r.pe : 0.0;
        const Real j11 = 1.0 + v.dl * v.KA * (r.dm_pt_dp - deta_dp);
        const Real j12 = v.KA * (r.m_pt - eta) + v.dl * v.KA * 3.0 * v.G / r.pe;
        const Real j21 = -chi * (r.m_peak + v.p * r.dm_peak_dp);
        const Real j22 = -3.0 * v.G - r.m_peak * v.p * dchi;
        const Real det = j11 * j22 - j12 * j21;
        if (!(std::abs(det) > 0.0)) {
          by_point[v.point] = true;
          continue;
        }
        v.p += (j12 * r2 - j22 * r1) / det;
        v.dl += (j21 * r1 - j11 * r2) / det;
        if (v.p <= p_.tension_cutoff) {  // the apex
          finish(v.point, p_.tension_cutoff * I, v.e, v.eps_d + v.q_trial / (3.0 * v.G));
          continue;
        }
        if (!(v.dl >= 0.0) || !(v.q_trial - 3.0 * v.G * v.dl >= 0.0) ||
            ++v.iteration == kNewtonIterations) {
          by_point[v.point] = true;
          continue;
        }
        pending[kept++] = v;  // kept <= first + l: the slot is already read
      }
    }
    n_pending = kept;
  }
  for (std::ptrdiff_t k = 0; k < n; ++k)
    if (by_point[k]) update_point(stress[k], strain_increment[k], state[k]);
}

}  // namespace sphsand
