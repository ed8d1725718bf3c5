// Simulation<D>::compute_velocity_gradient: the velocity gradient L_i = sum_j V_j (v_j - v_i) x
// grad_i W_ij with the kernel-gradient correction of Bonet & Lok (1999)
// (C_i = M_i^-1, M_i = -sum_j V_j grad_i W_ij x (x_i - x_j)) where
// the support is resolved, and in the same pass over the pairs the SPH continuity rate
// D rho_i / Dt = sum_j m_j (v_i - v_j) . grad_i W_ij (Monaghan 1992). Gather style.
#include "sphsand/simulation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "sphsand/parallel.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

template <int D>
void Simulation<D>::compute_velocity_gradient(RowBlock<D * D>& L) {
  L.setZero(p_.n_soil, D * D);
  if (spec_.numerics.gradient_correction) velocity_gradient_loop<true>(L);
  else velocity_gradient_loop<false>(L);
}

template <int D>
template <bool Corrected>
void Simulation<D>::velocity_gradient_loop(RowBlock<D * D>& L) {
  using RowMat = Eigen::Matrix<Real, D, D, Eigen::RowMajor>;
  const Real floor2 = spec_.numerics.correction_floor * spec_.numerics.correction_floor;
  // V_j = m_j / rho_j once per particle, not a division in every pair
  volume_.resize(p_.n_total);
  for_each_particle(0, p_.n_total, [&](std::ptrdiff_t j) { volume_[j] = p_.mass[j] / p_.density[j]; });
  density_rate_.resize(p_.n_soil);
  for_each_particle(0, p_.n_soil, [&](std::ptrdiff_t i) {
    const Vec<D> vi = p_.v(i);
    const Vec<D> xi = p_.x(i);
    MatD<D> raw = MatD<D>::Zero(), M = MatD<D>::Zero();
    Real density_rate = 0;
    for (std::int32_t k = pairs_.begin(i); k < pairs_.end(i); ++k) {
      const std::int32_t j = pairs_.j[k];
      const Real volume = volume_[j];
      const Vec<D> dx = xi - p_.x(j);
      const Vec<D> grad = pairs_.grad(k, dx);
      const Vec<D> dv = p_.v(j) - vi;
      raw += volume * dv * grad.transpose();
      // the SPH continuity equation (Monaghan 1992; Bui et al. 2008):
      // D rho_i / Dt = sum_j m_j (v_i - v_j) . grad_i W_ij (see objective_step.hpp)
      density_rate -= p_.mass[j] * dv.dot(grad);
      if constexpr (Corrected) M -= volume * grad * dx.transpose();
    }
    density_rate_[i] = density_rate;
    if constexpr (Corrected) {
      // Bonet & Lok (1999) correction C_i = M_i^-1, in the same pass over the pairs, applied
      // only where the support is resolved in every direction: the smallest singular value of
      // M at least numerics.correction_floor (M = I in the interior; 0.50 normal to a flat free
      // surface and 0.25 at a right-angled corner, Wendland C2 at h/dx = 1.5). Elsewhere (spray,
      // a thin front, a line of particles) M^-1 amplifies the velocity gradient by up to
      // 1 / sigma_min while the momentum equation keeps the plain gradient: the two are no
      // longer energy-dual and the flow gains energy (ejected front particles).
      if (active_[i]) {
        Eigen::SelfAdjointEigenSolver<MatD<D>> eig;
        eig.computeDirect(M.transpose() * M, Eigen::EigenvaluesOnly);
        if (eig.eigenvalues()[0] >= floor2) raw = raw * M.inverse().transpose();
      }
    }
    Eigen::Map<RowMat>(L.data() + D * D * i) = raw;
  });
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sphsand
