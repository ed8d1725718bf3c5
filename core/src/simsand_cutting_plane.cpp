// SIMSAND stress integration, the fallback of the Newton return (simsand_return.cpp): the
// cutting plane (Ortiz & Simo 1986) from the elastic trial, refined to the
// backward-Euler point by a fixed point on the flow direction with a scalar Newton solve for
// dlambda. Slower (about 7 yield evaluations a plastic point, each with the stress invariants),
// but it takes the points where the Newton solve on (p', dlambda) does not converge cleanly:
// returns whose Newton step would cross the hydrostatic axis, or that need over 12 iterations.
#include <algorithm>
#include <cmath>

#include "sphsand/models/simsand.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

bool Simsand::substep_cutting_plane(Voigt6& sig, const Voigt6& deps, Real& e, Real& eps_d) const {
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

}  // namespace sphsand
