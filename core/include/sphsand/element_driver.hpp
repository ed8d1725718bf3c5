// Material-point driver: runs any model of the engine along a homogeneous strain path.
//   drained_triaxial   axial strain controlled, cell pressure sigma'_r = p0 held constant
//                      (mixed control: the lateral strain increment solves sigma'_r = p0)
//   undrained_triaxial isochoric: d eps_r = -d eps_a / 2
//   isotropic          d eps_a = d eps_r (equal compression in every direction)
// Axial direction = x (Voigt 0), lateral = y, z. Outputs are in the soil-mechanics convention:
// strains and stresses compression positive, q = sigma'_a - sigma'_r.
#pragma once

#include <string>
#include <vector>

#include "sphsand/models/model.hpp"

namespace sphsand {

enum class ElementKind { drained_triaxial, undrained_triaxial, isotropic };

ElementKind element_kind_from_name(const std::string& name);

struct ElementPath {
  std::vector<double> eps_a, eps_v, p, q;
  RowBlock<6> stress;           ///< sigma', compression positive
  RowBlock<kMaxState> state;
};

/// Starts from the isotropic state sigma' = p0 I (state from model.initial_state) and applies
/// `total` axial strain in increments of `increment`, recording every `record_every` steps.
ElementPath run_element_path(const ConstitutiveModel& model, ElementKind kind, double p0,
                             double total, double increment, long record_every);

}  // namespace sphsand
