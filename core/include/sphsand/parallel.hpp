// The one place that owns the parallel loop. Physics code says what happens to particle i and
// hands that to for_each_particle; no other file of the engine carries an OpenMP pragma.
// Loops are gather style (each i writes only its own outputs), so the results do not depend on
// the number of threads. Reductions that need a sum are done serially in index order by the
// caller (or through reduce_max, which is order independent).
#pragma once

#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sphsand {

/// Below this many items a loop runs serially: the fork/join costs more than the work.
constexpr std::ptrdiff_t kSerialThreshold = 2048;

template <class F>
inline void for_each_particle(std::ptrdiff_t begin, std::ptrdiff_t end, F&& f) {
#ifdef _OPENMP
  if (end - begin >= kSerialThreshold) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = begin; i < end; ++i) f(i);
    return;
  }
#endif
  for (std::ptrdiff_t i = begin; i < end; ++i) f(i);
}

/// max over i of f(i) (order independent, so thread-count independent); returns init if empty.
template <class F>
inline double reduce_max(std::ptrdiff_t begin, std::ptrdiff_t end, double init, F&& f) {
  double result = init;
#ifdef _OPENMP
  if (end - begin >= kSerialThreshold) {
#pragma omp parallel for schedule(static) reduction(max : result)
    for (std::ptrdiff_t i = begin; i < end; ++i) {
      const double v = f(i);
      if (v > result) result = v;
    }
    return result;
  }
#endif
  for (std::ptrdiff_t i = begin; i < end; ++i) {
    const double v = f(i);
    if (v > result) result = v;
  }
  return result;
}

inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

inline void set_threads(int n) {
#ifdef _OPENMP
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

}  // namespace sphsand
