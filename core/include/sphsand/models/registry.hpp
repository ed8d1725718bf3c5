// Name -> model. The typed parameter structs arrive from the Python boundary (already validated
// against the schema); an unknown name throws. Adding a model = one header + one line here.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <variant>

#include "sphsand/models/drucker_prager.hpp"
#include "sphsand/models/linear_elastic.hpp"
#include "sphsand/models/model.hpp"
#include "sphsand/models/simsand.hpp"

namespace sphsand {

using ModelParams = std::variant<LinearElasticParams, DruckerPragerParams, SimsandParams>;

inline std::shared_ptr<const ConstitutiveModel> make_model(const ModelParams& params) {
  return std::visit(
      [](const auto& p) -> std::shared_ptr<const ConstitutiveModel> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, LinearElasticParams>) return std::make_shared<LinearElastic>(p);
        if constexpr (std::is_same_v<P, DruckerPragerParams>) return std::make_shared<DruckerPrager>(p);
        if constexpr (std::is_same_v<P, SimsandParams>) return std::make_shared<Simsand>(p);
      },
      params);
}

}  // namespace sphsand
