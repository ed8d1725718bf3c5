// Neighbour search in O(N), in two layers:
//  - a Verlet list (Verlet 1967; the "skin" of molecular dynamics): a uniform cell grid of cell
//    size support + skin, binned by a counting sort, gives every particle its candidates within
//    support + skin. It is rebuilt only when some particle has moved more than skin / 2 since
//    the last build (then no pair can have come within the support unseen), when the set of
//    active particles changes, or when the material is re-sorted by cell;
//  - every step, the pair list of the step is filtered from the candidates (r < support) with
//    the pair data cached (j and W'(r)/r; W_ij only for the rows that use it), so every later
//    pass reuses it. x_i - x_j is not stored: the passes form it from the positions, which fit
//    in cache, while the pair arrays do not (at 10k particles 36 bytes a candidate were 10 MB
//    written a step, and the filter was bound by memory bandwidth on two threads).
//
// Who sees whom: a material particle sees every active particle within the support (material
// and wall dummies); a wall dummy sees only material particles (it is filled from them).
// Each particle's candidates, and so its pairs, are in ascending j: the pair list of a step is
// the same, in the same order, whatever the skin and whenever the candidates were built, so
// the results do not depend on the skin, on a restart, or on the number of threads.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sphsand/kernels.hpp"
#include "sphsand/types.hpp"

namespace sphsand {

/// The pairs of one step. They sit in the slots of the candidates, so the pairs of i are
/// [begin(i), end(i)) with gaps between particles (one pass fills them, no compaction).
template <int D>
struct PairList {
  std::vector<std::int32_t> first;   ///< size n_total + 1: the candidate slots of i start here
  std::vector<std::int32_t> last;    ///< size n_total: one past the last pair of i
  std::vector<std::int32_t> j;
  std::vector<Real> w;               ///< W(|x_i - x_j|), only for the rows filter_pairs was asked for
  std::vector<Real> grad_factor;     ///< W'(r) / r: grad_i W_ij = grad_factor (x_i - x_j)
  std::size_t count = 0;             ///< number of pairs
  std::int32_t begin(std::ptrdiff_t i) const { return first[i]; }
  std::int32_t end(std::ptrdiff_t i) const { return last[i]; }
  std::size_t size() const { return count; }
  /// grad_i W_ij from the pair's x_i - x_j (formed where it is used from the positions)
  Vec<D> grad(std::int32_t k, const Vec<D>& dx) const { return grad_factor[k] * dx; }
};

template <int D>
class CellGrid {
 public:
  /// Bins the active particles (active[i] != 0) of `position` into cells of size `cell`.
  void build(const RowBlock<D>& position, const std::vector<char>& active, Real cell);

  /// Stable order of rows [begin, end) by cell index (used to re-sort the material block).
  std::vector<std::int32_t> sorted_order(std::ptrdiff_t begin, std::ptrdiff_t end) const;

  /// Candidates of every active particle within `radius` (see the header comment for who sees
  /// whom), each particle's in ascending j; `n_soil` splits material and wall rows. The cell
  /// size of the last build() must be at least `radius`. `part_buffers`: the search's scratch,
  /// kept by the caller so that its memory is reused from build to build.
  void find_candidates(const RowBlock<D>& position, const std::vector<char>& active,
                       std::ptrdiff_t n_soil, Real radius, std::vector<std::int32_t>& offset,
                       std::vector<std::int32_t>& j,
                       std::vector<std::vector<std::int32_t>>& part_buffers) const;

  std::ptrdiff_t cell_of(std::ptrdiff_t i) const { return cell_index_[i]; }

 private:
  template <class Visit>
  void visit_neighbours(const RowBlock<D>& position, std::ptrdiff_t i, Real radius2,
                        Visit&& visit) const;

  Real cell_ = 1.0;
  Vec<D> lower_ = Vec<D>::Zero();
  std::array<std::int64_t, 3> dims_{1, 1, 1};
  std::vector<std::int64_t> cell_index_;   ///< per particle, -1 when inactive
  std::vector<std::int32_t> cell_start_;   ///< per cell + 1
  std::vector<std::int32_t> cell_items_;   ///< particle rows, by cell then by row
};

/// The candidate (Verlet) list and its validity test; see the header comment.
template <int D>
class VerletList {
 public:
  /// `support`: kernel support radius 2h; `skin`: extra radius of the candidates (m, >= 0).
  void configure(Real support, Real skin) {
    support_ = support;
    skin_ = skin;
    valid_ = false;
  }
  Real cell_size() const { return support_ + skin_; }
  /// True when the candidates may miss a pair within the support (see the header comment).
  bool stale(const RowBlock<D>& position, const std::vector<char>& active) const;
  /// Rebuilds the candidates from `grid`, which must have been built from `position` with
  /// cell_size() cells, and remembers the positions and the active set.
  void rebuild(const CellGrid<D>& grid, const RowBlock<D>& position,
               const std::vector<char>& active, std::ptrdiff_t n_soil);
  void invalidate() { valid_ = false; }
  /// The pairs within the support, in candidate order, with the pair data of `kernel`; the
  /// kernel values W_ij for the rows from `values_from` on (the rows that use them).
  template <class Kernel>
  void filter_pairs(const RowBlock<D>& position, const std::vector<char>& active,
                    const Kernel& kernel, std::ptrdiff_t values_from, PairList<D>& pairs) const;
  long builds() const { return builds_; }
  std::size_t size() const { return j_.size(); }

 private:
  Real support_ = 0, skin_ = 0;
  bool valid_ = false;
  long builds_ = 0;
  std::vector<std::int32_t> offset_, j_;
  std::vector<std::vector<std::int32_t>> part_buffers_;  ///< the candidate search's scratch
  RowBlock<D> reference_;          ///< positions at the last build
  std::vector<char> active_;       ///< the active set at the last build
};

}  // namespace sphsand
