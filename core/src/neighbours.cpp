// Cell grid and neighbour list (see neighbours.hpp).
#include "sphsand/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sphsand/parallel.hpp"

namespace sphsand {

template <int D>
void CellGrid<D>::build(const RowBlock<D>& position, const std::vector<char>& active, Real cell) {
  const std::ptrdiff_t n = position.rows();
  cell_ = cell;
  Vec<D> lo = Vec<D>::Constant(1e300), hi = Vec<D>::Constant(-1e300);
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    for (int d = 0; d < D; ++d) {
      lo[d] = std::min(lo[d], position(i, d));
      hi[d] = std::max(hi[d], position(i, d));
    }
  }
  if (lo[0] > hi[0]) lo = hi = Vec<D>::Zero();
  lower_ = lo;
  std::int64_t n_cells = 1;
  for (int d = 0; d < 3; ++d) dims_[d] = 1;
  for (int d = 0; d < D; ++d) {
    dims_[d] = static_cast<std::int64_t>(std::floor((hi[d] - lo[d]) / cell)) + 1;
    n_cells *= dims_[d];
  }
  if (n_cells > 400000000) throw std::runtime_error("neighbour grid too large: particles spread too far");
  cell_index_.assign(n, -1);
  std::vector<std::int32_t> count(n_cells + 1, 0);
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    std::int64_t c = 0, stride = 1;
    for (int d = 0; d < D; ++d) {
      std::int64_t k = static_cast<std::int64_t>((position(i, d) - lo[d]) / cell);
      k = std::min<std::int64_t>(std::max<std::int64_t>(k, 0), dims_[d] - 1);
      c += k * stride;
      stride *= dims_[d];
    }
    cell_index_[i] = c;
    ++count[c + 1];
  }
  for (std::int64_t c = 0; c < n_cells; ++c) count[c + 1] += count[c];
  cell_start_ = count;
  cell_items_.assign(count[n_cells], 0);
  std::vector<std::int32_t> fill(count.begin(), count.end() - 1);
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (cell_index_[i] >= 0) cell_items_[fill[cell_index_[i]]++] = static_cast<std::int32_t>(i);
}

template <int D>
std::vector<std::int32_t> CellGrid<D>::sorted_order(std::ptrdiff_t begin, std::ptrdiff_t end) const {
  std::vector<std::int32_t> order(end - begin);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    return cell_index_[begin + a] < cell_index_[begin + b];
  });
  return order;
}

template <int D>
template <class Visit>
void CellGrid<D>::visit_neighbours(const RowBlock<D>& position, std::ptrdiff_t i, Real radius2,
                                   Visit&& visit) const {
  std::int64_t k[3] = {0, 0, 0};
  std::int64_t c = cell_index_[i];
  for (int d = 0; d < D; ++d) {
    k[d] = c % dims_[d];
    c /= dims_[d];
  }
  const Real* xi = position.data() + D * i;
  const int ez = (D == 3) ? 1 : 0;
  for (int dz = -ez; dz <= ez; ++dz) {
    const std::int64_t kz = k[2] + dz;
    if (kz < 0 || kz >= dims_[2]) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const std::int64_t ky = k[1] + dy;
      if (ky < 0 || ky >= dims_[1]) continue;
      const std::int64_t x0 = std::max<std::int64_t>(k[0] - 1, 0);
      const std::int64_t x1 = std::min<std::int64_t>(k[0] + 1, dims_[0] - 1);
      // cells x0..x1 of one row are contiguous in the cell index: one range of items
      const std::int64_t row = (kz * dims_[1] + ky) * dims_[0];
      const std::int32_t a = cell_start_[row + x0], b = cell_start_[row + x1 + 1];
      for (std::int32_t p = a; p < b; ++p) {
        const std::int32_t j = cell_items_[p];
        if (j == i) continue;
        const Real* xj = position.data() + D * j;
        Real r2 = 0.0;
        for (int d = 0; d < D; ++d) {
          const Real e = xi[d] - xj[d];
          r2 += e * e;
        }
        if (r2 < radius2) visit(j, r2);
      }
    }
  }
}

