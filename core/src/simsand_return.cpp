// SIMSAND stress integration: elastic trial and the backward-Euler return as a Newton solve on
// (p', dlambda) along the radial path (the derivation is in simsand.hpp's header comment), with
// automatic sub-stepping. Soil-mechanics convention (compression positive) throughout.
#include <algorithm>
#include <cmath>

#include "sphsand/models/simsand.hpp"
#include "sphsand/tensor.hpp"
#include "simsand_counters.hpp"
#include "simsand_newton.hpp"

namespace sphsand {

Simsand::Radial Simsand::radial(Real p, Real e, Real s3, bool with_pt) const {
  Radial r{};
  if (with_pt) radial_stages<1, true>(&p, &e, &s3, &r);
  else radial_stages<1, false>(&p, &e, &s3, &r);
  return r;
}

void Simsand::add_phase_transformation(Radial& r, Real s3) const {
  const Real tan_pt = std::exp(-p_.interlocking_pt * r.log_ratio) * tan_mu_;
  set_phase_transformation(r, lode_scaled_strength(tan_pt, s3), tan_pt);
}

bool Simsand::substep(Voigt6& sig, const Voigt6& deps, Real& e, Real& eps_d, bool with_cutting_plane) const {
  NewtonReturn r;
  Voigt6 sig_out;
  Real eps_d_out;
  SIMSAND_COUNT(substeps);
  const bool apex = begin_return(r, sig, deps, e, eps_d, sig_out, eps_d_out);
  if (apex) SIMSAND_COUNT(substep_apex);
  if (!apex) {
    for (;;) {
      // M_pt only once the point is known to yield (an elastic point needs M_p alone)
      Radial m = radial(r.p, r.void_ratio, r.s3, r.iteration > 0);
      const ReturnStep step = advance(r, m, r.iteration > 0, sig_out, eps_d_out);
      if (step == ReturnStep::done) break;
      if (step == ReturnStep::failed) {
        if (!with_cutting_plane) return false;
        SIMSAND_COUNT(cutting_plane_calls);
        const bool ok = substep_cutting_plane(sig, deps, e, eps_d);
        if (!ok) SIMSAND_COUNT(cutting_plane_failures);
        return ok;
      }
    }
  }
  sig = sig_out;
  e = r.void_ratio;
  eps_d = eps_d_out;
  return true;
}

void Simsand::update_point(Voigt6& stress, const Voigt6& strain_increment, State& state) const {
  update_point_traced(stress, strain_increment, state);
}

Simsand::UpdatePath Simsand::update_point_traced(Voigt6& stress, const Voigt6& strain_increment,
                                                 State& state) const {
  return update_point_from(0, stress, strain_increment, state);
}

// A failed Newton return is taken again at four times finer sub-steps, the same backward Euler
// on smaller increments; only at the finest level does the cutting plane try, and after it the
// projection. (In a collapse at cfl 0.8 every cutting plane tried on a failed Newton return at
// the increment's own sub-steps failed as well, and the four times finer sub-steps converged.)
Simsand::UpdatePath Simsand::update_point_from(int first_level, Voigt6& stress, const Voigt6& strain_increment,
                                               State& state) const {
  SIMSAND_COUNT(point_updates);
  const Voigt6 sig0 = -stress;            // sigma' = -sigma: compression positive from here on
  const Voigt6 deps = -strain_increment;  // compression positive strain increment
  const Real largest = deps.cwiseAbs().maxCoeff();
  int n_sub = substep_count(largest);
  for (int level = 0; level < first_level; ++level) n_sub *= kSubstepRefinement;
  for (int level = first_level; level < kSubstepLevels; ++level, n_sub *= kSubstepRefinement) {
    const bool finest = level == kSubstepLevels - 1;
    Voigt6 sig = sig0;
    Real e = state[0], eps_d = state[1];
    bool ok = true;
    if (level > 0) SIMSAND_COUNT(point_substep_levels);
    for (int k = 0; k < n_sub && ok; ++k) ok = substep(sig, deps / n_sub, e, eps_d, finest);
    if (ok || finest) {
      if (!ok) {  // last resort: project radially onto the yield surface at fixed p'
        SIMSAND_COUNT(point_last_resort);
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
      return !ok ? UpdatePath::last_resort : level > 0 ? UpdatePath::sub_stepped : UpdatePath::direct;
    }
  }
  return UpdatePath::last_resort;  // not reached: the finest level returns
}

}  // namespace sphsand
