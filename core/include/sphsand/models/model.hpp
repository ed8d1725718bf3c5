// The constitutive-model interface of the engine.
//
// A model sees one material point at a time through a narrow, const (hence thread-safe) update:
//   update(stress, strain_increment, state)
// where `stress` arrives already rotated by the integrator (Jaumann, objectivity is the
// integrator's job) and leaves updated; `strain_increment` is sym(L) dt (tensor components);
// `state` is the model's per-particle state (kMaxState doubles stored by the engine in
// structure-of-arrays storage; the model names its entries with state_names()).
// Everything is in the engine's convention (types.hpp: Cauchy, tension positive); a model
// formulated in soil-mechanics terms converts inside its own update.
//
// A model class derives from ModelBase<Model> and writes non-virtual `update_point` and
// `wave_speed_point`; ModelBase provides the batch loops so that the per-particle call is
// inlined (no virtual dispatch inside the loop) and the loop runs through parallel.hpp's helpers.
//
// Adding a model (docs/models.md):
//   - one header here, models/<name>.hpp, with the parameter struct (kName = "<name>", the
//     members and for_each_parameter listing them by their schema names) and the class
//     <Name> (the CamelCase of <name>) deriving from ModelBase<Name>, with `using Params`,
//     a constructor that checks its parameters (require_parameter), name(), state_names(),
//     initial_state(), critical_friction_angle(), at_rest_coefficient(), update_point() and
//     wave_speed_point(); longer implementations may go to core/src/<name>*.cpp;
//   - its schema entry, bindings/sphsand/schemas/models/<name>.yaml: each parameter with its
//     type, range, unit, description and (if it has one) its default.
// The build lists the headers of this directory (the registry is generated from them) and the
// Python layer reads the schema entries; a test checks that the two name the same parameters.
// The engine's step uses step_all, a block of kBalanceBlock particles at a time: for each the
// integrator's ObjectiveStep (continuity and the Jaumann rotation, objective_step.hpp), then the
// model's update_block (by default update_point for each point; SIMSAND interleaves the
// returns of the block's points), then the wave speed (a particle's stress row is read and
// written by one thread once a step).
#pragma once

#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sphsand/objective_step.hpp"
#include "sphsand/parallel.hpp"
#include "sphsand/types.hpp"

namespace sphsand {

/// A parameter's value as the messages print it (shortest of the usual forms: 23, 0.95, 1e-09)
inline std::string parameter_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// A model's check of one parameter: the message names the key, the value and what is allowed
/// (the Python layer prefixes the scene path, material.parameters).
inline void require_parameter(bool ok, const char* key, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream msg;
  msg << key << " = " << value << "; allowed: " << allowed;
  throw std::invalid_argument(msg.str());
}

class ConstitutiveModel {
 public:
  virtual ~ConstitutiveModel() = default;
  virtual std::string name() const = 0;
  /// Names of the used state entries, in storage order (at most kMaxState).
  virtual std::vector<std::string> state_names() const = 0;
  /// Initial state for a particle that starts at `stress` (e.g. geostatic) at density `density`.
  virtual State initial_state(const Voigt6& stress, Real density) const = 0;
  /// One strain-driven increment at a single material point.
  virtual void update(Voigt6& stress, const Voigt6& strain_increment, State& state) const = 0;
  /// The friction angle (degrees) of the material at large strain, 0 for a model without one;
  /// the templates' plates take tan(phi / 2) as their default Coulomb friction.
  virtual Real critical_friction_angle() const = 0;
  /// K0 = sigma_h / sigma_v of the material at rest under its own weight (the templates'
  /// geostatic state): Jaky's 1 - sin(phi) for a frictional model, nu / (1 - nu) for an elastic one.
  virtual Real at_rest_coefficient() const = 0;
  /// Current P-wave speed sqrt((K + 4G/3)/rho) for the time-step criterion.
  virtual Real wave_speed(const Voigt6& stress, const State& state, Real density) const = 0;
  /// update() for n points, as the stress step hands them over (a block at a time); the result
  /// of each point is that of update() to the last bit.
  virtual void update_many(std::ptrdiff_t n, Voigt6* stress, const Voigt6* strain_increment,
                           State* state) const = 0;

