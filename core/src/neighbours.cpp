// Cell grid and neighbour list (see neighbours.hpp).
#include "sphsand/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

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
template <class Kernel>
void CellGrid<D>::find_pairs(const RowBlock<D>& position, const std::vector<char>& active,
                             std::ptrdiff_t n_soil, const Kernel& kernel, PairList<D>& pairs) const {
  const std::ptrdiff_t n = position.rows();
  const Real radius = kernel.support();
  if (radius > cell_ * (1 + 1e-12)) throw std::logic_error("cell size smaller than kernel support");
  const Real radius2 = radius * radius;
  pairs.offset.assign(n + 1, 0);
  for_each_particle(0, n, [&](std::ptrdiff_t i) {
    if (!active[i]) return;
    std::int32_t count = 0;
    const bool wall_row = i >= n_soil;
    visit_neighbours(position, i, radius2, [&](std::int32_t j, Real) {
      if (!wall_row || j < n_soil) ++count;
    });
    pairs.offset[i + 1] = count;
  });
  for (std::ptrdiff_t i = 0; i < n; ++i) pairs.offset[i + 1] += pairs.offset[i];
  const std::size_t total = pairs.offset[n];
  pairs.j.resize(total);
  pairs.w.resize(total);
  pairs.grad.resize(total);
  pairs.dx.resize(total);
  for_each_particle(0, n, [&](std::ptrdiff_t i) {
    if (!active[i]) return;
    std::int32_t p = pairs.offset[i];
    const bool wall_row = i >= n_soil;
    const Real* xi = position.data() + D * i;
    visit_neighbours(position, i, radius2, [&](std::int32_t j, Real r2) {
      if (wall_row && j >= n_soil) return;
      const Real* xj = position.data() + D * j;
      Vec<D> e;
      for (int d = 0; d < D; ++d) e[d] = xi[d] - xj[d];
      const Real r = std::sqrt(r2);
      pairs.j[p] = j;
      pairs.w[p] = kernel.value(r);
      pairs.grad[p] = (r > 0.0 ? kernel.derivative(r) / r : 0.0) * e;
      pairs.dx[p] = e;
      ++p;
    });
  });
}

template class CellGrid<2>;
template class CellGrid<3>;
template void CellGrid<2>::find_pairs(const RowBlock<2>&, const std::vector<char>&, std::ptrdiff_t,
                                      const WendlandC2<2>&, PairList<2>&) const;
template void CellGrid<2>::find_pairs(const RowBlock<2>&, const std::vector<char>&, std::ptrdiff_t,
                                      const CubicSpline<2>&, PairList<2>&) const;
template void CellGrid<3>::find_pairs(const RowBlock<3>&, const std::vector<char>&, std::ptrdiff_t,
                                      const WendlandC2<3>&, PairList<3>&) const;
template void CellGrid<3>::find_pairs(const RowBlock<3>&, const std::vector<char>&, std::ptrdiff_t,
                                      const CubicSpline<3>&, PairList<3>&) const;

}  // namespace sphsand
