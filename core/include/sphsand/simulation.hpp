// The explicit SPH solid-mechanics integrator of Bui, Fukagawa, Sako & Ohno (2008) with the
// central-difference (leapfrog) update of Yin et al. (2018), Eq. 5:
//   v^{n+1/2} = v^{n-1/2} + (dt_{n-1} + dt_n)/2 a^n,   x^{n+1} = x^n + dt_n v^{n+1/2}.
// One step (Simulation::step) reads like the algorithm:
//   neighbours and pair data at x^n -> wall dummies filled -> forces a^n from sigma^n -> kick ->
//   dummies refilled with v^{n+1/2} -> velocity gradient -> continuity -> Jaumann rotation and
//   constitutive update (sigma^{n+1}) -> drift (x^{n+1}) -> guards -> next dt.
// Momentum: Dv_i/Dt = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I
//                     + f_ij^n (R_i + R_j)) . grad_i W_ij + g   (Bui et al. 2008, Eq. 37).
// Velocity gradient: L_i = sum_j (m_j/rho_j) (v_j - v_i) (x) grad_i W_ij.
// Kernel-gradient correction (Bonet & Lok 1999), optional: C_i = M_i^{-1} with
// M_i = sum_j (m_j/rho_j) grad_i W_ij (x) (x_j - x_i); then L_i uses C_i grad_i W_ij (exact for
// linear fields); the momentum equation keeps the plain kernel gradient (simulation_momentum.cpp,
// compute_forces, says why).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sphsand/models/model.hpp"
#include "sphsand/neighbours.hpp"
#include "sphsand/particles.hpp"
#include "sphsand/scene.hpp"
#include "sphsand/wall_conditions.hpp"

namespace sphsand {

/// Thrown by the per-step guards: names the step, time, particle and quantity.
class GuardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Time integrals of the power of each force group on the material (J, per metre in 2D).
/// The work of each force group is integrated with the leapfrog's own velocities (the mean of
/// v^{n-1/2} and v^{n+1/2} over the kick interval), so that
///   KE + PE + stress + viscous + friction + damping + contact - wall = KE_0 + PE_0
/// holds up to round-off: the energy budget closes by construction of the scheme, and its
/// residual measures the integrator. `internal` is the constitutive side, sum V sigma:D dt;
/// its difference from `stress` measures how far the discrete velocity gradient and the
/// momentum equation are from exact energy duality (walls, kernel correction, m_j/rho_j).
struct EnergyLedger {
  Real internal = 0;   ///< integral of sum V sigma:D dt (stress power: stored + plastic)
  Real stress = 0;     ///< work done against the material-material stress forces
  Real viscous = 0;    ///< dissipated by artificial viscosity
  Real friction = 0;   ///< dissipated by wall friction
  Real damping = 0;    ///< removed by viscous damping
  Real wall = 0;       ///< work done on the material by wall pressure forces
  Real contact = 0;    ///< kinetic energy removed by the rigid wall-contact constraint
};

/// The powers the force loop books per material particle (W; per metre in 2D), by name.
enum class Power : int { stress, viscous, friction, damping, wall };
inline constexpr int kPowers = 5;

/// The per-particle power columns of one step, indexed by Power, and how each enters the
/// ledger: the work of the stress, viscous, friction and damping forces is booked as dissipated
/// (the power's negative), the walls' as done on the material.
struct EnergyBook {
  std::array<Column, kPowers> columns;

  Column& operator[](Power p) { return columns[static_cast<int>(p)]; }
  const Column& operator[](Power p) const { return columns[static_cast<int>(p)]; }
  void resize(std::ptrdiff_t n) {
    for (auto& c : columns) c.setZero(n);
  }

