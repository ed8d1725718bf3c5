// SIMSAND's stress update for a block of points (the engine's stress step hands over
// kBalanceBlock particles at a time, model.hpp). The return is the one of Simsand::substep:
// the resumable Newton solve of simsand_newton.hpp (elastic trial, then backward Euler on
// (p', dlambda)). One evaluation of M_p and M_pt is a chain of dependent exp, log, sqrt and
// division latencies (about 300 cycles) that keeps a core mostly idle; here the block's pending
// solves are evaluated kLanes at a time, so the independent chains of several points overlap in
// the pipeline. A point whose increment exceeds max_substep_strain goes through its
// n_sub = ceil(largest component / max_substep_strain) sub-steps in the lanes too, one solve
// after the other (in a collapse at cfl 0.8, a quarter of the point updates), and a point whose
// Newton solve fails starts again from its inputs at four times finer sub-steps, still in the
// lanes (about one point in a hundred at cfl 0.8). Each point goes through exactly the
// arithmetic of update_point, so the result is the same to the last bit. A point that needs
// more than kMaxLaneSubsteps sub-steps, or the finest level (where the cutting plane may take
// a sub-step), is done by update_point_from at that level (rare).
#include <algorithm>
#include <array>
#include <cmath>

#include "sphsand/models/simsand.hpp"
#include "sphsand/tensor.hpp"
#include "simsand_counters.hpp"
#include "simsand_newton.hpp"

namespace sphsand {

namespace {
constexpr int kLanes = 4;
constexpr int kMaxLaneSubsteps = 64;  // beyond: update_point (a pathological increment)
}  // namespace

void Simsand::update_block(std::ptrdiff_t n, Voigt6* stress, const Voigt6* strain_increment,
                           State* state) const {
  if (n > kBalanceBlock) {  // the work arrays below hold one block
    update_block(kBalanceBlock, stress, strain_increment, state);
    update_block(n - kBalanceBlock, stress + kBalanceBlock, strain_increment + kBalanceBlock,
                 state + kBalanceBlock);
    return;
  }
  // a point's way through its sub-steps, by its row in the block: the sub-steps after the
  // current one, the sub-step's increment and the state at the current one's start
  // (compression positive), and the level of sub-steps (0: the increment's own, each next one
  // kSubstepRefinement times finer) with its count
  struct SubSteps {
    int remaining;
    Voigt6 deps, sig;
    Real e, eps_d;
    int level, n_sub;
  };
  std::array<NewtonReturn, kBalanceBlock> pending;
  std::array<SubSteps, kBalanceBlock> progress;
  std::array<std::ptrdiff_t, kBalanceBlock> point_of;
  // the level from which update_point_from takes the point (too many sub-steps for the lanes,
  // or the finest level), -1: done in the lanes
  std::array<int, kBalanceBlock> by_point_from;
  by_point_from.fill(-1);
  int n_pending = 0;
  auto finish = [&](std::ptrdiff_t k, const Voigt6& sig, Real e, Real eps_d) {
    stress[k] = -sig;  // back to the engine's convention, as update_point does
    state[k][0] = e;
    state[k][1] = eps_d;
  };
  // from the state in `ss`, the next sub-steps until one has a return to solve (true, its trial
  // in r) or the last one is done (false: the point is finished, its state in ss); a sub-step
  // whose trial is in tension goes to the apex at once, as in Simsand::substep
  auto next_substep = [&](NewtonReturn& r, SubSteps& ss) {
    while (ss.remaining > 0) {
      --ss.remaining;
      Voigt6 sig_out;
      Real eps_d_out;
      SIMSAND_COUNT(substeps);
      if (!begin_return(r, ss.sig, ss.deps, ss.e, ss.eps_d, sig_out, eps_d_out)) return true;
      SIMSAND_COUNT(substep_apex);
      ss.sig = sig_out;
      ss.e = r.void_ratio;
      ss.eps_d = eps_d_out;
    }
    return false;
  };
  // the point's sub-steps at `level` from its inputs, up to the first trial with a return to
  // solve (true, in r) or to its end (false: the point is finished)
  auto start_level = [&](NewtonReturn& r, std::ptrdiff_t k, int level, int n_sub) {
    SubSteps& ss = progress[k];
    ss.level = level;
    ss.n_sub = n_sub;
    ss.remaining = n_sub;
    ss.deps = (-strain_increment[k]) / n_sub;  // update_point's deps / n_sub: exact for n_sub = 1
    ss.sig = -stress[k];
    ss.e = state[k][0];
    ss.eps_d = state[k][1];
    if (next_substep(r, ss)) return true;
    finish(k, ss.sig, ss.e, ss.eps_d);  // every sub-step at the apex
    return false;
  };
  for (std::ptrdiff_t k = 0; k < n; ++k) {  // the first sub-steps' trial states
    const Voigt6 deps = -strain_increment[k];
    const Real largest = deps.cwiseAbs().maxCoeff();
#ifdef SPHSAND_RETURN_COUNTERS
    SIMSAND_COUNT(points);
    Eigen::Index largest_at = 0;
    deps.cwiseAbs().maxCoeff(&largest_at);
    if (largest_at < 3) SIMSAND_COUNT(largest_normal);
    else SIMSAND_COUNT(largest_shear);
#endif
    // more than kMaxLaneSubsteps sub-steps, or a NaN increment (it fails the test): update_point
    if (!(largest <= kMaxLaneSubsteps * p_.max_substep_strain)) {
      SIMSAND_COUNT(by_point_large);
      by_point_from[k] = 0;
      continue;
    }
    const int n_sub = substep_count(largest);
    SIMSAND_HISTOGRAM(substeps_per_point, n_sub);
    if (start_level(pending[n_pending], k, 0, n_sub)) point_of[n_pending++] = k;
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
        ReturnStep step = advance(r, strengths[l], true, sig_out, eps_d_out);
        if (step == ReturnStep::done) {  // the sub-step is done: the point, or its next one
          SubSteps& ss = progress[k];
          if (ss.remaining == 0) {
            finish(k, sig_out, r.void_ratio, eps_d_out);
            continue;
          }
          ss.sig = sig_out;
          ss.e = r.void_ratio;
          ss.eps_d = eps_d_out;
          if (!next_substep(r, ss)) {
            finish(k, ss.sig, ss.e, ss.eps_d);
            continue;
          }
          step = ReturnStep::pending;
        }
        if (step == ReturnStep::failed) {  // again from the point's inputs, four times finer
          const SubSteps& ss = progress[k];
          const int level = ss.level + 1, n_sub = kSubstepRefinement * ss.n_sub;
          if (level == kSubstepLevels - 1 || n_sub > kMaxLaneSubsteps) {
            SIMSAND_COUNT(by_point_failed);
            by_point_from[k] = level;
            continue;
          }
          SIMSAND_COUNT(lane_finer_levels);
          if (!start_level(r, k, level, n_sub)) continue;
        }
        if (kept != first + l) pending[kept] = r;  // slot kept <= first + l: already read
        point_of[kept++] = k;
      }
    }
    n_pending = kept;
  }
  for (std::ptrdiff_t k = 0; k < n; ++k)
    if (by_point_from[k] >= 0) update_point_from(by_point_from[k], stress[k], strain_increment[k], state[k]);
}

}  // namespace sphsand
