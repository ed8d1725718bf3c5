// Simulation<D>: what one step computes between the neighbour search and the drift (see
// simulation.hpp): the artificial stress
// (Gray, Monaghan & Swift 2001), the momentum equation's pair sums with the artificial viscosity
// (Bui et al. 2008, Eq. 37) and wall friction, the corrected velocity gradient (Bonet & Lok 1999)
// with the SPH continuity rate, and the density and stress update. Every loop gathers onto
// particle i, so the result does not depend on the thread count.
#include "sphsand/simulation.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "sphsand/parallel.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

template <int D>
void Simulation<D>::compute_artificial_stress() {
  artificial_.setZero(p_.n_total, D * D);
  const Real eps = spec_.numerics.artificial_stress_epsilon;
  for_each_particle(0, p_.n_total, [&](std::ptrdiff_t i) {
    if (!active_[i]) return;
    const Mat3 s = to_matrix(p_.sigma(i));
    const Real rho2 = p_.density[i] * p_.density[i];
    Eigen::SelfAdjointEigenSolver<MatD<D>> eig(s.template topLeftCorner<D, D>());
    Vec<D> r = Vec<D>::Zero();
    for (int a = 0; a < D; ++a) r[a] = eig.eigenvalues()[a] > 0 ? -eps * eig.eigenvalues()[a] / rho2 : 0;
    const MatD<D> R = eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
    Eigen::Map<MatD<D>>(artificial_.data() + D * D * i) = 0.5 * (R + R.transpose());
  });
}

template <int D>
void Simulation<D>::compute_forces() {
  const bool as = spec_.numerics.artificial_stress;
  if (as) compute_artificial_stress();
  // The corrected gradient enters the velocity gradient only. Used in the momentum equation too
  // (symmetrised, (C_i + C_j)/2), it conserves momentum and is consistent in the interior, but
  // it made free-surface particles unstable in the geostatic column (stress checkerboard of
  // +-50 rho g H at the top layer), so the force loop keeps the plain kernel gradient.
  // sigma / rho^2 of every particle once (each pair of the force loop reads two of them)
  stress_over_rho2_.resize(p_.n_total, D * D);
  for_each_particle(0, p_.n_total, [&](std::ptrdiff_t i) {
    const Real rho = p_.density[i];
    const MatD<D> s = to_matrix(p_.sigma(i)).template topLeftCorner<D, D>() / (rho * rho);
    Eigen::Map<MatD<D>>(stress_over_rho2_.data() + D * D * i) = s;
  });
  // the scene chooses the artificial-stress form once; the pair loop does not ask
  if (!as) force_loop<ArtificialStress::off>();
  else if (spec_.numerics.artificial_stress_exponent == 4.0) force_loop<ArtificialStress::fourth_power>();
  else force_loop<ArtificialStress::any_power>();
}

template <int D>
template <typename Simulation<D>::ArtificialStress Form>
void Simulation<D>::force_loop() {
  constexpr bool with_artificial_stress = Form != ArtificialStress::off;
  const Numerics& nm = spec_.numerics;
  const Real h = h_, eta2 = 0.01 * h_ * h_;
  const Real inv_wdx = 1.0 / w_dx_;
  const std::size_t n_walls = spec_.walls.size();
  const Real kick = 0.5 * (dt_previous_ + dt_);
  auto scaled = [this](std::ptrdiff_t i) {
    return Eigen::Map<const MatD<D>>(stress_over_rho2_.data() + D * D * i);
  };
  auto artificial = [this](std::ptrdiff_t i) {
    return Eigen::Map<const MatD<D>>(artificial_.data() + D * D * i);
  };
  for_each_particle(0, p_.n_soil, [&](std::ptrdiff_t i) {
    const Vec<D> vi = p_.v(i);
    const Vec<D> xi = p_.x(i);
    const Real rho_i = p_.density[i];
    const MatD<D> si = scaled(i);
    MatD<D> ri = MatD<D>::Zero();
    if constexpr (with_artificial_stress) ri = artificial(i);
    Vec<D> a_soil = Vec<D>::Zero(), a_visc = Vec<D>::Zero(), a_fric = Vec<D>::Zero();
    std::array<Vec<D>, kMaxWalls> a_wall;
    for (std::size_t w = 0; w < n_walls; ++w) a_wall[w].setZero();
    for (std::int32_t k = pairs_.begin(i); k < pairs_.end(i); ++k) {
      const std::int32_t j = pairs_.j[k];
      const Vec<D> dx = xi - p_.x(j);
      const Vec<D> grad = pairs_.grad(k, dx);
      const Real rho_j = p_.density[j];
      MatD<D> term = si + scaled(j);
      if constexpr (with_artificial_stress) {
        const Real ratio = pairs_.w[k] * inv_wdx;
        Real fij;
        if constexpr (Form == ArtificialStress::fourth_power) {  // the usual n = 4 (Gray et al. 2001)
          const Real r2 = ratio * ratio;
          fij = r2 * r2;
        } else {
          fij = std::pow(ratio, nm.artificial_stress_exponent);
        }
        term += fij * (ri + artificial(j));
      }
      Vec<D> a_pair = p_.mass[j] * (term * grad);
      const Vec<D> vij = vi - p_.v(j);
      const Real vr = vij.dot(dx);
      Vec<D> a_pair_visc = Vec<D>::Zero();
      if (vr < 0) {
        const Real mu = h * vr / (dx.squaredNorm() + eta2);
        const Real c_bar = 0.5 * (p_.wave_speed[i] + p_.wave_speed[j]);
        const Real rho_bar = 0.5 * (rho_i + rho_j);
        const Real pi = (-nm.viscosity_alpha * c_bar * mu + nm.viscosity_beta * mu * mu) / rho_bar;
        a_pair_visc = -p_.mass[j] * pi * grad;
      }
      if (j < p_.n_soil) {
        a_soil += a_pair;
        a_visc += a_pair_visc;
      } else {
        // a Coulomb wall's friction: the shear its dummies carry beyond the mirror image, the
        // work of a sliding dummy's booked as friction, a sticking one's as the wall's (the
        // reaction of a fixed boundary, as on a no_slip wall: it does reversible work)
        const WallSpec<D>& wall = spec_.walls[p_.wall[j]];
        if (wall.condition == WallCondition::coulomb) {  // the default no-slip base skips this
          const std::int32_t dummy = j - p_.n_soil;
          const Vec<D> a_pair_friction = p_.mass[j] * wall.normal.dot(grad) *
              Eigen::Map<const Vec<D>>(wall_friction_shear_.data() + D * dummy);
          if (wall_sticks_[dummy]) a_wall[p_.wall[j]] += a_pair_friction;
          else a_fric += a_pair_friction;
        }
        a_wall[p_.wall[j]] += a_pair + a_pair_visc;
      }
    }
    Vec<D> a = a_soil + a_visc + spec_.gravity;
    Vec<D> a_from_walls = Vec<D>::Zero();
    for (std::size_t w = 0; w < n_walls; ++w) a_from_walls += a_wall[w];
    const Vec<D> a_damp = -nm.damping * vi;
    a += a_from_walls + a_fric + a_damp;
    p_.acceleration.row(i) = a.transpose();
    // powers with the mean velocity over the kick, (v^{n-1/2} + v^{n+1/2}) / 2
    const Vec<D> v_mean = vi + 0.5 * kick * a;
    const Real m = p_.mass[i];
    power_stress_[i] = m * v_mean.dot(a_soil);
    power_viscous_[i] = m * v_mean.dot(a_visc);
    power_friction_[i] = m * v_mean.dot(a_fric);
    power_damping_[i] = m * v_mean.dot(a_damp);
    power_wall_[i] = m * v_mean.dot(a_from_walls);
  });
}