template <int D>
void CellGrid<D>::find_candidates(const RowBlock<D>& position, const std::vector<char>& active,
                                  std::ptrdiff_t n_soil, Real radius,
                                  std::vector<std::int32_t>& offset, std::vector<std::int32_t>& j,
                                  std::vector<std::vector<std::int32_t>>& part_buffers) const {
  const std::ptrdiff_t n = position.rows();
  if (radius > cell_ * (1 + 1e-12)) throw std::logic_error("cell size smaller than the search radius");
  const Real radius2 = radius * radius;
  offset.assign(n + 1, 0);
  // one pass over the cells: each part of the rows collects its rows' candidates (each row's
  // sorted) in a buffer of its own, then the buffers are placed in row order
  const int parts = max_threads();
  part_buffers.resize(parts);
  for_each_part(n, parts, [&](std::ptrdiff_t first, std::ptrdiff_t last, int k) {
    // the buffer moved onto this thread's stack while it grows: the parts' vector headers
    // share cache lines in part_buffers, and every push_back writes its header's end pointer
    std::vector<std::int32_t> found = std::move(part_buffers[k]);
    found.clear();
    for (std::ptrdiff_t i = first; i < last; ++i) {
      if (!active[i]) continue;
      const std::size_t start = found.size();
      const bool wall_row = i >= n_soil;
      visit_neighbours(position, i, radius2, [&](std::int32_t c, Real) {
        if (!wall_row || c < n_soil) found.push_back(c);
      });
      std::sort(found.begin() + start, found.end());
      offset[i + 1] = static_cast<std::int32_t>(found.size() - start);
    }
    part_buffers[k] = std::move(found);
  });
  // the offsets are 32-bit (the pair lists' footprint): a total beyond 2^31 - 1 is refused, not wrapped
  std::int64_t total = 0;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    total += offset[i + 1];
    if (total > std::numeric_limits<std::int32_t>::max())
      throw std::length_error("neighbour candidates: more than 2^31 - 1 pairs among " + std::to_string(n) +
                              " particles; allowed: fewer particles (a coarser spacing) or a smaller h_over_dx");
    offset[i + 1] = static_cast<std::int32_t>(total);
  }
  j.resize(offset[n]);
  for_each_part(n, parts, [&](std::ptrdiff_t first, std::ptrdiff_t, int k) {
    std::copy(part_buffers[k].begin(), part_buffers[k].end(), j.begin() + offset[first]);
  });
}

template <int D>
bool VerletList<D>::stale(const RowBlock<D>& position, const std::vector<char>& active) const {
  if (!valid_ || active != active_ || position.rows() != reference_.rows()) return true;
  // no pair can have closed in by more than twice the largest displacement since the build
  const Real largest2 = reduce_max(0, position.rows(), 0.0, [&](std::ptrdiff_t i) {
    if (!active[i]) return 0.0;
    return (position.row(i) - reference_.row(i)).squaredNorm();
  });
  return 4.0 * largest2 >= skin_ * skin_;
}

template <int D>
void VerletList<D>::rebuild(const CellGrid<D>& grid, const RowBlock<D>& position,
                            const std::vector<char>& active, std::ptrdiff_t n_soil) {
  grid.find_candidates(position, active, n_soil, cell_size(), offset_, j_, part_buffers_);
  reference_ = position;
  active_ = active;
  valid_ = true;
  ++builds_;
}

