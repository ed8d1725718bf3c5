// Wall geometry (see walls.hpp); the per-step fill lives with the integrator (simulation_walls.cpp).
#include "sphsand/walls.hpp"

#include <algorithm>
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
  // Along each tangent the dummies sit where the scene's lattice has its particles, at
  // (k + 1/2) dx in the scene's coordinates (a body whose box corners are multiples of dx, as the
  // templates' are, continues into the wall unbroken), not counted from an end of the span: the
  // dummies do not depend on how far the wall reaches past the material
  std::array<long, 2> first{0, 0}, count{1, 1};
  for (int a = 0; a < D - 1; ++a) {
    const Real span = wall.upper[a] - wall.lower[a];
    if (span < 0) throw std::invalid_argument("wall '" + wall.name + "': upper < lower");
    const Real along = wall.point.dot(t.col(a));  // the span's origin in scene coordinates
    first[a] = static_cast<long>(std::ceil((along + wall.lower[a]) / dx - 0.5 - 1e-9));
    const long last = static_cast<long>(std::floor((along + wall.upper[a]) / dx - 0.5 + 1e-9));
    count[a] = std::max(1L, last - first[a] + 1);
  }
  const long per_layer = count[0] * count[1];
  RowBlock<D> x(per_layer * wall.layers, D);
  long row = 0;
  for (int layer = 0; layer < wall.layers; ++layer) {
    const Vec<D> base = wall.point - (layer + 0.5) * dx * wall.normal;
    for (long b = 0; b < count[1]; ++b)
      for (long a = 0; a < count[0]; ++a) {
        Vec<D> p = base + ((first[0] + a + 0.5) * dx - wall.point.dot(t.col(0))) * t.col(0);
        if constexpr (D == 3) p += ((first[1] + b + 0.5) * dx - wall.point.dot(t.col(1))) * t.col(1);
        x.row(row++) = p.transpose();
      }
  }
  return x;
}

template RowBlock<2> wall_dummy_positions<2>(const WallSpec<2>&, Real);
template RowBlock<3> wall_dummy_positions<3>(const WallSpec<3>&, Real);

}  // namespace sphsand
