// Simulation<D>::compute_forces: the SPH momentum equation of Bui et al. (2008), Eq. 37:
// dv_i/dt = sum_j m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2 + Pi_ij I + f_ij^n (R_i + R_j)) . grad_i W_ij + g, with Monaghan's artificial viscosity Pi_ij
// (Monaghan 1992; its wave speed the models' c_i, or max(c_i, floor) as a diagnostic; optionally
// scaled by the switch of Balsara (1995), J. Comput. Phys. 121, against viscosity in shear) and the
// artificial stress R (simulation_artificial_stress.cpp); a wall dummy's pair adds the Coulomb
// friction its wall carries (simulation_walls.cpp). The powers of each term
// are booked per particle for the energy ledger. Gather style: each i writes only its own rows.
#include "sphsand/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "sphsand/parallel.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

template <int D>
void Simulation<D>::update_viscosity_switch(const RowBlock<D * D>& L) {
  // f_i = |div v| / (|div v| + |curl v| + 1e-4 c_i / h): near 1 in compression or expansion,
  // near 0 in shear and rotation; the small term keeps it finite where the material is at rest
  const Real h = h_;
  for_each_particle(0, p_.n_soil, [&](std::ptrdiff_t i) {
    const MatD<D> Li = Eigen::Map<const MatD<D>>(L.data() + D * D * i).transpose();
    const Real divergence = std::abs(Li.trace());
    Real curl = 0;
    if constexpr (D == 2) {
      curl = std::abs(Li(1, 0) - Li(0, 1));
    } else {
      curl = Vec3(Li(2, 1) - Li(1, 2), Li(0, 2) - Li(2, 0), Li(1, 0) - Li(0, 1)).norm();
    }
    p_.viscosity_switch[i] = divergence / (divergence + curl + 1e-4 * p_.wave_speed[i] / h);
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
  // the viscosity's wave speeds: the models' own, or with the scene's floor (a diagnostic)
  const Real* wave_speed = p_.wave_speed.data();
  if (const Real floor = spec_.numerics.viscosity_wave_speed_floor; floor > 0) {
    viscosity_wave_speed_.resize(p_.n_total);
    for_each_particle(0, p_.n_total, [&](std::ptrdiff_t i) {
      viscosity_wave_speed_[i] = std::max(p_.wave_speed[i], floor);
    });
    wave_speed = viscosity_wave_speed_.data();
  }
  // the scene chooses the artificial-stress form once; the pair loop does not ask
  if (!as) force_loop<ArtificialStress::off>(wave_speed);
  else if (spec_.numerics.artificial_stress_exponent == 4.0) force_loop<ArtificialStress::fourth_power>(wave_speed);
  else force_loop<ArtificialStress::any_power>(wave_speed);
}

template <int D>
template <typename Simulation<D>::ArtificialStress Form>
void Simulation<D>::force_loop(const Real* wave_speed) {
  constexpr bool with_artificial_stress = Form != ArtificialStress::off;
  const Numerics& nm = spec_.numerics;
  const Real h = h_, eta2 = 0.01 * h_ * h_;
  const Real inv_wdx = 1.0 / w_dx_;
  const std::size_t n_walls = spec_.walls.size();
  const bool switched = nm.viscosity_shear_switch;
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
        const Real c_bar = 0.5 * (wave_speed[i] + wave_speed[j]);
        const Real rho_bar = 0.5 * (rho_i + rho_j);
        Real pi = (-nm.viscosity_alpha * c_bar * mu + nm.viscosity_beta * mu * mu) / rho_bar;
        // a wall dummy's pair takes the material particle's factor
        if (switched) pi *= j < p_.n_soil ? 0.5 * (p_.viscosity_switch[i] + p_.viscosity_switch[j])
                                          : p_.viscosity_switch[i];
        a_pair_visc = -p_.mass[j] * pi * grad;
      }
      if (j < p_.n_soil) {
        a_soil += a_pair;
        a_visc += a_pair_visc;
      } else {
        // a Coulomb wall's friction: the shear its dummies carry beyond the mirror image, the
        // work of a sliding dummy's booked as friction, a sticking one's as the wall's (the
        // reaction of a fixed boundary, as on a no_slip wall: it does reversible work)
        const std::int32_t dummy = j - p_.n_soil;
        const DummyFriction friction = dummy_friction_[dummy];
        if (friction != DummyFriction::none) {  // a wall without a friction law skips this
          const Vec<D> a_pair_friction = p_.mass[j] * spec_.walls[p_.wall[j]].normal.dot(grad) *
              Eigen::Map<const Vec<D>>(wall_friction_shear_.data() + D * dummy);
          if (friction == DummyFriction::sticks) a_wall[p_.wall[j]] += a_pair_friction;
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
    book_[Power::stress][i] = m * v_mean.dot(a_soil);
    book_[Power::viscous][i] = m * v_mean.dot(a_visc);
    book_[Power::friction][i] = m * v_mean.dot(a_fric);
    book_[Power::damping][i] = m * v_mean.dot(a_damp);
    book_[Power::wall][i] = m * v_mean.dot(a_from_walls);
  });
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sphsand
