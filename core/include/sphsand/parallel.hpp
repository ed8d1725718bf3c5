// The one place that owns the parallel loop. Physics code says what happens to particle i and
// hands that to for_each_particle; no other file of the engine carries an OpenMP pragma.
// Loops are gather style (each i writes only its own outputs), so the results do not depend on
// the number of threads. Reductions go through reduce_sums (fixed chunks summed in order),
// reduce_max and find_first (order independent), which keep that property.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <vector>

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

/// f(first, last, k) for the parts k = 0 .. parts - 1 of [0, n), contiguous and of equal length,
/// the parts shared among the threads: the same parts whatever the number of threads. For
/// loops whose parts collect output of unknown length in buffers of their own (indexed by k),
/// which the caller then places in part order (the candidate search of the neighbour list).
template <class F>
inline void for_each_part(std::ptrdiff_t n, int parts, F&& f) {
  auto bound = [&](int k) { return static_cast<std::ptrdiff_t>(static_cast<long long>(n) * k / parts); };
#ifdef _OPENMP
  if (n >= kSerialThreshold && parts > 1) {
#pragma omp parallel for schedule(static, 1)
    for (int k = 0; k < parts; ++k) f(bound(k), bound(k + 1), k);
    return;
  }
#endif
  for (int k = 0; k < parts; ++k) f(bound(k), bound(k + 1), k);
}

/// f(i) for i in [0, n), one contiguous range per thread whose boundaries split the work given
/// by a prefix sum (work[i] = prefix[i + 1] - prefix[i], e.g. a row's neighbour candidates)
/// equally. Each item writes only its own outputs: the results do not depend on the split.
template <class Index, class F>
inline void for_each_by_work(std::ptrdiff_t n, const Index* prefix, F&& f) {
#ifdef _OPENMP
  if (n >= kSerialThreshold && omp_get_max_threads() > 1) {
#pragma omp parallel
    {
      const int threads = omp_get_num_threads(), t = omp_get_thread_num();
      auto boundary = [&](int k) -> std::ptrdiff_t {
        if (k <= 0) return 0;
        if (k >= threads) return n;
        const double target = static_cast<double>(prefix[n] - prefix[0]) * k / threads + prefix[0];
        return std::lower_bound(prefix, prefix + n, target,
                                [](Index a, double b) { return static_cast<double>(a) < b; }) - prefix;
      };
      const std::ptrdiff_t first = boundary(t), last = boundary(t + 1);
      for (std::ptrdiff_t i = first; i < last; ++i) f(i);
    }
    return;
  }
#endif
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
}

/// Items per block of a BalancedRanges loop: the unit of its cost measurement and partition.
constexpr std::ptrdiff_t kBalanceBlock = 128;

