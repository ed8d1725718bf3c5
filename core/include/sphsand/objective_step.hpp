// The integrator's share of a particle's stress step: continuity and objectivity.
//
//   rho_i <- rho_i exp(rhodot_i dt / rho_i)               (continuity, rhodot_i the SPH rate
//                                                          sum_j m_j (v_i - v_j) . grad_i W_ij)
//   sigma_i <- sigma_i + dt (W_i sigma_i - sigma_i W_i)   (Jaumann rotation; Gray, Monaghan &
//                                                          Swift 2001, eq. 2.4, in rate form)
//   d eps_i = D_i dt                                      (the model's strain increment, handed
//                                                          to it directly, not stored)
// with D = sym(L), W = skw(L) of the particle's velocity gradient L (plane strain: the D x D
// block of the 3 x 3 tensors, the rest zero).
// The density follows the SPH continuity equation (Monaghan 1992; Bui et al. 2008), the time
// derivative of the kernel sum sum_j m_j W_ij, not -rho tr(D) of the Bonet-Lok corrected
// gradient that the model receives: where the support is cut on two sides (a thin layer
// between a no-slip base and the free surface) the corrected divergence takes in the basal
// shear and drove front densities to zero (docs/method.md, "Density"). The SPH rate integrates
// to the change of the kernel sum, so a particle keeps about its own share m_i W(0), and the
// exponential form keeps the density positive for any step.
// The model's batch loop (ModelBase::step_all) calls
// prepare(i) just before its constitutive update of particle i and then stores the particle's
// wave speed, so that the stress row of a particle is read and written once a step by one
// thread. (As three passes, the rotation, the update and the wave speed, the rows moved between
// the cores' caches under the update's dynamic schedule: docs/performance.md.)
#pragma once

#include <cmath>
#include <cstddef>

#include "sphsand/tensor.hpp"
#include "sphsand/types.hpp"

namespace sphsand {

template <int D>
struct ObjectiveStep {
  const Real* velocity_gradient = nullptr;  ///< row-major D x D per particle, L_ab = dv_a/dx_b
  Real dt = 0;
  Real* density = nullptr;                  ///< updated in place
  const Real* density_rate = nullptr;       ///< D rho / Dt of the SPH continuity equation

  /// Continuity for particle i, its stress rotated in place, and its strain increment.
  void prepare(std::ptrdiff_t i, Voigt6& sigma, Voigt6& strain) const {
    const MatD<D> Li = Eigen::Map<const MatD<D>>(velocity_gradient + D * D * i).transpose();
    Mat3 L3 = Mat3::Zero();
    L3.template topLeftCorner<D, D>() = Li;
    const Mat3 rate = 0.5 * (L3 + L3.transpose());
    const Mat3 spin = 0.5 * (L3 - L3.transpose());
    density[i] *= std::exp(density_rate[i] * dt / density[i]);
    sigma = jaumann_rotate(sigma, spin, dt);
    strain = dt * to_voigt(rate);
  }
};

}  // namespace sphsand
