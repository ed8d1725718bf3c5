// Linear (hypo-)elasticity: d sigma = 2 G de + K d eps_v I, with K = E / (3 (1 - 2 nu)),
// G = E / (2 (1 + nu)). Used for verification (waves, geostatic column, momentum tests).
#pragma once

#include <cmath>
#include <stdexcept>

#include "sphsand/models/model.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

struct LinearElasticParams {
  static constexpr const char* kName = "linear_elastic";
  Real youngs_modulus = 0;  ///< Pa
  Real poisson_ratio = 0;   ///< -
  template <class F>
  static void for_each_parameter(F&& f) {
    f("youngs_modulus", &LinearElasticParams::youngs_modulus);
    f("poisson_ratio", &LinearElasticParams::poisson_ratio);
  }
};

class LinearElastic final : public ModelBase<LinearElastic> {
 public:
  using Params = LinearElasticParams;
  explicit LinearElastic(const LinearElasticParams& p) {
    require_parameter(p.youngs_modulus > 0, "youngs_modulus", p.youngs_modulus, "> 0");
    require_parameter(p.poisson_ratio > -1 && p.poisson_ratio < 0.5, "poisson_ratio", p.poisson_ratio,
                      "in (-1, 0.5)");
    poisson_ratio_ = p.poisson_ratio;
    bulk_ = p.youngs_modulus / (3.0 * (1.0 - 2.0 * p.poisson_ratio));
    shear_ = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
  }
  std::string name() const override { return Params::kName; }
  std::vector<std::string> state_names() const override { return {}; }
  State initial_state(const Voigt6&, Real) const override { return State{}; }
  Real critical_friction_angle() const override { return 0.0; }
  /// the lateral stress of an elastic layer under its weight, no lateral strain: nu / (1 - nu)
  Real at_rest_coefficient() const override { return poisson_ratio_ / (1.0 - poisson_ratio_); }

  void update_point(Voigt6& stress, const Voigt6& de, State&) const {
    const Real dv = trace(de);
    stress += 2.0 * shear_ * deviator(de) + bulk_ * dv * identity_voigt();
  }
  Real wave_speed_point(const Voigt6&, const State&, Real density) const {
    return std::sqrt((bulk_ + 4.0 * shear_ / 3.0) / density);
  }
  Real bulk_modulus() const { return bulk_; }
  Real shear_modulus() const { return shear_; }

 private:
  Real poisson_ratio_ = 0, bulk_ = 0, shear_ = 0;
};

}  // namespace sphsand
