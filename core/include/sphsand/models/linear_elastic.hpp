// Linear (hypo-)elasticity: d sigma = 2 G de + K d eps_v I, with K = E / (3 (1 - 2 nu)),
// G = E / (2 (1 + nu)). Used for verification (waves, geostatic column, momentum tests).
#pragma once

#include <cmath>
#include <stdexcept>

#include "sphsand/models/model.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

struct LinearElasticParams {
  Real youngs_modulus = 0;  ///< Pa
  Real poisson_ratio = 0;   ///< -
};

class LinearElastic final : public ModelBase<LinearElastic> {
 public:
  explicit LinearElastic(const LinearElasticParams& p) {
    if (!(p.youngs_modulus > 0))
      throw std::invalid_argument("youngs_modulus must be > 0");
    if (!(p.poisson_ratio > -1 && p.poisson_ratio < 0.5))
      throw std::invalid_argument("poisson_ratio must be in (-1, 0.5)");
    bulk_ = p.youngs_modulus / (3.0 * (1.0 - 2.0 * p.poisson_ratio));
    shear_ = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
  }
  std::string name() const override { return "linear_elastic"; }
  std::vector<std::string> state_names() const override { return {}; }
  State initial_state(const Voigt6&, Real) const override { return State{}; }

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
  Real bulk_ = 0, shear_ = 0;
};

}  // namespace sphsand
