// SPH smoothing kernels with support radius 2h, in D = 2 or 3 dimensions.
//
//   Wendland C2 (Wendland 1995; the SPH form of Dehnen & Aly 2012 as used by DualSPHysics):
//     W(q) = alpha_D (1 - q/2)^4 (2q + 1),  0 <= q <= 2,
//     alpha_2 = 7 / (4 pi h^2),  alpha_3 = 21 / (16 pi h^3).
//   Cubic B-spline (Monaghan & Lattanzio 1985):
//     W(q) = alpha_D { 1 - 1.5 q^2 + 0.75 q^3 (q < 1);  0.25 (2 - q)^3 (1 <= q < 2) },
//     alpha_2 = 10 / (7 pi h^2),  alpha_3 = 1 / (pi h^3).
//
// Each kernel is a small value type with value(r), derivative(r) = dW/dr and gradient_factor(r)
// = dW/dr / r (and both of the first and the last from one evaluation); the gradient with respect to x_i of W(|x_i - x_j|) is gradient_factor(r)
// (x_i - x_j). The kernel type is a template parameter of the pair computation, so the hot loop
// never asks which kernel the scene chose.
#pragma once

#include <stdexcept>
#include <string>

#include "sphsand/types.hpp"

namespace sphsand {

enum class KernelKind { wendland_c2 = 0, cubic_spline = 1 };

inline KernelKind kernel_from_name(const std::string& name) {
  if (name == "wendland_c2") return KernelKind::wendland_c2;
  if (name == "cubic_spline") return KernelKind::cubic_spline;
  throw std::invalid_argument("kernel = '" + name + "': allowed: wendland_c2, cubic_spline");
}

template <int D>
struct WendlandC2 {
  Real h, inv_h, norm;
  explicit WendlandC2(Real h_) : h(h_), inv_h(1.0 / h_) {
    norm = (D == 2) ? 7.0 / (4.0 * kPi * h * h) : 21.0 / (16.0 * kPi * h * h * h);
  }
  Real support() const { return 2.0 * h; }
  Real value(Real r) const {
    const Real q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const Real a = 1.0 - 0.5 * q;
    const Real a2 = a * a;
    return norm * a2 * a2 * (2.0 * q + 1.0);
  }
  /// dW/dr = alpha (-5 q (1 - q/2)^3) / h
  Real derivative(Real r) const {
    const Real q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const Real a = 1.0 - 0.5 * q;
    return -5.0 * norm * q * a * a * a * inv_h;
  }
  /// dW/dr / r = -5 alpha (1 - q/2)^3 / h^2: the gradient's factor without a division by r
  Real gradient_factor(Real r) const {
    const Real q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const Real a = 1.0 - 0.5 * q;
    return -5.0 * norm * a * a * a * inv_h * inv_h;
  }
  /// value(r) and gradient_factor(r) in one evaluation, for r < 2h only: no branch, so that the
  /// pair filter can evaluate every candidate and keep those inside the support
  void value_and_gradient_factor(Real r, Real& w, Real& factor) const {
    const Real q = r * inv_h;
    const Real a = 1.0 - 0.5 * q;
    const Real a2 = a * a;
    w = norm * a2 * a2 * (2.0 * q + 1.0);
    factor = -5.0 * norm * a * a * a * inv_h * inv_h;
  }
};

template <int D>
struct CubicSpline {
  Real h, inv_h, norm;
  explicit CubicSpline(Real h_) : h(h_), inv_h(1.0 / h_) {
    norm = (D == 2) ? 10.0 / (7.0 * kPi * h * h) : 1.0 / (kPi * h * h * h);
  }
  Real support() const { return 2.0 * h; }
  Real value(Real r) const {
    const Real q = r * inv_h;
    if (q >= 2.0) return 0.0;
    return q < 1.0 ? inner_value(q) : outer_value(2.0 - q);
  }
  Real derivative(Real r) const {
    const Real q = r * inv_h;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return norm * (-3.0 * q + 2.25 * q * q) * inv_h;
    const Real b = 2.0 - q;
    return -norm * 0.75 * b * b * inv_h;
  }
  /// dW/dr / r (the inner part without a division by r)
  Real gradient_factor(Real r) const {
    const Real q = r * inv_h;
    if (q >= 2.0) return 0.0;
    return q < 1.0 ? inner_factor(q) : outer_factor(2.0 - q, r);
  }
  /// value(r) and gradient_factor(r) for r < 2h from the same pieces, both evaluated and one
  /// selected: the pair filter does not branch on q < 1 (true for a third of the pairs of a
  /// square lattice at h = 1.5 dx, in no order a branch predictor could learn)
  void value_and_gradient_factor(Real r, Real& w, Real& factor) const {
    const Real q = r * inv_h;
    const Real b = 2.0 - q;
    const Real w_inner = inner_value(q), w_outer = outer_value(b);
    const Real factor_inner = inner_factor(q), factor_outer = outer_factor(b, r);
    const bool inner = q < 1.0;
    w = inner ? w_inner : w_outer;
    factor = inner ? factor_inner : factor_outer;
  }

 private:
  // the two pieces (q < 1 and 1 <= q < 2, b = 2 - q) of W and of dW/dr / r
  Real inner_value(Real q) const { return norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q); }
  Real outer_value(Real b) const { return norm * 0.25 * b * b * b; }
  Real inner_factor(Real q) const { return norm * (-3.0 + 2.25 * q) * inv_h * inv_h; }
  Real outer_factor(Real b, Real r) const { return -norm * 0.75 * b * b * inv_h / r; }
};

/// Calls f(kernel) with the concrete kernel type chosen at run time, once, outside hot loops.
template <int D, class F>
inline void with_kernel(KernelKind kind, Real h, F&& f) {
  switch (kind) {
    case KernelKind::wendland_c2:
      f(WendlandC2<D>(h));
      return;
    case KernelKind::cubic_spline:
      f(CubicSpline<D>(h));
      return;
  }
  throw std::invalid_argument("unknown kernel kind");
}

}  // namespace sphsand
