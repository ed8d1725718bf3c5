// Wall conditions as policy types (the dummy-particle walls of walls.hpp; Adami, Hu & Adams
// 2012, JCP 231:7057, with the stress form of Hu et al. 2021, CMAME 385:114022, and Coulomb's
// law at the plane of docs/method.md, "Walls"). A condition says, for the dummies of its wall:
//   dummy_velocity    from the material's Shepard-averaged velocity v~ and the wall's v_wall,
//   kMirrorStress     whether the dummy's stress is the mirror image R sigma R (no shear
//                     traction) or the material's own (the wall carries its shear),
//   kFriction         whether the wall applies Coulomb's law at the plane (plane_friction) and
//                     the force loop the friction shear it leaves,
//   contact_tangential the tangential velocity the rigid contact backstop leaves a particle it
//                     stops (relative to the wall).
// The integrator picks the type once per wall (with_wall_condition) and runs its dummies with it.
// A new condition is one type here, listed in WallConditionTypes, its enumerator (walls.hpp) and
// its schema entry (docs/develop.md); the dispatch and the names accepted follow from the list.
#pragma once

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>

#include "sphsand/tensor.hpp"
#include "sphsand/walls.hpp"

namespace sphsand {

/// The state of a dummy for the force loop: no friction law, or Coulomb's sliding or sticking.
enum class DummyFriction : char { none = 0, slides = 1, sticks = 2 };

/// v_w = 2 v_wall - v~: the mirrored velocity of a wall the material sticks to.
template <int D>
Vec<D> sticking_velocity(const Vec<D>& v, const Vec<D>& v_wall) {
  return 2.0 * v_wall - v;
}

/// The normal part mirrored, 2 v_wall.n - v~.n, the tangential part v~.t kept.
template <int D>
Vec<D> sliding_velocity(const Vec<D>& v, const Vec<D>& v_wall, const Vec<D>& n) {
  return v - 2.0 * (v - v_wall).dot(n) * n;
}

/// The paper's fixed base: mirrored velocity, the material's stress (the wall carries its shear,
/// bounded by the material's own strength); the contact backstop stops a particle entirely.
struct NoSlipWall {
  static constexpr WallCondition kCondition = WallCondition::no_slip;
  static constexpr const char* kName = "no_slip";
  static constexpr bool kMirrorStress = false;
  static constexpr bool kFriction = false;
  template <int D>
  static Vec<D> dummy_velocity(const Vec<D>& v, const Vec<D>& v_wall, const Vec<D>&, DummyFriction) {
    return sticking_velocity<D>(v, v_wall);
  }
  template <int D>
  static Vec<D> contact_tangential(const Vec<D>&, Real, Real) {
    return Vec<D>::Zero();
  }
};

/// A symmetry plane: the normal velocity mirrored, the stress mirrored (no shear traction); the
/// contact backstop keeps the tangential velocity.
struct FreeSlipWall {
  static constexpr WallCondition kCondition = WallCondition::free_slip;
  static constexpr const char* kName = "free_slip";
  static constexpr bool kMirrorStress = true;
  static constexpr bool kFriction = false;
  template <int D>
  static Vec<D> dummy_velocity(const Vec<D>& v, const Vec<D>& v_wall, const Vec<D>& n, DummyFriction) {
    return sliding_velocity<D>(v, v_wall, n);
  }
  template <int D>
  static Vec<D> contact_tangential(const Vec<D>& vt, Real, Real) {
    return vt;
  }
};

/// What Coulomb's law at the plane needs at one dummy: the material's stress extrapolated to it
/// (Shepard average, tension positive), its mean density, the dummy's depth behind the plane, the
/// slip of the adjacent material relative to the wall, and the stiffness k = rho_0 dx / dt that
/// stops that slip in one step.
template <int D>
struct PlaneFrictionInput {
  Voigt6 stress;
  Real density, depth, friction, stopping_stiffness;
  Vec<D> normal, gravity, slip;
};

/// A plate with friction coefficient mu: the trial traction s + k slip (s = (sigma n)_t at the
/// plane) sticks within tau_max = mu max(0, -sigma_nn at the plane), and slides with tau_max along
/// the trial beyond it (the return mapping of explicit contact, Belytschko, Liu & Moran 2000,
/// Sec. 10.4). A sticking dummy mirrors the velocity as a no-slip wall, a sliding one as a
/// free-slip wall; the stress is mirrored and the friction shear added by the force loop. The
/// contact backstop takes up to mu |v_n| of the tangential speed.
struct CoulombWall {
  static constexpr WallCondition kCondition = WallCondition::coulomb;
  static constexpr const char* kName = "coulomb";
  static constexpr bool kMirrorStress = true;
  static constexpr bool kFriction = true;
  template <int D>
  static Vec<D> dummy_velocity(const Vec<D>& v, const Vec<D>& v_wall, const Vec<D>& n, DummyFriction state) {
    return state == DummyFriction::sticks ? sticking_velocity<D>(v, v_wall) : sliding_velocity<D>(v, v_wall, n);
  }
  /// The shear (sigma n)_t the plane transmits, and whether the dummy sticks.
  template <int D>
  static DummyFriction plane_friction(const PlaneFrictionInput<D>& in, Vec<D>& shear_wall) {
    const Mat3 s3 = to_matrix(in.stress);
    Vec3 n3 = Vec3::Zero();
    n3.template head<D>() = in.normal;
    const Vec<D> traction = (s3 * n3).template head<D>();
    const Real sigma_nn = traction.dot(in.normal);
    const Vec<D> shear = traction - sigma_nn * in.normal;
    // the strength at the plane, not at the dummy's depth behind it: the hydrostatic
    // extrapolation carried sigma_nn to the dummy, the plane's is rho g.n depth less compressive
    const Real sigma_nn_plane = sigma_nn - in.density * in.gravity.dot(in.normal) * in.depth;
    const Real tau_max = in.friction * std::max(Real(0), -sigma_nn_plane);
    const Vec<D> trial = shear + in.stopping_stiffness * in.slip;
    const Real trial_size = trial.norm();
    if (trial_size <= tau_max) {
      shear_wall = shear;
      return DummyFriction::sticks;
    }
    shear_wall = tau_max / trial_size * trial;
    return DummyFriction::slides;
  }
  template <int D>
  static Vec<D> contact_tangential(const Vec<D>& vt, Real vn, Real friction) {
    const Real speed = vt.norm();
    if (!(speed > 0)) return vt;
    return vt * std::max(0.0, 1.0 - friction * (-vn) / speed);
  }
};

/// Every condition, in the order of their enumerators.
using WallConditionTypes = std::tuple<NoSlipWall, FreeSlipWall, CoulombWall>;

/// f(policy) with the policy type of `condition`: the one place a condition is chosen.
template <class F>
decltype(auto) with_wall_condition(WallCondition condition, F&& f) {
  using Result = decltype(f(NoSlipWall{}));
  return std::apply(
      [&](auto... policies) -> Result {
        if constexpr (std::is_void_v<Result>) {
          const bool found = ((policies.kCondition == condition ? (f(policies), true) : false) || ...);
          if (!found) throw std::invalid_argument("unknown wall condition");
        } else {
          std::optional<Result> out;
          ((policies.kCondition == condition ? (out.emplace(f(policies)), true) : false) || ...);
          if (!out) throw std::invalid_argument("unknown wall condition");
          return *out;
        }
      },
      WallConditionTypes{});
}

/// The condition called `name` in a scene; the error lists the names allowed.
inline WallCondition wall_condition_named(const std::string& name) {
  std::optional<WallCondition> out;
  std::string allowed;
  std::apply([&](auto... policies) {
    ((name == policies.kName ? (out = policies.kCondition, true) : false) || ...);
    ((allowed += (allowed.empty() ? "" : ", ") + std::string(policies.kName)), ...);
  }, WallConditionTypes{});
  if (!out) throw std::invalid_argument("wall condition = '" + name + "': allowed: " + allowed);
  return *out;
}

}  // namespace sphsand