  struct Entry {
    Power power;
    Real EnergyLedger::*term;
    Real sign;
  };
  static constexpr std::array<Entry, kPowers> kEntries{{
      {Power::stress, &EnergyLedger::stress, -1.0},
      {Power::viscous, &EnergyLedger::viscous, -1.0},
      {Power::friction, &EnergyLedger::friction, -1.0},
      {Power::damping, &EnergyLedger::damping, -1.0},
      {Power::wall, &EnergyLedger::wall, 1.0},
  }};
};

/// Wall-clock seconds spent in each phase of step() since the last reset (benchmarks/).
struct PhaseTimes {
  double neighbours = 0;         ///< wall activity, cell grid, re-sort, pair list
  double neighbour_rebuild = 0;  ///< of which: re-sort, cell grid and candidate (Verlet) list
  double forces = 0;             ///< wall dummies (stress), corrections, momentum equation
  double velocity_gradient = 0;  ///< wall dummies (velocity), L_i
  double stress_update = 0;      ///< continuity, Jaumann rotation, constitutive update, wave speeds
  double integration = 0;        ///< kick, drift with wall contact, energy ledger, guards, next dt
  long steps = 0;
};

template <int D>
class Simulation {
 public:
  explicit Simulation(SceneSpec<D> spec);

  void step();
  /// Steps until time() reaches t_target exactly (the last step is shortened) or max_steps.
  /// `progress(steps, time)` is called every `every` steps from the calling thread; a
  /// non-empty callback may throw to abort.
  long advance(Real t_target, long max_steps, const std::function<void(long, Real)>& progress,
               long every);

  Real time() const { return time_; }
  Real dt() const { return dt_; }
  long steps() const { return steps_; }
  Real smoothing_length() const { return h_; }
  const SceneSpec<D>& spec() const { return spec_; }
  const ConstitutiveModel& model() const { return *model_; }
  Particles<D>& particles() { return p_; }
  const Particles<D>& particles() const { return p_; }
  const PairList<D>& pairs() const { return pairs_; }
  const EnergyLedger& ledger() const { return ledger_; }
  const PhaseTimes& phase_times() const { return phase_times_; }
  void reset_phase_times() { phase_times_ = PhaseTimes{}; }

  Real kinetic_energy() const;
  Real potential_energy() const;  ///< -sum m g.x over the material
  /// Velocity gradient L (row-major D x D per particle) of the material from the current
  /// velocities and positions (rebuilds neighbours; for tests and probes).
  RowBlock<D * D> velocity_gradient();
  /// Sets all material velocities to zero and restarts the leapfrog (after a geostatic stage).
  void zero_velocities();
  void set_damping(Real c) { spec_.numerics.damping = c; }
  /// Arms the per-step energy-growth guard (the runner does so at the release): the kinetic
  /// energy may not exceed (1 + limit) (released potential energy + wall work + kinetic energy at
  /// release) + limit * scale, with scale an energy scale of the scene (m g H).
  void arm_energy_guard(Real potential_at_release, Real kinetic_at_release, Real limit, Real scale) {
    guard_ = {true, potential_at_release, kinetic_at_release, limit, scale};
  }

  // Restart support: everything that evolves, beyond the particle arrays.
  struct Clock { Real time, dt, dt_previous; long steps; };
  Clock clock() const { return {time_, dt_, dt_previous_, steps_}; }
  void set_clock(const Clock& c);
  void set_ledger(const EnergyLedger& l) { ledger_ = l; }
  /// Forces a rebuild of the neighbour candidates at the next step (after positions were set).
  void invalidate_neighbours() { verlet_.invalidate(); }
  /// How often the neighbour candidates were rebuilt, and how many there are (benchmarks).
  long neighbour_builds() const { return verlet_.builds(); }
  std::size_t n_candidates() const { return verlet_.size(); }

