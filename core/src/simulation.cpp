// Simulation<D>: construction, the step, the time step, the guards and the advance loop (see
// simulation.hpp). The methods of one step, a file each: the momentum equation
// (simulation_momentum.cpp) with the artificial stress (simulation_artificial_stress.cpp), the
// velocity gradient and continuity (simulation_velocity_gradient.cpp), the walls' physics
// (simulation_walls.cpp); the stress update is continuity and the Jaumann rotation
// (objective_step.hpp) followed by the model's update (models/).
#include "sphsand/simulation.hpp"

#include <chrono>
#include <cmath>
#include <sstream>


#include "sphsand/parallel.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

template <int D>
Simulation<D>::Simulation(SceneSpec<D> spec) : spec_(std::move(spec)) {
  const auto& s = spec_;
  if (!(s.spacing > 0)) throw std::invalid_argument("spacing must be > 0");
  if (!(s.density > 0)) throw std::invalid_argument("density must be > 0");
  if (s.positions.rows() == 0) throw std::invalid_argument("the scene has no material particles");
  if (s.walls.size() > static_cast<std::size_t>(kMaxWalls))
    throw std::invalid_argument("at most 8 walls are supported");
  model_ = make_model(s.model);
  h_ = s.numerics.h_over_dx * s.spacing;
  const std::ptrdiff_t n_soil = s.positions.rows();
  std::vector<RowBlock<D>> dummies;
  std::ptrdiff_t n_total = n_soil;
  for (const auto& w : s.walls) {
    dummies.push_back(wall_dummy_positions<D>(w, s.spacing));
    n_total += dummies.back().rows();
  }
  p_.resize(n_soil, n_total);
  const Real volume = std::pow(s.spacing, D);
  p_.position.topRows(n_soil) = s.positions;
  if (s.velocities.rows() == n_soil) p_.velocity.topRows(n_soil) = s.velocities;
  if (s.stresses.rows() == n_soil) p_.stress.topRows(n_soil) = s.stresses;
  p_.mass.setConstant(s.density * volume);
  p_.density.setConstant(s.density);
  for (std::ptrdiff_t i = 0; i < n_soil; ++i) {
    const State st = model_->initial_state(p_.sigma(i), s.density);
    for (int k = 0; k < kMaxState; ++k) p_.state(i, k) = st[k];
  }
  std::ptrdiff_t row = n_soil;
  for (std::size_t w = 0; w < dummies.size(); ++w)
    for (std::ptrdiff_t k = 0; k < dummies[w].rows(); ++k, ++row) {
      p_.position.row(row) = dummies[w].row(k);
      p_.wall[row] = static_cast<std::int32_t>(w);
    }
  for (std::ptrdiff_t i = 0; i < n_soil; ++i)
    for (int d = 0; d < D; ++d)
      if (!(p_.position(i, d) >= s.domain_lower[d] && p_.position(i, d) <= s.domain_upper[d]))
        throw std::invalid_argument("material particle outside the domain");
  active_.assign(n_total, 1);
  wall_friction_shear_.setZero(n_total - n_soil, D);
  dummy_friction_.assign(n_total - n_soil, DummyFriction::none);
  wall_velocity_.assign(s.walls.size(), Vec<D>::Zero());
  book_.resize(n_soil);
  contact_loss_.setZero(n_soil);
  with_kernel<D>(s.numerics.kernel, h_, [&](const auto& k) { w_dx_ = k.value(s.spacing); });
  update_walls_activity();
  verlet_.configure(2.0 * h_, s.numerics.neighbour_skin * 2.0 * h_);
  // the wall block is sorted by cell once (it moves rigidly); the material every sort_interval
  grid_.build(p_.position, active_, 2.0 * h_);
  if (n_total > n_soil) p_.permute(n_soil, grid_.sorted_order(n_soil, n_total));
  index_wall_dummies();
  model_->wave_speed_all(n_soil, p_.stress.data(), p_.state.data(), p_.density.data(),
                         p_.wave_speed.data());
  dt_ = stable_dt();
}

template <int D>
void Simulation<D>::set_clock(const Clock& c) {
  time_ = c.time;
  dt_ = c.dt;
  dt_previous_ = c.dt_previous;
  steps_ = c.steps;
  update_walls_activity();
}