template <int D>
template <class Kernel>
void VerletList<D>::filter_pairs(const RowBlock<D>& position, const std::vector<char>& active,
                                 const Kernel& kernel, std::ptrdiff_t values_from,
                                 PairList<D>& pairs) const {
  if (!valid_) throw std::logic_error("pairs asked of an invalid neighbour list");
  const std::ptrdiff_t n = position.rows();
  if (std::abs(kernel.support() - support_) > 1e-12 * support_)
    throw std::logic_error("kernel support differs from the neighbour list's");
  const Real support2 = support_ * support_;
  pairs.first = offset_;
  pairs.last.assign(n, 0);
  const std::size_t capacity = j_.size();
  pairs.j.resize(capacity);
  pairs.w.resize(capacity);
  pairs.grad_factor.resize(capacity);
  // raw pointers copied into the loop body: the stores into the pair arrays then cannot alias
  // the candidate list or the closure for the compiler, and the addresses stay in registers
  const Real* const x_all = position.data();
  const std::int32_t* const offset_all = offset_.data();
  const std::int32_t* const candidates_all = j_.data();
  const char* const active_all = active.data();
  std::int32_t* const pair_j_all = pairs.j.data();
  Real* const pair_w_all = pairs.w.data();
  Real* const pair_grad_all = pairs.grad_factor.data();
  std::int32_t* const last_all = pairs.last.data();
  // the pairs of row i in its candidate slots; with_values: W_ij stored as well
  auto filter_row = [=](std::ptrdiff_t i, auto with_values) {
    const Real* __restrict__ x = x_all;
    const std::int32_t* __restrict__ candidates = candidates_all;
    std::int32_t* __restrict__ pair_j = pair_j_all;
    Real* __restrict__ pair_w = pair_w_all;
    Real* __restrict__ pair_grad = pair_grad_all;
    const Kernel kern = kernel;
    const Real inside2 = support2;
    std::int32_t p = offset_all[i];
    if (active_all[i]) {
      const Real* xi = x + D * i;
      const std::int32_t end = offset_all[i + 1];
      for (std::int32_t c = p; c < end; ++c) {
        const std::int32_t j = candidates[c];
        const Real* xj = x + D * j;
        Real r2 = 0.0;
        for (int d = 0; d < D; ++d) {
          const Real e = xi[d] - xj[d];
          r2 += e * e;
        }
        // written for every candidate, kept (p advanced) only inside the support: no branch
        // to mispredict; a rejected candidate's slot is overwritten by the next one (p <= c)
        pair_j[p] = j;
        Real w, factor;
        kern.value_and_gradient_factor(std::sqrt(r2), w, factor);
        pair_grad[p] = factor;
        if constexpr (decltype(with_values)::value) pair_w[p] = w;
        p += (r2 < inside2) ? 1 : 0;
      }
    }
    last_all[i] = p;
  };
  // rows split between the threads by their candidate counts (a wall row has about half a
  // material row's candidates, a free-surface row fewer, an inactive one none)
  for_each_by_work(n, offset_all, [&](std::ptrdiff_t i) {
    if (i >= values_from) filter_row(i, std::true_type{});
    else filter_row(i, std::false_type{});
  });
  std::size_t total = 0;
  for (std::ptrdiff_t i = 0; i < n; ++i) total += pairs.last[i] - offset_[i];
  pairs.count = total;
}

template class CellGrid<2>;
template class CellGrid<3>;
template class VerletList<2>;
template class VerletList<3>;
template void VerletList<2>::filter_pairs(const RowBlock<2>&, const std::vector<char>&,
                                          const WendlandC2<2>&, std::ptrdiff_t,
                                          PairList<2>&) const;
template void VerletList<2>::filter_pairs(const RowBlock<2>&, const std::vector<char>&,
                                          const CubicSpline<2>&, std::ptrdiff_t,
                                          PairList<2>&) const;
template void VerletList<3>::filter_pairs(const RowBlock<3>&, const std::vector<char>&,
                                          const WendlandC2<3>&, std::ptrdiff_t,
                                          PairList<3>&) const;
template void VerletList<3>::filter_pairs(const RowBlock<3>&, const std::vector<char>&,
                                          const CubicSpline<3>&, std::ptrdiff_t,
                                          PairList<3>&) const;

}  // namespace sphsand
