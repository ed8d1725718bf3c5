// sphsand: basic types and THE sign convention of the engine (written down once, here).
//
// Sign convention
//   * Stress is the Cauchy stress, TENSION POSITIVE (compression negative), everywhere in
//     the engine: particle storage, the integrator, walls, probes, output.
//   * A constitutive model that is formulated in soil-mechanics terms (compression positive,
//     effective stress, p' and q positive in compression) converts at its own boundary, inside
//     its update function, and nowhere else.
//   * Strain and strain increments are tensor components (eps_xy, not the engineering
//     gamma_xy = 2 eps_xy), extension positive, the symmetric part of the velocity gradient
//     times the time step.
//
// Voigt order of a symmetric 3x3 tensor (stress, strain increment), 6 components always,
// also in 2D plane strain (sigma_zz is carried, eps_zz = 0):
//     index: 0    1    2    3    4    5
//     comp : xx   yy   zz   xy   yz   zx
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cstdint>

namespace sphsand {

using Real = double;
using Voigt6 = Eigen::Matrix<Real, 6, 1>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Vec3 = Eigen::Matrix<Real, 3, 1>;

template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;
template <int D>
using MatD = Eigen::Matrix<Real, D, D>;

/// Per-particle rows, row major so that row i of an (N, k) block is contiguous and maps onto
/// a C-contiguous NumPy array without a copy.
template <int K>
using RowBlock = Eigen::Matrix<Real, Eigen::Dynamic, K, Eigen::RowMajor>;
using Column = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
using IndexColumn = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1>;

/// Number of state variables a constitutive model may keep per particle: room for a model with
/// a tensorial state (hypoplasticity with the intergranular strain: e and six components), the
/// cost measured in docs/performance.md.
constexpr int kMaxState = 8;
using State = std::array<Real, kMaxState>;

constexpr Real kPi = 3.14159265358979323846;

}  // namespace sphsand
