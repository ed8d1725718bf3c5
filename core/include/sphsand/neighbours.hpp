// Neighbour search in O(N): a uniform cell grid of cell size = kernel support (2h), rebuilt every
// step by a counting sort, and a compressed neighbour list that caches the pair data of the step
// (j, W_ij, grad_i W_ij, x_i - x_j) so that every later pass of the step reuses it.
//
// Who sees whom: a material particle sees every active particle within the support (material
// and wall dummies); a wall dummy sees only material particles (it is filled from them).
// The list order is fixed by (cell, index), so every loop over it is deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sphsand/kernels.hpp"
#include "sphsand/types.hpp"

namespace sphsand {

template <int D>
struct PairList {
  std::vector<std::int32_t> offset;  ///< size n_total + 1; pairs of i are [offset[i], offset[i+1])
  std::vector<std::int32_t> j;
  std::vector<Real> w;               ///< W(|x_i - x_j|)
  std::vector<Vec<D>> grad;          ///< grad_i W_ij = W'(r) (x_i - x_j) / r
  std::vector<Vec<D>> dx;            ///< x_i - x_j
  std::size_t size() const { return j.size(); }
};

template <int D>
class CellGrid {
 public:
  /// Bins the active particles (active[i] != 0) of `position` into cells of size `cell`.
  void build(const RowBlock<D>& position, const std::vector<char>& active, Real cell);

  /// Stable order of rows [begin, end) by cell index (used to re-sort the material block).
  std::vector<std::int32_t> sorted_order(std::ptrdiff_t begin, std::ptrdiff_t end) const;

  /// Fills `pairs` for every particle (see the header comment for who sees whom), with the
  /// pair data computed by `kernel`. `n_soil` splits material and wall rows.
  template <class Kernel>
  void find_pairs(const RowBlock<D>& position, const std::vector<char>& active,
                  std::ptrdiff_t n_soil, const Kernel& kernel, PairList<D>& pairs) const;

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

}  // namespace sphsand
