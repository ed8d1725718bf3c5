// Wall geometry (see walls.hpp); the per-step fill lives with the integrator (simulation_walls.cpp).
#include "sphsand/walls.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace sphsand {

template <>
Eigen::Matrix<Real, 2, 1> wall_tangents<2>(const Vec<2>& n) {
  return Eigen::Matrix<Real, 2, 1>(-n[1], n[0]);
}

template <>
Eigen::Matrix<Real, 3, 2> wall_tangents<3>(const Vec<3>& n) {
  int k = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(n[d]) < std::abs(n[k])) k = d;
  Vec<3> e = Vec<3>::Zero();
  e[k] = 1.0;
  const Vec<3> t1 = n.cross(e).normalized();
  const Vec<3> t2 = n.cross(t1);
  Eigen::Matrix<Real, 3, 2> t;
  t.col(0) = t1;
  t.col(1) = t2;
  return t;
}

template <int D>
RowBlock<D> wall_dummy_positions(const WallSpec<D>& wall, Real dx) {
  const auto t = wall_tangents<D>(wall.normal);
  std::array<long, 2> count{1, 1};
  for (int a = 0; a < D - 1; ++a) {
    const Real span = wall.upper[a] - wall.lower[a];
    if (span < 0) throw std::invalid_argument("wall '" + wall.name + "': upper < lower");
    count[a] = static_cast<long>(std::floor(span / dx + 1e-9)) + 1;
  }
  const long per_layer = count[0] * count[1];
  RowBlock<D> x(per_layer * wall.layers, D);
  long row = 0;
  for (int layer = 0; layer < wall.layers; ++layer) {
    const Vec<D> base = wall.point - (layer + 0.5) * dx * wall.normal;
    for (long b = 0; b < count[1]; ++b)
      for (long a = 0; a < count[0]; ++a) {
        Vec<D> p = base + (wall.lower[0] + a * dx) * t.col(0);
        if constexpr (D == 3) p += (wall.lower[1] + b * dx) * t.col(1);
        x.row(row++) = p.transpose();
      }
  }
  return x;
}

template RowBlock<2> wall_dummy_positions<2>(const WallSpec<2>&, Real);
template RowBlock<3> wall_dummy_positions<3>(const WallSpec<3>&, Real);

}  // namespace sphsand