 private:
  void update_walls_activity();
  /// The pairs of this step (Verlet list, rebuilt when stale; the material re-sorted by cell
  /// every sort_interval steps when allow_sort).
  void build_neighbours(bool allow_sort);
  /// The dummies' rows of each wall (after the wall block's sort), for fill_walls.
  void index_wall_dummies();
  /// Every active dummy's velocity (and with !velocity_only its stress, density, wave speed and
  /// a Coulomb wall's friction) from the material around it, wall by wall with the wall's
  /// condition (wall_conditions.hpp; simulation_walls.cpp).
  void fill_walls(bool velocity_only);
  /// The Shepard sums at one dummy: weights, velocity, wave speed, density, stress; with
  /// FrictionWeights also m_f |n . grad W| and the velocity weighted by it.
  struct DummyAverage {
    Real weight = 0, wave_speed = 0, density = 0, friction_weight = 0;
    Vec<D> velocity = Vec<D>::Zero(), friction_weighted_velocity = Vec<D>::Zero();
    Voigt6 stress = Voigt6::Zero();
  };
  template <bool FrictionWeights>
  DummyAverage interpolate_at_dummy(std::ptrdiff_t d, bool velocity_only) const;
  template <class Condition>
  void fill_wall(std::size_t w, bool velocity_only);
  void compute_forces();
  /// The artificial-stress form of the force loop, fixed at compile time.
  enum class ArtificialStress { off, fourth_power, any_power };
  /// `wave_speed`: the c_i of the artificial viscosity (the models', or floored).
  template <ArtificialStress Form>
  void force_loop(const Real* wave_speed);
  void compute_artificial_stress();
  void compute_velocity_gradient(RowBlock<D * D>& L);
  template <bool Corrected>
  void velocity_gradient_loop(RowBlock<D * D>& L);  ///< with the Bonet-Lok correction or not
  void update_density_and_stress(const RowBlock<D * D>& L);
  /// Balsara's factor of every material particle from L (simulation_momentum.cpp).
  void update_viscosity_switch(const RowBlock<D * D>& L);
  /// The step's powers for the ledger: the stress power, then those the force loop booked.
  /// the stress power (entry 0), then the book's powers in the order of EnergyBook::kEntries
  std::array<double, 1 + kPowers> step_power() const;
  void book_energy(const std::array<double, 1 + kPowers>& power, Real kick);
  void drift();
  /// The rigid contact backstop of material particle i after its drift by dt (simulation_walls.cpp).
  void wall_contact(std::ptrdiff_t i, Real dt);
  void check_guards() const;
  Real stable_dt() const;

  SceneSpec<D> spec_;
  std::shared_ptr<const ConstitutiveModel> model_;
  Particles<D> p_;
  CellGrid<D> grid_;
  VerletList<D> verlet_;
  PairList<D> pairs_;
  std::vector<char> active_;
  std::vector<Vec<D>> wall_velocity_;  ///< per wall at the current time
  RowBlock<D * D> artificial_;         ///< R_i, D x D (only when enabled)
  RowBlock<D * D> stress_over_rho2_;   ///< sigma_i / rho_i^2, D x D, for the force loop
  RowBlock<D * D> grad_v_;
  Column volume_;                      ///< m_i / rho_i, for the velocity-gradient pass
  Column viscosity_wave_speed_;        ///< max(c_i, numerics.viscosity_wave_speed_floor), when set
  Column density_rate_;                ///< D rho_i / Dt of the SPH continuity equation
  /// per dummy (row w - n_soil): a Coulomb wall's friction shear over rho_w^2 (a tangential
  /// vector) and whether it sticks or slides (fill_walls decides; the velocity-only refill and
  /// the force loop read it; none on a wall without a friction law)
  RowBlock<D> wall_friction_shear_;
  std::vector<DummyFriction> dummy_friction_;
  std::vector<std::vector<std::int32_t>> dummies_of_wall_;
  Column contact_loss_;                ///< per particle, this step (drift)
  EnergyBook book_;                    ///< this step's per-particle powers (the force loop's)
  Real h_ = 0, w_dx_ = 0;
  Real time_ = 0, dt_ = 0, dt_previous_ = 0;
  long steps_ = 0;
  EnergyLedger ledger_;
  PhaseTimes phase_times_;
  BalancedRanges stress_schedule_;  ///< the stress step's cost-balanced ranges (parallel.hpp)
  struct EnergyGuard { bool armed = false; Real potential = 0, kinetic = 0, limit = 0, scale = 0; };
  EnergyGuard guard_;
};

}  // namespace sphsand
