// Rigid planar walls as layers of dummy particles (Adami, Hu & Adams 2012, JCP 231:7057, with
// the stress-tensor form used for soils by Hu et al. 2021, CMAME 385:114022).
//
// A wall is a plane through `point` with unit `normal` pointing into the material, bounded along
// its tangent(s) by [lower, upper], represented by `layers` rows of dummy particles at spacing dx
// behind the plane. Every step each dummy w is filled from the material particles f around it
// (Shepard weights W_wf / sum W):
//   stress    sigma_w = sum_f [sigma_f - rho_f ((g - a_wall) . (x_w - x_f)) I] W_wf / sum W_wf
//             (the hydrostatic correction keeps the normal traction right at the wall),
//   density   rho_w = rho_0, the reference density (a Shepard average took in the low
//             density of sparse particles at a thinning front; sigma_w / rho_w^2 then ejected them),
//   velocity  v~ = sum_f v_f W_wf / sum W_wf, then
//             no_slip:              v_w = 2 v_wall - v~
//             free_slip, sliding coulomb:  normal part 2 v_wall.n - v~.n, tangential v~.t
//             (a sticking coulomb dummy mirrors as no_slip).
// For free_slip and coulomb walls the dummy stress is the mirror image R sigma_w R across the
// wall plane (R = I - 2 n n^T: no shear traction), the symmetric extension of the material.
// Forces: the material particle i receives the usual pair forces from the dummies (they are part
// of the discrete stress divergence near the wall). A coulomb dummy also applies Coulomb's law to
// the traction at the plane (docs/method.md, "Walls"): from the average stress carried to the
// plane, sigma_nn and the shear s = (sigma n)_t, strength tau_max = mu max(0, -sigma_nn). The
// trial traction s + k slip (k = rho_0 dx / dt stops the adjacent row's slip in the step) within
// tau_max: it sticks (no_slip velocity, the material's shear s); beyond: it slides (free_slip
// velocity, tau_max along the trial). The shear beyond the mirror image, 2 tau, acts on each
// material neighbour f as the tangential force m_w 2 tau / rho_0^2 (n . grad W); the slip is
// the material velocity averaged with those weights.
// Each condition is a policy type (wall_conditions.hpp) chosen once per wall.
// A no_slip wall is the paper's fixed base: the mirrored velocity and the unmirrored stress
// make the wall carry the shear of the adjacent material, bounded by its own strength.
// A wall can move with a prescribed velocity in [motion_start, motion_end) and be removed at
// removal_time (its dummies are then inactive): that is the gate.
#pragma once

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "sphsand/types.hpp"

namespace sphsand {

enum class WallCondition { no_slip = 0, free_slip = 1, coulomb = 2 };

constexpr int kMaxWalls = 8;

template <int D>
struct WallSpec {
  std::string name;
  Vec<D> point = Vec<D>::Zero();
  Vec<D> normal = Vec<D>::Zero();
  Eigen::Matrix<Real, D - 1, 1> lower = Eigen::Matrix<Real, D - 1, 1>::Zero();
  Eigen::Matrix<Real, D - 1, 1> upper = Eigen::Matrix<Real, D - 1, 1>::Zero();
  WallCondition condition = WallCondition::no_slip;
  Real friction = 0.0;
  Vec<D> velocity = Vec<D>::Zero();
  Real motion_start = 0.0;
  Real motion_end = std::numeric_limits<Real>::infinity();
  Real removal_time = std::numeric_limits<Real>::infinity();
  int layers = 3;

  /// Prescribed velocity at time t (zero outside the motion window).
  Vec<D> velocity_at(Real t) const {
    return (t >= motion_start && t < motion_end) ? velocity : Vec<D>::Zero();
  }
  bool active_at(Real t) const { return t < removal_time; }
  /// Position of the reference point at time t (it moves with the prescribed velocity).
  Vec<D> point_at(Real t) const {
    const Real moved = std::max(0.0, std::min(t, motion_end) - motion_start);
    return point + moved * velocity;
  }
};

/// Orthonormal tangents of a unit normal (D - 1 of them), in a fixed, documented choice:
/// 2D t = (-n_y, n_x); 3D t1 = normalise(n x e_k) with e_k the axis least aligned with n,
/// t2 = n x t1.
template <int D>
Eigen::Matrix<Real, D, D - 1> wall_tangents(const Vec<D>& n);

/// Dummy particle positions of one wall: layer k at depth (k + 1/2) dx behind the plane; along
/// the tangents at the scene lattice's points, (k + 1/2) dx in scene coordinates, within
/// [lower, upper] (at least one row).
template <int D>
RowBlock<D> wall_dummy_positions(const WallSpec<D>& wall, Real dx);

}  // namespace sphsand