template <int D>
void Simulation<D>::compute_velocity_gradient(RowBlock<D * D>& L) {
  L.setZero(p_.n_soil, D * D);
  if (spec_.numerics.gradient_correction) velocity_gradient_loop<true>(L);
  else velocity_gradient_loop<false>(L);
}

template <int D>
template <bool Corrected>
void Simulation<D>::velocity_gradient_loop(RowBlock<D * D>& L) {
  using RowMat = Eigen::Matrix<Real, D, D, Eigen::RowMajor>;
  const Real floor2 = spec_.numerics.correction_floor * spec_.numerics.correction_floor;
  // V_j = m_j / rho_j once per particle, not a division in every pair
  volume_.resize(p_.n_total);
  for_each_particle(0, p_.n_total, [&](std::ptrdiff_t j) { volume_[j] = p_.mass[j] / p_.density[j]; });
  density_rate_.resize(p_.n_soil);
  for_each_particle(0, p_.n_soil, [&](std::ptrdiff_t i) {
    const Vec<D> vi = p_.v(i);
    const Vec<D> xi = p_.x(i);
    MatD<D> raw = MatD<D>::Zero(), M = MatD<D>::Zero();
    Real density_rate = 0;
    for (std::int32_t k = pairs_.begin(i); k < pairs_.end(i); ++k) {
      const std::int32_t j = pairs_.j[k];
      const Real volume = volume_[j];
      const Vec<D> dx = xi - p_.x(j);
      const Vec<D> grad = pairs_.grad(k, dx);
      const Vec<D> dv = p_.v(j) - vi;
      raw += volume * dv * grad.transpose();
      // the SPH continuity equation (Monaghan 1992; Bui et al. 2008):
      // D rho_i / Dt = sum_j m_j (v_i - v_j) . grad_i W_ij (see objective_step.hpp)
      density_rate -= p_.mass[j] * dv.dot(grad);
      if constexpr (Corrected) M -= volume * grad * dx.transpose();
    }
    density_rate_[i] = density_rate;
    if constexpr (Corrected) {
      // Bonet & Lok (1999) correction C_i = M_i^-1, in the same pass over the pairs, applied
      // only where the support is resolved in every direction: the smallest singular value of
      // M at least numerics.correction_floor (M = I in the interior; 0.50 normal to a flat free
      // surface and 0.25 at a right-angled corner, Wendland C2 at h/dx = 1.5). Elsewhere (spray,
      // a thin front, a line of particles) M^-1 amplifies the velocity gradient by up to
      // 1 / sigma_min while the momentum equation keeps the plain gradient: the two are no
      // longer energy-dual and the flow gains energy (ejected front particles).
      if (active_[i]) {
        Eigen::SelfAdjointEigenSolver<MatD<D>> eig;
        eig.computeDirect(M.transpose() * M, Eigen::EigenvaluesOnly);
        if (eig.eigenvalues()[0] >= floor2) raw = raw * M.inverse().transpose();
      }
    }
    Eigen::Map<RowMat>(L.data() + D * D * i) = raw;
  });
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


template class Simulation<2>;
template class Simulation<3>;

}  // namespace sphsand
