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

template <int D>
void Simulation<D>::compute_artificial_stress() {
  artificial_.setZero(p_.n_total, D * D);
  const Real eps = spec_.numerics.artificial_stress_epsilon;
  for_each_particle(0, p_.n_total, [&](std::ptrdiff_t i) {
    if (!active_[i]) return;
    const Mat3 s = to_matrix(p_.sigma(i));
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
