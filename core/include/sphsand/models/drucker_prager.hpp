// Drucker-Prager elastic-perfectly plastic model of Bui, Fukagawa, Sako & Ohno (2008),
// Int. J. Numer. Anal. Meth. Geomech. 32:1537-1570, in the engine's tension-positive convention:
//   yield      f = sqrt(J2) + alpha_phi I1 - k_c,
//   potential  g = sqrt(J2) + alpha_psi I1            (non-associated when psi != phi),
//   plane-strain match to Mohr-Coulomb (Bui et al. 2008, Eq. 22):
//     alpha_phi = tan(phi) / sqrt(9 + 12 tan^2 phi),  k_c = 3 c / sqrt(9 + 12 tan^2 phi),
//     alpha_psi = tan(psi) / sqrt(9 + 12 tan^2 psi).
// Integration: elastic predictor and the closed-form return to the cone, which for this
// yield function is exact; a trial state beyond the apex (tension, I1 > k_c/alpha_phi) returns
// to the apex with zero deviator. That last step is Bui et al.'s tension-cracking treatment
// (normal stresses shifted to the apex) followed by their stress scaling, in one operation.
// State: [deviatoric_plastic_strain] = integral of sqrt(2/3 de^p : de^p).
#pragma once

#include <cmath>
#include <stdexcept>

#include "sphsand/models/model.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

struct DruckerPragerParams {
  static constexpr const char* kName = "drucker_prager";
  Real youngs_modulus = 0;   ///< Pa
  Real poisson_ratio = 0;    ///< -
  Real friction_angle = 0;   ///< degrees
  Real dilatancy_angle = 0;  ///< degrees
  Real cohesion = 0;         ///< Pa
  template <class F>
  static void for_each_parameter(F&& f) {
    f("youngs_modulus", &DruckerPragerParams::youngs_modulus);
    f("poisson_ratio", &DruckerPragerParams::poisson_ratio);
    f("friction_angle", &DruckerPragerParams::friction_angle);
    f("dilatancy_angle", &DruckerPragerParams::dilatancy_angle);
    f("cohesion", &DruckerPragerParams::cohesion);
  }
};

class DruckerPrager final : public ModelBase<DruckerPrager> {
 public:
  using Params = DruckerPragerParams;
  explicit DruckerPrager(const DruckerPragerParams& p) : friction_angle_(p.friction_angle) {
    require_parameter(p.youngs_modulus > 0, "youngs_modulus", p.youngs_modulus, "> 0");
    require_parameter(p.poisson_ratio > -1 && p.poisson_ratio < 0.5, "poisson_ratio", p.poisson_ratio,
                      "in (-1, 0.5)");
    require_parameter(p.friction_angle > 0 && p.friction_angle < 90, "friction_angle", p.friction_angle,
                      "in (0, 90) degrees");
    require_parameter(p.dilatancy_angle >= 0 && p.dilatancy_angle <= p.friction_angle, "dilatancy_angle",
                      p.dilatancy_angle,
                      "in [0, friction_angle = " + parameter_text(p.friction_angle) + "] degrees");
    require_parameter(p.cohesion >= 0, "cohesion", p.cohesion, ">= 0");
    bulk_ = p.youngs_modulus / (3.0 * (1.0 - 2.0 * p.poisson_ratio));
    shear_ = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
    const Real tf = std::tan(p.friction_angle * kPi / 180.0);
    const Real tp = std::tan(p.dilatancy_angle * kPi / 180.0);
    alpha_phi_ = tf / std::sqrt(9.0 + 12.0 * tf * tf);
    alpha_psi_ = tp / std::sqrt(9.0 + 12.0 * tp * tp);
    k_c_ = 3.0 * p.cohesion / std::sqrt(9.0 + 12.0 * tf * tf);
  }
  std::string name() const override { return Params::kName; }
  std::vector<std::string> state_names() const override { return {"deviatoric_plastic_strain"}; }
  State initial_state(const Voigt6&, Real) const override { return State{}; }
  Real critical_friction_angle() const override { return friction_angle_; }
  /// Jaky's 1 - sin(phi)
  Real at_rest_coefficient() const override { return 1.0 - std::sin(friction_angle_ * (kPi / 180.0)); }

  void update_point(Voigt6& stress, const Voigt6& de, State& state) const {
    stress += 2.0 * shear_ * deviator(de) + bulk_ * trace(de) * identity_voigt();
    const Real I1 = trace(stress);
    const Voigt6 s_trial = deviator(stress);
    const Real sqrt_j2 = std::sqrt(0.5 * contract(s_trial, s_trial));
    const Real f = sqrt_j2 + alpha_phi_ * I1 - k_c_;
    if (f <= 0.0) return;
    const Real dlambda = f / (shear_ + 9.0 * bulk_ * alpha_phi_ * alpha_psi_);
    Voigt6 s_new;
    Real I1_new;
    if (sqrt_j2 - shear_ * dlambda > 0.0) {
      s_new = s_trial * ((sqrt_j2 - shear_ * dlambda) / sqrt_j2);
      I1_new = I1 - 9.0 * bulk_ * alpha_psi_ * dlambda;
    } else {  // apex: tension cracking
      s_new.setZero();
      I1_new = k_c_ / alpha_phi_;
    }
    stress = s_new + (I1_new / 3.0) * identity_voigt();
    const Voigt6 dep = (s_trial - s_new) / (2.0 * shear_);
    state[0] += std::sqrt(2.0 / 3.0 * contract(dep, dep));
  }
  Real wave_speed_point(const Voigt6&, const State&, Real density) const {
    return std::sqrt((bulk_ + 4.0 * shear_ / 3.0) / density);
  }
  Real alpha_phi() const { return alpha_phi_; }
  Real k_c() const { return k_c_; }

 private:
  Real friction_angle_ = 0, bulk_ = 0, shear_ = 0, alpha_phi_ = 0, alpha_psi_ = 0, k_c_ = 0;
};

}  // namespace sphsand