  /// Batch forms over rows [0, n) of row-major blocks (stride 6 for stress, kMaxState for
  /// state).
  virtual void wave_speed_all(std::ptrdiff_t n, const Real* stress, const Real* state,
                              const Real* density, Real* speed) const = 0;
  /// The stress step of rows [0, n): step.prepare(i) (continuity, rotation, strain increment),
  /// the constitutive update, and the wave speed at the new state, particle by particle.
  /// `schedule` is the caller's (it keeps the per-block costs of the last call).
  virtual void step_all(std::ptrdiff_t n, const ObjectiveStep<2>& step, Real* stress, Real* state,
                        Real* speed, BalancedRanges& schedule) const = 0;
  virtual void step_all(std::ptrdiff_t n, const ObjectiveStep<3>& step, Real* stress, Real* state,
                        Real* speed, BalancedRanges& schedule) const = 0;
};

template <class Model>
class ModelBase : public ConstitutiveModel {
 public:
  void update(Voigt6& stress, const Voigt6& strain_increment, State& state) const override {
    self().update_point(stress, strain_increment, state);
  }
  Real wave_speed(const Voigt6& stress, const State& state, Real density) const override {
    return self().wave_speed_point(stress, state, density);
  }
  void update_many(std::ptrdiff_t n, Voigt6* stress, const Voigt6* strain_increment,
                   State* state) const override {
    self().update_block(n, stress, strain_increment, state);
  }
  /// The constitutive update of n points (the stress step hands over a block of kBalanceBlock);
  /// a model may replace it with one that interleaves the points' work, with the same result
  /// for each point, and must accept any n.
  void update_block(std::ptrdiff_t n, Voigt6* stress, const Voigt6* strain_increment,
                    State* state) const {
    for (std::ptrdiff_t k = 0; k < n; ++k) self().update_point(stress[k], strain_increment[k], state[k]);
  }
  void wave_speed_all(std::ptrdiff_t n, const Real* stress, const Real* state,
                      const Real* density, Real* speed) const override {
    for_each_particle(0, n, [&](std::ptrdiff_t i) {
      State st;
      for (int k = 0; k < kMaxState; ++k) st[k] = state[kMaxState * i + k];
      speed[i] = self().wave_speed_point(Eigen::Map<const Voigt6>(stress + 6 * i), st, density[i]);
    });
  }
  void step_all(std::ptrdiff_t n, const ObjectiveStep<2>& step, Real* stress, Real* state,
                Real* speed, BalancedRanges& schedule) const override {
    step_rows(n, step, stress, state, speed, schedule);
  }
  void step_all(std::ptrdiff_t n, const ObjectiveStep<3>& step, Real* stress, Real* state,
                Real* speed, BalancedRanges& schedule) const override {
    step_rows(n, step, stress, state, speed, schedule);
  }

 private:
  const Model& self() const { return static_cast<const Model&>(*this); }
  template <int D>
  void step_rows(std::ptrdiff_t n, const ObjectiveStep<D>& step, Real* stress, Real* state,
                 Real* speed, BalancedRanges& schedule) const {
    schedule.run_blocks(0, n, [&](std::ptrdiff_t a, std::ptrdiff_t z) {
      std::array<Voigt6, kBalanceBlock> s, strain;
      std::array<State, kBalanceBlock> st;
      for (std::ptrdiff_t i = a; i < z; ++i) {
        s[i - a] = Eigen::Map<const Voigt6>(stress + 6 * i);
        step.prepare(i, s[i - a], strain[i - a]);
        for (int k = 0; k < kMaxState; ++k) st[i - a][k] = state[kMaxState * i + k];
      }
      self().update_block(z - a, s.data(), strain.data(), st.data());
      for (std::ptrdiff_t i = a; i < z; ++i) {
        Eigen::Map<Voigt6>(stress + 6 * i) = s[i - a];
        for (int k = 0; k < kMaxState; ++k) state[kMaxState * i + k] = st[i - a][k];
        speed[i] = self().wave_speed_point(s[i - a], st[i - a], step.density[i]);
      }
    });
  }
};

}  // namespace sphsand
