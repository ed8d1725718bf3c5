// Simulation<D>: the walls' physics in one place (see walls.hpp): which walls stand and how fast
// they move, the dummy particles' state each step (Adami, Hu & Adams 2012; the stress form of
// Hu et al. 2021; Coulomb's law at the plane for plates, docs/method.md, Walls), and the rigid
// contact backstop that keeps material particles off the wall planes. Every loop gathers onto
// the particle it writes, so the result does not depend on the thread count.
#include "sphsand/simulation.hpp"

#include <cmath>

#include "sphsand/parallel.hpp"
#include "sphsand/tensor.hpp"

namespace sphsand {

template <int D>
void Simulation<D>::update_walls_activity() {
  for (std::size_t w = 0; w < spec_.walls.size(); ++w)
    wall_velocity_[w] = spec_.walls[w].velocity_at(time_);
  for (std::ptrdiff_t i = p_.n_soil; i < p_.n_total; ++i)
    active_[i] = spec_.walls[p_.wall[i]].active_at(time_) ? 1 : 0;
}

template <int D>
void Simulation<D>::fill_walls(bool velocity_only) {
  const Vec<D> g = spec_.gravity;
  const Real rho0 = spec_.density;
  for_each_particle(p_.n_soil, p_.n_total, [&](std::ptrdiff_t w) {
    if (!active_[w]) return;
    const WallSpec<D>& wall = spec_.walls[p_.wall[w]];
    const Vec<D> vw = wall_velocity_[p_.wall[w]];
    Real sum_w = 0, c = 0, density_sum = 0, sum_normal_gradient = 0;
    Vec<D> v = Vec<D>::Zero(), v_gradient_weighted = Vec<D>::Zero();
    const bool coulomb = wall.condition == WallCondition::coulomb;
    Voigt6 sigma = Voigt6::Zero();
    const Vec<D> xw = p_.x(w);
    for (std::int32_t k = pairs_.begin(w); k < pairs_.end(w); ++k) {
      const std::int32_t f = pairs_.j[k];
      const Real wk = pairs_.w[k];
      sum_w += wk;
      v += wk * p_.v(f);
      if (!velocity_only) {
        c += wk * p_.wave_speed[f];
        density_sum += wk * p_.density[f];
        // the wall does not accelerate here (prescribed constant velocity): a_wall = 0
        const Vec<D> dx = xw - p_.x(f);
        const Real hydro = p_.density[f] * g.dot(dx);
        sigma += wk * (p_.sigma(f) - hydro * identity_voigt());
        if (coulomb) {
          // the weights m_f |n . grad W| with which the friction is spread over the material
          const Real weight = p_.mass[f] * std::abs(wall.normal.dot(pairs_.grad(k, dx)));
          sum_normal_gradient += weight;
          v_gradient_weighted += weight * p_.v(f);
        }
      }
    }
    if (sum_w <= 0) {
      p_.velocity.row(w) = vw.transpose();
      if (!velocity_only) {
        Eigen::Map<Vec<D>>(wall_friction_shear_.data() + D * (w - p_.n_soil)).setZero();
        p_.stress.row(w).setZero();
        p_.density[w] = rho0;
        p_.wave_speed[w] = 0;
      }
      return;
    }
    v /= sum_w;
    const std::ptrdiff_t dummy = w - p_.n_soil;
    if (coulomb && !velocity_only) {
      // Coulomb's law on the wall's traction, decided at the dummy from the material's stress
      // extrapolated to it (normal n into the material, tension positive): the material's shear
      // on the plane s = (sigma n)_t and the strength tau_max = mu max(0, -n.sigma.n) at the
      // plane. Stick: the no-slip dummy (mirrored velocity, the material's own shear); slide:
      // the free-slip velocity and a shear that sets the plane's traction to tau_max.
      const Mat3 s3 = to_matrix(sigma / sum_w);
      Vec3 n3 = Vec3::Zero();
      n3.template head<D>() = wall.normal;
      const Vec<D> traction = (s3 * n3).template head<D>();
      const Real sigma_nn = traction.dot(wall.normal);
      const Vec<D> shear = traction - sigma_nn * wall.normal;
      // the strength at the wall plane, not at the dummy's depth d behind it: the hydrostatic
      // extrapolation carried sigma_nn to the dummy, the plane's is rho g.n d less compressive
      const Real depth = (wall.point_at(time_) - xw).dot(wall.normal);
      const Real sigma_nn_plane = sigma_nn - density_sum / sum_w * g.dot(wall.normal) * depth;
      const Real tau_max = wall.friction * std::max(Real(0), -sigma_nn_plane);
      // the slip: the material's velocity averaged with the weights that spread the friction
      // over it (m_f |n . grad W|), so that on a fixed wall the friction's power, summed over
      // the material, is -|tau| |slip| sum m_f |n . grad W| per dummy: it never does work
      Vec<D> slip = (sum_normal_gradient > 0 ? v_gradient_weighted / sum_normal_gradient : v) - vw;
      slip -= slip.dot(wall.normal) * wall.normal;
      // the return mapping of explicit contact (Belytschko, Liu & Moran 2000, Sec. 10.4): the
      // trial traction holds the material's shear and stops the slip of the adjacent row in this
      // step, s + k slip with k = rho_0 dx / dt; it sticks if that is within the strength, and
      // slides with the strength along the trial otherwise
      const Real stopping_stiffness = dt_ > 0 ? rho0 * spec_.spacing / dt_ : 0.0;
      const Vec<D> trial = shear + stopping_stiffness * slip;
      const Real trial_size = trial.norm();
      Vec<D> shear_wall;  // (sigma n)_t the plane transmits
      if (trial_size <= tau_max) {
        wall_sticks_[dummy] = 1;
        shear_wall = shear;
      } else {
        wall_sticks_[dummy] = 0;
        shear_wall = tau_max / trial_size * trial;
      }
      // the dummy's shear beyond the mirror image, 2 shear_wall: the pair sum of material and
      // dummy then carries shear_wall across the plane. It acts as a tangential force only
      // (the force loop takes 2 shear_wall (n . grad W)): the full tensor's n (2 shear_wall .
      // grad W) would put the x-derivative of a friction that varies along the wall into the
      // normal force, behind the plane, and fed back through sigma_nn it grew a surface flutter
      Eigen::Map<Vec<D>>(wall_friction_shear_.data() + D * dummy) = 2.0 * shear_wall / (rho0 * rho0);
    }
    Vec<D> vd;
    if (wall.condition == WallCondition::no_slip || (coulomb && wall_sticks_[dummy])) {
      vd = 2.0 * vw - v;
    } else {
      const Vec<D>& n = wall.normal;
      vd = v - 2.0 * (v - vw).dot(n) * n;
    }
    p_.velocity.row(w) = vd.transpose();
    if (!velocity_only) {
      if (wall.condition != WallCondition::no_slip) {
        // mirror image across the wall plane: sigma_w = R sigma R, R = I - 2 n n^T, so the
        // normal-tangential shear changes sign and the wall carries no shear traction
        Mat3 R = Mat3::Identity();
        Vec3 n3 = Vec3::Zero();
        n3.template head<D>() = wall.normal;
        R -= 2.0 * n3 * n3.transpose();
        sigma = to_voigt(R * to_matrix(sigma) * R);
      }
      p_.stress.row(w) = (sigma / sum_w).transpose();
      // the dummies keep the reference density: a Shepard average would take in the low
      // density of sparse particles at a thinning front, and sigma_w / rho_w^2 would then
      // amplify the wall's push on them (energy-injecting ejections, CHANGELOG.md,
      // 0.1.0); rho_w enters sigma_w / rho_w^2, m_w / rho_w and the viscosity
      p_.density[w] = rho0;
      p_.wave_speed[w] = c / sum_w;
    }
  });
}

template <int D>
void Simulation<D>::wall_contact(std::ptrdiff_t i, Real dt) {
  const Real d_min = 0.25 * spec_.spacing;
  const std::size_t n_walls = spec_.walls.size();
  // rigid contact: a material particle never passes a wall plane. The dummy particles push
  // only as hard as the (interpolated) material stress, which is zero for a loose particle
  // at p' = 0, so this constraint is the backstop: a particle closer than dx/4 to an active
  // wall is put back at dx/4 and loses its velocity into the wall (inelastic contact).
  for (std::size_t w = 0; w < n_walls; ++w) {
    const WallSpec<D>& wall = spec_.walls[w];
    if (!wall.active_at(time_)) continue;
    const Vec<D> rel = p_.x(i) - wall.point_at(time_ + dt);
    const Real d = rel.dot(wall.normal);
    if (d >= d_min || d < -wall.layers * spec_.spacing) continue;
    const auto t = wall_tangents<D>(wall.normal);
    bool inside = true;
    for (int a = 0; a < D - 1; ++a) {
      const Real s = rel.dot(t.col(a));
      inside = inside && s >= wall.lower[a] - spec_.spacing && s <= wall.upper[a] + spec_.spacing;
    }
    if (!inside) continue;
    p_.position.row(i) += ((d_min - d) * wall.normal).transpose();
    Vec<D> v = p_.v(i);
    const Real vn = (v - wall_velocity_[w]).dot(wall.normal);
    if (vn < 0) {
      // the normal impulse m |vn| that stops the particle also carries friction: Coulomb
      // walls take up to mu |vn| of the tangential speed (relative to the wall), no-slip
      // walls all of it. (The friction of the force loop follows the stress at the plane;
      // a particle held by this constraint instead would otherwise slide freely.)
      Vec<D> vt = v - wall_velocity_[w] - vn * wall.normal;
      const Real speed = vt.norm();
      if (wall.condition == WallCondition::coulomb && speed > 0)
        vt *= std::max(0.0, 1.0 - wall.friction * (-vn) / speed);
      else if (wall.condition == WallCondition::no_slip)
        vt.setZero();
      const Vec<D> v_new = wall_velocity_[w] + vt;
      p_.velocity.row(i) = v_new.transpose();
      contact_loss_[i] += 0.5 * p_.mass[i] * (v.squaredNorm() - v_new.squaredNorm());
    }
  }
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sphsand
