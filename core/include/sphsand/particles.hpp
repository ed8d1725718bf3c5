// Particle storage: structure of arrays, one contiguous block per field.
//
// The first n_soil rows are material (soil) particles, the remaining rows are the dummy
// particles of the walls (walls.hpp). Every field is an Eigen row-major block so that Python
// sees it as a C-contiguous NumPy array without a copy. The material block is re-sorted by cell
// every few steps (neighbours.hpp) for memory locality; `id` keeps each particle's original
// index, so that outputs can always be given in the original order.
#pragma once

#include <cstdint>
#include <vector>

#include "sphsand/types.hpp"

namespace sphsand {

template <int D>
struct Particles {
  std::ptrdiff_t n_soil = 0;  ///< material particles occupy rows [0, n_soil)
  std::ptrdiff_t n_total = 0; ///< wall dummy particles occupy rows [n_soil, n_total)

  RowBlock<D> position;       ///< m
  RowBlock<D> velocity;       ///< m/s, the leapfrog half-step velocity v^{n+1/2}
  RowBlock<D> acceleration;   ///< m/s^2, at the last force evaluation
  Column mass;                ///< kg (per unit thickness in 2D: kg/m)
  Column density;             ///< kg/m^3
  RowBlock<6> stress;         ///< Pa, Cauchy, tension positive, Voigt order of types.hpp
  RowBlock<kMaxState> state;  ///< constitutive state, meaning given by the model's state_names()
  Column wave_speed;          ///< m/s, current P-wave speed from the model (walls: copied)
  /// Balsara's factor on the viscosity (Simulation::update_viscosity_switch); 1 before the first
  /// velocity gradient, and always when numerics.viscosity_shear_switch is off
  Column viscosity_switch;
  IndexColumn id;             ///< original index of the particle
  IndexColumn wall;           ///< -1 for soil, otherwise the index of the wall the dummy belongs to

  /// f(name, member) for every field, by the names Python sees: the one list that resize,
  /// permute, the bindings' views and the checkpoint's restore all go through.
  template <class F>
  static void for_each_field(F&& f) {
    f("position", &Particles::position);
    f("velocity", &Particles::velocity);
    f("acceleration", &Particles::acceleration);
    f("stress", &Particles::stress);
    f("density", &Particles::density);
    f("mass", &Particles::mass);
    f("state", &Particles::state);
    f("wave_speed", &Particles::wave_speed);
    f("viscosity_switch", &Particles::viscosity_switch);
    f("id", &Particles::id);
    f("wall", &Particles::wall);
  }

  /// Every field sized for `total` rows, the first `soil` of them material: zero, but the
  /// viscosity switch (1: off until the first velocity gradient), `id` (the row) and `wall` (-1).
  void resize(std::ptrdiff_t soil, std::ptrdiff_t total) {
    n_soil = soil;
    n_total = total;
    for_each_field([&](const char*, auto member) {
      auto& field = this->*member;
      field.setZero(total, field.ColsAtCompileTime);
    });
    viscosity_switch.setOnes(total);
    for (std::ptrdiff_t i = 0; i < total; ++i) {
      id[i] = static_cast<std::int32_t>(i);
      wall[i] = -1;
    }
  }

  Vec<D> x(std::ptrdiff_t i) const { return position.row(i).transpose(); }
  Vec<D> v(std::ptrdiff_t i) const { return velocity.row(i).transpose(); }
  Voigt6 sigma(std::ptrdiff_t i) const { return stress.row(i).transpose(); }

  /// Reorders rows [begin, begin + order.size()) so that new row begin + k holds old row
  /// begin + order[k]. Applied to every field of for_each_field, so no field can be forgotten.
  void permute(std::ptrdiff_t begin, const std::vector<std::int32_t>& order) {
    for_each_field([&](const char*, auto member) { permute_rows(this->*member, begin, order); });
  }

 private:
  template <class M>
  static void permute_rows(M& m, std::ptrdiff_t begin, const std::vector<std::int32_t>& order) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(order.size());
    M copy = m.middleRows(begin, n);
    for (std::ptrdiff_t k = 0; k < n; ++k) m.row(begin + k) = copy.row(order[k]);
  }
};

}  // namespace sphsand
