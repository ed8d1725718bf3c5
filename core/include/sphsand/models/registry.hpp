// Name -> model, over the models the build found: every header models/<name>.hpp other than
// model.hpp and this one defines the class <Name> (CamelCase of <name>), and the generated
// sphsand_models.hpp includes them and lists the classes (CMakeLists.txt). The typed parameter
// structs arrive from the Python boundary, already validated against the schema entries.
#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "sphsand/models/model.hpp"
#include "sphsand_models.hpp"  // generated: the model headers and SPHSAND_MODEL_CLASSES

namespace sphsand {

template <class... Models>
struct ModelList {
  using Params = std::variant<typename Models::Params...>;
  /// f(tag) for each model, tag a std::type_identity-like holder of the class
  template <class F>
  static void for_each(F&& f) {
    (f(static_cast<const Models*>(nullptr)), ...);
  }
};

using Models = ModelList<SPHSAND_MODEL_CLASSES>;
using ModelParams = Models::Params;

inline std::shared_ptr<const ConstitutiveModel> make_model(const ModelParams& params) {
  std::shared_ptr<const ConstitutiveModel> out;
  Models::for_each([&](const auto* tag) {
    using Model = std::remove_cv_t<std::remove_pointer_t<decltype(tag)>>;
    if (const auto* p = std::get_if<typename Model::Params>(&params)) out = std::make_shared<Model>(*p);
  });
  return out;
}

/// The models' names, in the order of the list.
inline std::vector<std::string> model_names() {
  std::vector<std::string> names;
  Models::for_each([&](const auto* tag) {
    using Model = std::remove_cv_t<std::remove_pointer_t<decltype(tag)>>;
    names.emplace_back(Model::Params::kName);
  });
  return names;
}

}  // namespace sphsand
