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

struct Numerics {
  KernelKind kernel = KernelKind::wendland_c2;
  Real h_over_dx = 1.5;           ///< smoothing length ratio h/dx
  Real cfl = 0.2;                 ///< dt = cfl h / max(c_i + |v_i|)
  Real force_factor = 0.25;       ///< dt <= force_factor sqrt(h / max|a_i|)
  Real max_dt = std::numeric_limits<Real>::infinity();
  /// Fixed time step (s); 0 = adaptive. A fixed step is checked every step against the
  /// acoustic stability limit h / max(c_i + |v_i|) and the run stops when it exceeds it.
  Real time_step = 0.0;
  Real viscosity_alpha = 0.1;     ///< Monaghan artificial viscosity, linear term
  Real viscosity_beta = 0.0;      ///< quadratic term
  /// Floor of the wave speed the viscosity uses, c_i -> max(c_i, floor) (m/s); 0 = none. For
  /// separating what a model's stiffness floor does through the viscosity from what it does
  /// through the material; the time step keeps the model's own c_i.
  Real viscosity_wave_speed_floor = 0.0;
  /// Balsara's (1995) switch on the viscosity (Particles::viscosity_switch): Pi_ij scaled by
  /// (f_i + f_j) / 2, so that it acts in compression and fades in shear.
  bool viscosity_shear_switch = false;
  bool artificial_stress = false; ///< Gray, Monaghan & Swift (2001)
  Real artificial_stress_epsilon = 0.3;
  Real artificial_stress_exponent = 4.0;
  bool gradient_correction = true;   ///< Bonet & Lok (1999) corrected velocity gradient
  Real correction_floor = 0.2;       ///< smallest singular value of M for the correction
  Real damping = 0.0;             ///< viscous damping coefficient c_d (1/s): a -= c_d v
  int sort_interval = 50;         ///< re-sort material particles by cell every n steps
  /// Verlet skin as a fraction of the support 2h: the candidates within (1 + skin) 2h are kept
  /// until a particle has moved skin h; 0 = rebuilt every step. Changes the cost, not the result.
  Real neighbour_skin = 0.05;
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
