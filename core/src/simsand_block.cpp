// SIMSAND's stress update for a block of points (the engine's stress step hands over
// kBalanceBlock particles at a time, model.hpp). The return is the one of Simsand::substep:
// the resumable Newton solve of simsand_newton.hpp (elastic trial, then backward Euler on
// (p', dlambda)). One evaluation of M_p and M_pt is a chain of dependent exp, log, sqrt and
// division latencies (about 300 cycles) that keeps a core mostly idle; here the block's pending
// solves are evaluated kLanes at a time, so the independent chains of several points overlap in
// the pipeline. Each point goes through exactly the arithmetic of update_point, so the result
// is the same to the last bit. A point that needs sub-steps, or whose Newton solve hands over
// to the cutting plane, is done by update_point itself (rare).
#include <algorithm>
#include <array>
#include <cmath>

#include "sphsand/models/simsand.hpp"
#include "sphsand/tensor.hpp"
#include "simsand_newton.hpp"

namespace sphsand {

namespace {
constexpr int kLanes = 4;
}  // namespace

void Simsand::update_block(std::ptrdiff_t n, Voigt6* stress, const Voigt6* strain_increment,
                           State* state) const {
  if (n > kBalanceBlock) {  // the work arrays below hold one block
    update_block(kBalanceBlock, stress, strain_increment, state);
    update_block(n - kBalanceBlock, stress + kBalanceBlock, strain_increment + kBalanceBlock,
                 state + kBalanceBlock);
    return;
  }
  std::array<NewtonReturn, kBalanceBlock> pending;
  std::array<std::ptrdiff_t, kBalanceBlock> point_of;
  std::array<bool, kBalanceBlock> by_point{};  // sub-steps or the fallback: update_point
  int n_pending = 0;
  auto finish = [&](std::ptrdiff_t k, const Voigt6& sig, Real e, Real eps_d) {
    stress[k] = -sig;  // back to the engine's convention, as update_point does
    state[k][0] = e;
    state[k][1] = eps_d;
  };
  for (std::ptrdiff_t k = 0; k < n; ++k) {  // the trial states (one sub-step: update_point's n_sub = 1)
    const Voigt6 deps = -strain_increment[k];
    if (deps.cwiseAbs().maxCoeff() > p_.max_substep_strain) {
      by_point[k] = true;
      continue;
    }
    NewtonReturn& r = pending[n_pending];
    Voigt6 sig_out;
    Real eps_d_out;
    if (begin_return(r, -stress[k], deps, state[k][0], state[k][1], sig_out, eps_d_out)) {
      finish(k, sig_out, r.void_ratio, eps_d_out);  // the apex
      continue;
    }
    point_of[n_pending++] = k;
  }
  while (n_pending > 0) {
    int kept = 0;
    for (int first = 0; first < n_pending; first += kLanes) {
      const int lanes = std::min(kLanes, n_pending - first);
      std::array<Real, kLanes> p, e, s3;
      for (int l = 0; l < kLanes; ++l) {  // short groups repeat their first point
        const NewtonReturn& r = pending[first + (l < lanes ? l : 0)];
        p[l] = r.p;
        e[l] = r.void_ratio;
        s3[l] = r.s3;
      }
      std::array<Radial, kLanes> strengths;
      radial_stages<kLanes, true>(p.data(), e.data(), s3.data(), strengths.data());
      for (int l = 0; l < lanes; ++l) {
        NewtonReturn& r = pending[first + l];
        const std::ptrdiff_t k = point_of[first + l];
        Voigt6 sig_out;
        Real eps_d_out;
        switch (advance(r, strengths[l], true, sig_out, eps_d_out)) {
          case ReturnStep::done:
            finish(k, sig_out, r.void_ratio, eps_d_out);
            break;
          case ReturnStep::failed:
            by_point[k] = true;
            break;
          case ReturnStep::pending:  // slot kept <= first + l: already read
            if (kept != first + l) pending[kept] = r;
            point_of[kept++] = k;
            break;
        }
      }
    }
    n_pending = kept;
  }
  for (std::ptrdiff_t k = 0; k < n; ++k)
    if (by_point[k]) update_point(stress[k], strain_increment[k], state[k]);
}

}  // namespace sphsand
