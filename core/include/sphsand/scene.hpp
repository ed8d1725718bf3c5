// Typed scene description handed to the engine by the Python boundary, which has already
// validated every value against the schema (bindings/sphsand/schemas/scene.schema.yaml).
// The engine re-checks only what it needs to stay safe and throws std::invalid_argument.
#pragma once

#include <limits>
#include <vector>

#include "sphsand/kernels.hpp"
#include "sphsand/models/registry.hpp"
#include "sphsand/types.hpp"
#include "sphsand/walls.hpp"

namespace sphsand {

/// The numerical scheme's settings. Their defaults live in the scene schema only
/// (schemas/scene.schema.yaml, `numerics`); the bindings fill every field from the resolved
/// scene (bindings/convert.cpp, by the key lists below), so a value here is never a default.
struct Numerics {
  KernelKind kernel = KernelKind::wendland_c2;
  Real h_over_dx = 0;             ///< smoothing length ratio h/dx
  Real cfl = 0;                   ///< dt = cfl h / max(c_i + |v_i|)
  Real force_factor = 0;          ///< dt <= force_factor sqrt(h / max|a_i|)
  Real max_dt = std::numeric_limits<Real>::infinity();  ///< upper bound of dt (infinite: none)
  /// Fixed time step (s); 0 = adaptive. A fixed step is checked every step against the
  /// acoustic stability limit h / max(c_i + |v_i|) and the run stops when it exceeds it.
  Real time_step = 0;
  Real viscosity_alpha = 0;       ///< Monaghan artificial viscosity, linear term
  Real viscosity_beta = 0;        ///< quadratic term
  /// Floor of the wave speed the viscosity uses, c_i -> max(c_i, floor) (m/s); 0 = none. For
  /// separating what a model's stiffness floor does through the viscosity from what it does
  /// through the material; the time step keeps the model's own c_i.
  Real viscosity_wave_speed_floor = 0;
  /// Balsara's (1995) switch on the viscosity (Particles::viscosity_switch): Pi_ij scaled by
  /// (f_i + f_j) / 2, so that it acts in compression and fades in shear.
  bool viscosity_shear_switch = false;
  bool artificial_stress = false; ///< Gray, Monaghan & Swift (2001)
  Real artificial_stress_epsilon = 0;
  Real artificial_stress_exponent = 0;
  bool gradient_correction = false;  ///< Bonet & Lok (1999) corrected velocity gradient
  Real correction_floor = 0;         ///< smallest singular value of M for the correction
  Real damping = 0;               ///< viscous damping coefficient c_d (1/s): a -= c_d v
  int sort_interval = 0;          ///< re-sort material particles by cell every n steps
  /// Verlet skin as a fraction of the support 2h: the candidates within (1 + skin) 2h are kept
  /// until a particle has moved skin h; 0 = rebuilt every step. Changes the cost, not the result.
  Real neighbour_skin = 0;

  /// f(key, member) for every number the scene gives (the schema's keys under `numerics`)
  template <class F>
  static void for_each_number(F&& f) {
    f("h_over_dx", &Numerics::h_over_dx);
    f("cfl", &Numerics::cfl);
    f("force_factor", &Numerics::force_factor);
    f("viscosity_alpha", &Numerics::viscosity_alpha);
    f("viscosity_beta", &Numerics::viscosity_beta);
    f("viscosity_wave_speed_floor", &Numerics::viscosity_wave_speed_floor);
    f("artificial_stress_epsilon", &Numerics::artificial_stress_epsilon);
    f("artificial_stress_exponent", &Numerics::artificial_stress_exponent);
    f("correction_floor", &Numerics::correction_floor);
    f("damping", &Numerics::damping);
    f("neighbour_skin", &Numerics::neighbour_skin);
  }
  /// f(key, member) for every switch
  template <class F>
  static void for_each_switch(F&& f) {
    f("viscosity_shear_switch", &Numerics::viscosity_shear_switch);
    f("artificial_stress", &Numerics::artificial_stress);
    f("gradient_correction", &Numerics::gradient_correction);
  }
};

template <int D>
struct SceneSpec {
  Real spacing = 0;                   ///< initial particle spacing dx, m
  Real density = 0;                   ///< initial material density, kg/m^3
  Vec<D> gravity = Vec<D>::Zero();    ///< m/s^2
  Vec<D> domain_lower = Vec<D>::Zero();  ///< a particle leaving this box stops the run
  Vec<D> domain_upper = Vec<D>::Zero();
  Numerics numerics;
  ModelParams model;
  RowBlock<D> positions;              ///< material particle positions (N, D)
  RowBlock<D> velocities;             ///< optional (N, D) initial velocities (empty: zero)
  RowBlock<6> stresses;               ///< optional (N, 6) initial stresses (empty: zero)
  std::vector<WallSpec<D>> walls;
};

}  // namespace sphsand