template <int D>
void Simulation<D>::build_neighbours(bool allow_sort) {
  // the material is re-sorted by cell at fixed steps (not when the list happens to be
  // rebuilt), so the storage order, and with it every sum, is the same after a restart
  const bool sort_due = allow_sort && spec_.numerics.sort_interval > 0 &&
                        steps_ % spec_.numerics.sort_interval == 0;
  if (sort_due || verlet_.stale(p_.position, active_)) {
    const auto start = std::chrono::steady_clock::now();
    if (sort_due) {
      // sorted on cells of the support, not of the list: the order must not depend on the skin
      grid_.build(p_.position, active_, 2.0 * h_);
      p_.permute(0, grid_.sorted_order(0, p_.n_soil));
    }
    grid_.build(p_.position, active_, verlet_.cell_size());
    verlet_.rebuild(grid_, p_.position, active_, p_.n_soil);
    phase_times_.neighbour_rebuild +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  with_kernel<D>(spec_.numerics.kernel, h_, [&](const auto& kernel) {
    // W_ij is used by the wall dummies' interpolation and by the artificial stress only
    const std::ptrdiff_t values_from = spec_.numerics.artificial_stress ? 0 : p_.n_soil;
    verlet_.filter_pairs(p_.position, active_, kernel, values_from, pairs_);
  });
}

template <int D>
void Simulation<D>::drift() {
  const Real dt = dt_;
  for_each_particle(0, p_.n_soil, [&](std::ptrdiff_t i) {
    contact_loss_[i] = 0.0;
    p_.position.row(i) += dt * p_.velocity.row(i);
    wall_contact(i, dt);
  });
  for_each_particle(p_.n_soil, p_.n_total, [&](std::ptrdiff_t i) {
    p_.position.row(i) += dt * wall_velocity_[p_.wall[i]].transpose();
  });
}

template <int D>
void Simulation<D>::check_guards() const {
  const auto& lo = spec_.domain_lower;
  const auto& hi = spec_.domain_upper;
  auto problem = [&](std::ptrdiff_t i) -> const char* {
    const char* what = nullptr;
    if (!p_.velocity.row(i).allFinite()) what = "velocity is not finite";
    else if (!p_.stress.row(i).allFinite()) what = "stress is not finite";
    else if (!std::isfinite(p_.density[i]) || !(p_.density[i] > 0)) what = "density is not finite and positive";
    else if (!p_.position.row(i).allFinite()) what = "position is not finite";
    else
      for (int d = 0; d < D; ++d)
        if (p_.position(i, d) < lo[d] || p_.position(i, d) > hi[d]) what = "position left the domain";
    return what;
  };
  // the first offending particle in storage order, whatever the number of threads
  const std::ptrdiff_t i = find_first(0, p_.n_soil, [&](std::ptrdiff_t k) { return problem(k) != nullptr; });
  if (i < p_.n_soil) {
    std::ostringstream msg;
    msg << "step " << steps_ << ", t = " << time_ << " s: particle " << p_.id[i] << " " << problem(i)
        << " (x = " << p_.position.row(i) << ", v = " << p_.velocity.row(i) << ")";
    throw GuardError(msg.str());
  }
  if (guard_.armed) {
    const auto energy = reduce_sums<2>(0, p_.n_soil, [&](std::ptrdiff_t k, std::array<double, 2>& acc) {
      acc[0] += 0.5 * p_.mass[k] * p_.velocity.row(k).squaredNorm();
      acc[1] -= p_.mass[k] * spec_.gravity.dot(p_.x(k));
    });
    const Real kinetic = energy[0];
    const Real released = guard_.potential - energy[1];
    const Real supplied = std::max(released + std::max(ledger_.wall, 0.0), 0.0) + guard_.kinetic;
    if (kinetic > (1.0 + guard_.limit) * supplied + guard_.limit * guard_.scale) {
      std::ptrdiff_t fastest = 0;
      for (std::ptrdiff_t i = 1; i < p_.n_soil; ++i)
        if (p_.velocity.row(i).squaredNorm() > p_.velocity.row(fastest).squaredNorm()) fastest = i;
      std::ostringstream msg;
      msg << "step " << steps_ << ", t = " << time_ << " s: kinetic energy " << kinetic
          << " J exceeds the energy supplied " << supplied << " J by more than "
          << 100.0 * guard_.limit << " % (energy growth: the time step or the scheme is unstable); "
          << "fastest particle " << p_.id[fastest] << " (x = " << p_.position.row(fastest)
          << ", v = " << p_.velocity.row(fastest) << ")";
      throw GuardError(msg.str());
    }
  }
}

template <int D>
Real Simulation<D>::stable_dt() const {
  const Real signal = reduce_max(0, p_.n_soil, 0.0, [&](std::ptrdiff_t i) {
    return p_.wave_speed[i] + p_.velocity.row(i).norm();
  });
  const Real fixed = spec_.numerics.time_step;
  if (fixed > 0) {
    // the acoustic (Courant) limit of the leapfrog with the SPH operator: dt <= h / (c + |v|);
    // above it the scheme amplifies the shortest waves (measured: docs/method.md, Guards)
    if (signal > 0 && fixed > h_ / signal) {
      std::ptrdiff_t worst = 0;
      for (std::ptrdiff_t i = 0; i < p_.n_soil; ++i)
        if (p_.wave_speed[i] + p_.velocity.row(i).norm() == signal) { worst = i; break; }
      std::ostringstream msg;
      msg << "step " << steps_ << ", t = " << time_ << " s: particle " << p_.id[worst]
          << ": the fixed time step numerics.time_step = " << fixed
          << " s exceeds the stable time step h / (c + |v|) = " << h_ / signal << " s (c = "
          << p_.wave_speed[worst] << " m/s, |v| = " << p_.velocity.row(worst).norm()
          << " m/s); allowed: time_step <= " << h_ / signal << " s, or the adaptive step";
      throw GuardError(msg.str());
    }
    return fixed;
  }
  const Real amax = reduce_max(0, p_.n_soil, 0.0, [&](std::ptrdiff_t i) {
    return p_.acceleration.row(i).norm();
  });
  Real dt = spec_.numerics.max_dt;
  if (signal > 0) dt = std::min(dt, spec_.numerics.cfl * h_ / signal);
  if (amax > 0) dt = std::min(dt, spec_.numerics.force_factor * std::sqrt(h_ / amax));
  if (!std::isfinite(dt)) throw GuardError("no finite stable time step (no wave speed, no acceleration, no max_dt)");
  return dt;
}

namespace {

/// Wall-clock time of the step's phases: lap(phase) books the time since the last lap.
class PhaseClock {
 public:
  explicit PhaseClock(PhaseTimes& times) : times_(times), mark_(std::chrono::steady_clock::now()) {}
  void lap(double PhaseTimes::*phase) {
    const auto now = std::chrono::steady_clock::now();
    times_.*phase += std::chrono::duration<double>(now - mark_).count();
    mark_ = now;
  }

 private:
  PhaseTimes& times_;
  std::chrono::steady_clock::time_point mark_;
};

}  // namespace

template <int D>
void Simulation<D>::step() {
  // the leapfrog of Yin et al. (2018), Eq. 5: forces at n, kick to n + 1/2, the rates with the
  // new velocities, stress and density to n + 1, drift to n + 1
  PhaseClock clock(phase_times_);
  update_walls_activity();
  build_neighbours(true);
  clock.lap(&PhaseTimes::neighbours);
  fill_walls(false);
  compute_forces();
  clock.lap(&PhaseTimes::forces);
  const Real kick = 0.5 * (dt_previous_ + dt_);  // v^{n+1/2} = v^{n-1/2} + (dt_{n-1} + dt_n)/2 a^n
  for_each_particle(0, p_.n_soil, [&](std::ptrdiff_t i) {
    p_.velocity.row(i) += kick * p_.acceleration.row(i);
  });
  clock.lap(&PhaseTimes::integration);
  fill_walls(true);
  compute_velocity_gradient(grad_v_);
  if (spec_.numerics.viscosity_shear_switch) update_viscosity_switch(grad_v_);
  clock.lap(&PhaseTimes::velocity_gradient);
  const auto power = step_power();  // with sigma^n, before the stress update
  clock.lap(&PhaseTimes::integration);
  update_density_and_stress(grad_v_);
  clock.lap(&PhaseTimes::stress_update);
  drift();
  book_energy(power, kick);
  time_ += dt_;
  ++steps_;
  check_guards();
  clock.lap(&PhaseTimes::integration);
  dt_previous_ = dt_;
  dt_ = stable_dt();
  clock.lap(&PhaseTimes::integration);
  ++phase_times_.steps;
}

template <int D>
std::array<double, 1 + kPowers> Simulation<D>::step_power() const {
  // the stress power with sigma^n and D^{n+1/2}, and the powers the force loop booked per particle
  return reduce_sums<1 + kPowers>(0, p_.n_soil, [&](std::ptrdiff_t i, std::array<double, 1 + kPowers>& acc) {
    const MatD<D> Li = Eigen::Map<const MatD<D>>(grad_v_.data() + D * D * i).transpose();
    const MatD<D> s = to_matrix(p_.sigma(i)).template topLeftCorner<D, D>();
    acc[0] += p_.mass[i] / p_.density[i] * (s.cwiseProduct(0.5 * (Li + Li.transpose()))).sum();
    for (int k = 0; k < kPowers; ++k) {
      const auto& entry = EnergyBook::kEntries[k];
      acc[1 + k] += entry.sign * book_[entry.power][i];
    }
  });
}

template <int D>
void Simulation<D>::book_energy(const std::array<double, 1 + kPowers>& power, Real kick) {
  ledger_.internal += dt_ * power[0];
  for (int k = 0; k < kPowers; ++k) ledger_.*EnergyBook::kEntries[k].term += kick * power[1 + k];
  ledger_.contact += reduce_sums<1>(0, p_.n_soil, [&](std::ptrdiff_t i, std::array<double, 1>& acc) {
    acc[0] += contact_loss_[i];
  })[0];
}

template <int D>
void Simulation<D>::update_density_and_stress(const RowBlock<D * D>& L) {
  // continuity and the Jaumann rotation (objective_step.hpp), the constitutive update and the
  // wave speed at the new state, particle by particle in one pass
  ObjectiveStep<D> objective;
  objective.velocity_gradient = L.data();
  objective.dt = dt_;
  objective.density = p_.density.data();
  objective.density_rate = density_rate_.data();
  model_->step_all(p_.n_soil, objective, p_.stress.data(), p_.state.data(), p_.wave_speed.data(),
                   stress_schedule_);
}

template <int D>
long Simulation<D>::advance(Real t_target, long max_steps,
                            const std::function<void(long, Real)>& progress, long every) {
  long done = 0;
  while (time_ < t_target && done < max_steps) {
    const Real natural = dt_;
    const Real remaining = t_target - time_;
    // land exactly on t_target: the last step is shortened, or the last two share the rest
    const bool last = remaining <= natural;
    if (last) dt_ = remaining;
    else if (remaining < 2.0 * natural) dt_ = 0.5 * remaining;
    step();
    if (last) time_ = t_target;
    ++done;
    if (progress && every > 0 && done % every == 0) progress(steps_, time_);
  }
  return done;
}

template <int D>
Real Simulation<D>::kinetic_energy() const {
  return reduce_sums<1>(0, p_.n_soil, [&](std::ptrdiff_t i, std::array<double, 1>& acc) {
    acc[0] += 0.5 * p_.mass[i] * p_.velocity.row(i).squaredNorm();
  })[0];
}

template <int D>
Real Simulation<D>::potential_energy() const {
  return reduce_sums<1>(0, p_.n_soil, [&](std::ptrdiff_t i, std::array<double, 1>& acc) {
    acc[0] -= p_.mass[i] * spec_.gravity.dot(p_.x(i));
  })[0];
}

template <int D>
RowBlock<D * D> Simulation<D>::velocity_gradient() {
  update_walls_activity();
  build_neighbours(false);
  fill_walls(false);
  RowBlock<D * D> L;
  compute_velocity_gradient(L);
  return L;
}

template <int D>
void Simulation<D>::zero_velocities() {
  p_.velocity.setZero();
  p_.acceleration.setZero();
  dt_previous_ = 0;
  dt_ = stable_dt();
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sphsand
