// The integrator's share of a particle's stress step: continuity and objectivity.
//
//   rho_i <- rho_i exp(-tr(D_i) dt)                       (continuity, exact for constant D)
//   sigma_i <- sigma_i + dt (W_i sigma_i - sigma_i W_i)   (Jaumann rotation; Gray, Monaghan &
//                                                          Swift 2001, eq. 2.4, in rate form)
//   d eps_i = D_i dt                                      (the model's strain increment, handed
//                                                          to it directly, not stored)
// with D = sym(L), W = skw(L) of the particle's velocity gradient L (plane strain: the D x D
// block of the 3 x 3 tensors, the rest zero). The model's batch loop (ModelBase::step_all) calls
// prepare(i) just before its constitutive update of particle i and then stores the particle's
// wave speed, so that the stress row of a particle is read and written once a step by one
// thread. (As three passes, the rotation, the update and the wave speed, the rows moved between
// the two cores' caches under the update's dynamic schedule: 0.6 ms of a 6.4 ms step at 10,000
// particles on two threads.)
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

  /// Continuity for particle i, its stress rotated in place, and its strain increment.
  void prepare(std::ptrdiff_t i, Voigt6& sigma, Voigt6& strain) const {
    const MatD<D> Li = Eigen::Map<const MatD<D>>(velocity_gradient + D * D * i).transpose();
    Mat3 L3 = Mat3::Zero();
    L3.template topLeftCorner<D, D>() = Li;
    const Mat3 rate = 0.5 * (L3 + L3.transpose());
    const Mat3 spin = 0.5 * (L3 - L3.transpose());
    density[i] *= std::exp(-rate.trace() * dt);
    sigma = jaumann_rotate(sigma, spin, dt);
    strain = dt * to_voigt(rate);
  }
};

}  // namespace sphsand
