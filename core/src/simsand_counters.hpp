// Counters of SIMSAND's stress-update paths, for the profile of long time steps
// (benchmarks/count_returns.py): compiled in only with the CMake option SPHSAND_RETURN_COUNTERS
// (a build for measurement, never a release: each count is an increment in the inner loops).
// Without it every SIMSAND_COUNT(...) is nothing. Per thread, summed when read.
#pragma once

#ifdef SPHSAND_RETURN_COUNTERS
#include <algorithm>
#include <array>
#include <mutex>
#include <vector>

namespace sphsand::simsand_counters {

enum Counter : int {
  points,                  ///< point updates entering the block update
  by_point_large,          ///< handed to update_point: more than the lanes' sub-steps (or NaN)
  by_point_failed,         ///< handed to update_point: a lane's Newton solve failed (too fine for the lanes)
  lane_finer_levels,       ///< a lane's Newton solve failed: the point again, four times finer, in the lanes
  substeps,                ///< sub-steps begun in the lanes
  substep_apex,            ///< of them: the trial in tension (the apex at once)
  substep_elastic,         ///< of them: elastic (done at the first evaluation)
  substep_plastic,         ///< of them: a Newton return to the end
  newton_evaluations,      ///< strength evaluations of the plastic sub-steps' solves
  newton_to_apex,          ///< plastic solves whose iterate headed into tension
  largest_normal,          ///< points whose increment's largest component is a normal one
  largest_shear,           ///< ... a shear one
  point_updates,           ///< update_point calls (the fallback path)
  point_substep_levels,    ///< its levels beyond the first (finer sub-steps after a failure)
  point_last_resort,       ///< its radial projections after every level failed
  cutting_plane_calls,     ///< sub-steps taken by the cutting plane
  cutting_plane_failures,  ///< of them failed
  kCount
};
constexpr int kHistogram = 16;  ///< n_sub = 1 .. 15, and 16 or more; evaluations 1 .. 15, 16+

struct Block {
  std::array<long, kCount> count{};
  std::array<long, kHistogram> substeps_per_point{}, evaluations_per_solve{};
};

inline std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
inline std::vector<Block*>& registry() {
  static std::vector<Block*> blocks;
  return blocks;
}
inline Block& local() {
  thread_local Block* block = [] {
    auto* b = new Block();  // lives to the end of the process: its thread's counts stay readable
    std::lock_guard<std::mutex> lock(registry_mutex());
    registry().push_back(b);
    return b;
  }();
  return *block;
}
inline void add(Counter c, long n = 1) { local().count[c] += n; }
inline void histogram(std::array<long, kHistogram> Block::*which, int value) {
  (local().*which)[std::min(std::max(value, 1), kHistogram) - 1] += 1;
}
inline Block total() {
  Block out;
  std::lock_guard<std::mutex> lock(registry_mutex());
  for (const Block* b : registry()) {
    for (int k = 0; k < kCount; ++k) out.count[k] += b->count[k];
    for (int k = 0; k < kHistogram; ++k) {
      out.substeps_per_point[k] += b->substeps_per_point[k];
      out.evaluations_per_solve[k] += b->evaluations_per_solve[k];
    }
  }
  return out;
}
inline void reset() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  for (Block* b : registry()) *b = Block();
}

}  // namespace sphsand::simsand_counters

#define SIMSAND_COUNT(...) ::sphsand::simsand_counters::add(::sphsand::simsand_counters::__VA_ARGS__)
#define SIMSAND_HISTOGRAM(which, value) \
  ::sphsand::simsand_counters::histogram(&::sphsand::simsand_counters::Block::which, (value))
#else
#define SIMSAND_COUNT(...) ((void)0)
#define SIMSAND_HISTOGRAM(which, value) ((void)0)
#endif