/// A loop whose cost varies from item to item (the constitutive update: an elastic point costs
/// one yield test, a plastic one a Newton return, and plastic points cluster in space), run as
/// one contiguous range of items per thread whose boundaries balance the cost each block of
/// kBalanceBlock items took in the previous call (equal ranges the first time). Contiguous
/// ranges keep a particle's rows with the thread that the static loops give them (under a
/// dynamic schedule they moved between the cores' caches, docs/performance.md). Each item
/// still writes only its own outputs, so the results do not depend on the partition or on the
/// number of threads. The object holds the costs
/// between calls: one per loop, owned by the caller, used by one loop at a time.
class BalancedRanges {
 public:
  /// g(a, z) does items [a, z), at most kBalanceBlock of them: a block at a time, so that a
  /// model can interleave the work of several items (Simsand::update_block).
  template <class G>
  void run_blocks(std::ptrdiff_t begin, std::ptrdiff_t end, G&& g) {
    const std::ptrdiff_t n = end - begin;
#ifdef _OPENMP
    if (n >= kSerialThreshold && omp_get_max_threads() > 1) {
      const std::ptrdiff_t blocks = (n + kBalanceBlock - 1) / kBalanceBlock;
      if (static_cast<std::ptrdiff_t>(cost_.size()) != blocks) cost_.assign(blocks, 1.0);
      prefix_.resize(blocks + 1);
      prefix_[0] = 0.0;
      for (std::ptrdiff_t b = 0; b < blocks; ++b) prefix_[b + 1] = prefix_[b] + cost_[b];
#pragma omp parallel
      {
        const int threads = omp_get_num_threads(), t = omp_get_thread_num();
        const std::ptrdiff_t first = boundary(t, threads, blocks), last = boundary(t + 1, threads, blocks);
        for (std::ptrdiff_t b = first; b < last; ++b) {
          const auto start = std::chrono::steady_clock::now();
          const std::ptrdiff_t a = begin + b * kBalanceBlock, z = std::min(end, a + kBalanceBlock);
          g(a, z);
          cost_[b] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
      }
      return;
    }
#endif
    for (std::ptrdiff_t a = begin; a < end; a += kBalanceBlock) g(a, std::min(end, a + kBalanceBlock));
  }

 private:
  /// The first block of thread t: where the cumulative cost passes t / threads of the total.
  std::ptrdiff_t boundary(int t, int threads, std::ptrdiff_t blocks) const {
    if (t <= 0) return 0;
    if (t >= threads) return blocks;
    const double target = prefix_[blocks] * t / threads;
    return std::lower_bound(prefix_.begin(), prefix_.end(), target) - prefix_.begin();
  }
  std::vector<double> cost_;    ///< seconds per block in the last call
  std::vector<double> prefix_;  ///< cumulative cost, blocks + 1
};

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

/// Chunk size of reduce_sums: fixed, so the partial sums, and the order in which they are
/// added, do not depend on the number of threads.
constexpr std::ptrdiff_t kSumChunk = 1024;

/// K sums over i of the terms f(i, acc) adds to acc (an std::array<double, K>), summed in
/// fixed chunks of kSumChunk items and then over the chunks in order: the same result, to the
/// last bit, on any number of threads.
template <int K, class F>
inline std::array<double, K> reduce_sums(std::ptrdiff_t begin, std::ptrdiff_t end, F&& f) {
  const std::ptrdiff_t n = end > begin ? end - begin : 0;
  const std::ptrdiff_t chunks = (n + kSumChunk - 1) / kSumChunk;
  std::vector<std::array<double, K>> partial(chunks);
  auto chunk_sum = [&](std::ptrdiff_t c) {
    std::array<double, K> acc{};
    const std::ptrdiff_t a = begin + c * kSumChunk, b = std::min(end, a + kSumChunk);
    for (std::ptrdiff_t i = a; i < b; ++i) f(i, acc);
    partial[c] = acc;
  };
#ifdef _OPENMP
  if (n >= kSerialThreshold) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t c = 0; c < chunks; ++c) chunk_sum(c);
  } else {
    for (std::ptrdiff_t c = 0; c < chunks; ++c) chunk_sum(c);
  }
#else
  for (std::ptrdiff_t c = 0; c < chunks; ++c) chunk_sum(c);
#endif
  std::array<double, K> total{};
  for (const auto& acc : partial)
    for (int k = 0; k < K; ++k) total[k] += acc[k];
  return total;
}

/// The smallest i in [begin, end) with bad(i), or end (order independent).
template <class F>
inline std::ptrdiff_t find_first(std::ptrdiff_t begin, std::ptrdiff_t end, F&& bad) {
  std::ptrdiff_t first = end;
#ifdef _OPENMP
  if (end - begin >= kSerialThreshold) {
#pragma omp parallel for schedule(static) reduction(min : first)
    for (std::ptrdiff_t i = begin; i < end; ++i)
      if (i < first && bad(i)) first = i;
    return first;
  }
#endif
  for (std::ptrdiff_t i = begin; i < end; ++i)
    if (bad(i)) return i;
  return first;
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
