// Simulation<D>::compute_artificial_stress: the artificial stress of Gray, Monaghan & Swift (2001),
// against the tensile instability of SPH in tension:
// R_i = -epsilon sigma'_a / rho_i^2 along each principal direction a in tension (sigma'_a > 0),
// rotated back to the axes; the pair term f_ij^n (R_i + R_j) with f_ij = W_ij / W(dx) is added
// in the momentum equation (simulation_momentum.cpp). Gather style: each i writes only R_i.
#include "sphsand/simulation.hpp"

#include <Eigen/Eigenvalues>

#include "sphsand/parallel.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

namespace {

/// True where the in-plane stress has certainly no principal value in tension, so that R_i = 0
/// without the eigen solve (a body in compression, or at zero stress). 2D: both principal
/// values of [a b; b c] are negative when a + c < 0 and ac - b^2 > 0; the margin 1e-10 (a +
/// c)^2 keeps the larger one below -1e-10 |a + c|, far beyond the eigen solver's round-off, so
/// the solver would have found no tension either. A zero stress has none. 3D: only the zero
/// stress (the solver decides the rest).
template <int D>
bool no_principal_tension(const Mat3& s) {
  if constexpr (D == 2) {
    const Real a = s(0, 0), b = s(0, 1), c = s(1, 1);
    if (a == 0.0 && b == 0.0 && c == 0.0) return true;
    const Real tr = a + c;
    return tr < 0.0 && a * c - b * b > 1e-10 * tr * tr;
  } else {
    return s.isZero(0.0);
  }
}

}  // namespace

template <int D>
void Simulation<D>::compute_artificial_stress() {
  artificial_.setZero(p_.n_total, D * D);
  const Real eps = spec_.numerics.artificial_stress_epsilon;
  for_each_particle(0, p_.n_total, [&](std::ptrdiff_t i) {
    if (!active_[i]) return;
    const Mat3 s = to_matrix(p_.sigma(i));
    if (no_principal_tension<D>(s)) return;  // R_i = 0, as artificial_ holds: no eigen solve
    const Real rho2 = p_.density[i] * p_.density[i];
    Eigen::SelfAdjointEigenSolver<MatD<D>> eig(s.template topLeftCorner<D, D>());
    Vec<D> r = Vec<D>::Zero();
    for (int a = 0; a < D; ++a) r[a] = eig.eigenvalues()[a] > 0 ? -eps * eig.eigenvalues()[a] / rho2 : 0;
    const MatD<D> R = eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
    Eigen::Map<MatD<D>>(artificial_.data() + D * D * i) = 0.5 * (R + R.transpose());
  });
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sphsand
