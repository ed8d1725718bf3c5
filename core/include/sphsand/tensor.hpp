// Voigt <-> matrix helpers, the mean, deviator and contraction, and the Jaumann rotation (free
// functions). Works on any symmetric tensor in the Voigt order of types.hpp; sign neutral:
// p = tr(sigma)/3 is the engine's mean stress (tension positive); models that need p' = -p
// convert themselves.
#pragma once

#include <cmath>

#include "sphsand/types.hpp"

namespace sphsand {

inline Mat3 to_matrix(const Voigt6& v) {
  Mat3 m;
  m << v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2];
  return m;
}

inline Voigt6 to_voigt(const Mat3& m) {
  Voigt6 v;
  v << m(0, 0), m(1, 1), m(2, 2), 0.5 * (m(0, 1) + m(1, 0)), 0.5 * (m(1, 2) + m(2, 1)),
      0.5 * (m(2, 0) + m(0, 2));
  return v;
}

inline Voigt6 identity_voigt() {
  Voigt6 v;
  v << 1, 1, 1, 0, 0, 0;
  return v;
}

inline Real trace(const Voigt6& v) { return v[0] + v[1] + v[2]; }

inline Real mean(const Voigt6& v) { return trace(v) / 3.0; }

inline Voigt6 deviator(const Voigt6& v) {
  Voigt6 s = v;
  const Real m = mean(v);
  s[0] -= m;
  s[1] -= m;
  s[2] -= m;
  return s;
}

/// Double contraction a:b of two symmetric tensors in Voigt storage (tensor components).
inline Real contract(const Voigt6& a, const Voigt6& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]);
}

/// Jaumann co-rotational increment: sigma + dt (W sigma - sigma W), W the spin tensor.
inline Voigt6 jaumann_rotate(const Voigt6& sigma, const Mat3& spin, Real dt) {
  const Mat3 s = to_matrix(sigma);
  return sigma + dt * to_voigt(spin * s - s * spin);
}

}  // namespace sphsand
