// Simulation<D>: the walls' physics in one place (see walls.hpp): which walls stand and how fast
// they move, the dummy particles' state each step (Adami, Hu & Adams 2012; the stress form of
// Hu et al. 2021; Coulomb's law at the plane for plates, docs/method.md, Walls), and the rigid
// contact backstop that keeps material particles off the wall planes. Every loop gathers onto
// the particle it writes, so the result does not depend on the thread count.
#include "sphsand/simulation.hpp"

#include <cmath>

#include "sphsand/parallel.hpp"
#include "sphsand/tensor.hpp"
#include "sphsand/wall_conditions.hpp"

namespace sphsand {

template <int D>
void Simulation<D>::update_walls_activity() {
  for (std::size_t w = 0; w < spec_.walls.size(); ++w)
    wall_velocity_[w] = spec_.walls[w].velocity_at(time_);
  for (std::ptrdiff_t i = p_.n_soil; i < p_.n_total; ++i)
    active_[i] = spec_.walls[p_.wall[i]].active_at(time_) ? 1 : 0;
}

template <int D>
void Simulation<D>::index_wall_dummies() {
  dummies_of_wall_.assign(spec_.walls.size(), {});
  for (std::ptrdiff_t d = p_.n_soil; d < p_.n_total; ++d)
    dummies_of_wall_[p_.wall[d]].push_back(static_cast<std::int32_t>(d));
}

template <int D>
void Simulation<D>::fill_walls(bool velocity_only) {
  for (std::size_t w = 0; w < spec_.walls.size(); ++w)
    with_wall_condition(spec_.walls[w].condition, [&](auto condition) {
      fill_wall<decltype(condition)>(w, velocity_only);
    });
}

template <int D>
template <bool FrictionWeights>
typename Simulation<D>::DummyAverage Simulation<D>::interpolate_at_dummy(std::ptrdiff_t d,
                                                                        bool velocity_only) const {
  // Shepard sums of the material around dummy d (walls.hpp): velocity, wave speed, density and
  // the stress with its hydrostatic correction (the wall does not accelerate: a_wall = 0)
  const Vec<D> g = spec_.gravity;
  const Vec<D>& normal = spec_.walls[p_.wall[d]].normal;
  DummyAverage out;
  const Vec<D> xw = p_.x(d);
  for (std::int32_t k = pairs_.begin(d); k < pairs_.end(d); ++k) {
    const std::int32_t f = pairs_.j[k];
    const Real wk = pairs_.w[k];
    out.weight += wk;
    out.velocity += wk * p_.v(f);
    if (!velocity_only) {
      out.wave_speed += wk * p_.wave_speed[f];
      out.density += wk * p_.density[f];
      const Vec<D> dx = xw - p_.x(f);
      const Real hydro = p_.density[f] * g.dot(dx);
      out.stress += wk * (p_.sigma(f) - hydro * identity_voigt());
      if constexpr (FrictionWeights) {
        // the weights m_f |n . grad W| with which the friction is spread over the material
        const Real weight = p_.mass[f] * std::abs(normal.dot(pairs_.grad(k, dx)));
        out.friction_weight += weight;
        out.friction_weighted_velocity += weight * p_.v(f);
      }
    }
  }
  return out;
}

template <int D>
template <class Condition>
void Simulation<D>::fill_wall(std::size_t w, bool velocity_only) {
  const WallSpec<D>& wall = spec_.walls[w];
  const Vec<D> vw = wall_velocity_[w];
  const Real rho0 = spec_.density;
  const std::vector<std::int32_t>& rows = dummies_of_wall_[w];
  for_each_particle(0, static_cast<std::ptrdiff_t>(rows.size()), [&](std::ptrdiff_t k) {
    const std::ptrdiff_t d = rows[k];
    if (!active_[d]) return;
    const std::ptrdiff_t dummy = d - p_.n_soil;
    const DummyAverage sums = interpolate_at_dummy<Condition::kFriction>(d, velocity_only);
    if (sums.weight <= 0) {  // no material in reach
      p_.velocity.row(d) = vw.transpose();
      if (!velocity_only) {
        Eigen::Map<Vec<D>>(wall_friction_shear_.data() + D * dummy).setZero();
        p_.stress.row(d).setZero();
        p_.density[d] = rho0;
        p_.wave_speed[d] = 0;
      }
      return;
    }
    const Vec<D> v = sums.velocity / sums.weight;
    if constexpr (Condition::kFriction) {
      if (!velocity_only) {
        PlaneFrictionInput<D> in;
        in.stress = sums.stress / sums.weight;
        in.density = sums.density / sums.weight;
        in.depth = (wall.point_at(time_) - p_.x(d)).dot(wall.normal);
        in.friction = wall.friction;
        in.stopping_stiffness = dt_ > 0 ? rho0 * spec_.spacing / dt_ : 0.0;
        in.normal = wall.normal;
        in.gravity = spec_.gravity;
        // the slip: the material's velocity averaged with the weights that spread the friction
        // over it, so that on a fixed wall the friction's power never does work
        in.slip = (sums.friction_weight > 0 ? sums.friction_weighted_velocity / sums.friction_weight : v) - vw;
        in.slip -= in.slip.dot(wall.normal) * wall.normal;
        Vec<D> shear_wall;
        dummy_friction_[dummy] = Condition::plane_friction(in, shear_wall);
        // the dummy's shear beyond the mirror image, 2 shear_wall, as a tangential force only
        // (the force loop takes 2 shear_wall (n . grad W); docs/method.md, Walls)
        Eigen::Map<Vec<D>>(wall_friction_shear_.data() + D * dummy) = 2.0 * shear_wall / (rho0 * rho0);
      }
    }
    p_.velocity.row(d) = Condition::dummy_velocity(v, vw, wall.normal, dummy_friction_[dummy]).transpose();
    if (!velocity_only) {
      Voigt6 sigma = sums.stress;
      if constexpr (Condition::kMirrorStress) {
        // sigma_w = R sigma R, R = I - 2 n n^T: the normal-tangential shear changes sign
        Mat3 R = Mat3::Identity();
        Vec3 n3 = Vec3::Zero();
        n3.template head<D>() = wall.normal;
        R -= 2.0 * n3 * n3.transpose();
        sigma = to_voigt(R * to_matrix(sigma) * R);
      }
      p_.stress.row(d) = (sigma / sums.weight).transpose();
      // the reference density (walls.hpp): a Shepard average would take in a thinning front's
      p_.density[d] = rho0;
      p_.wave_speed[d] = sums.wave_speed / sums.weight;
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
      // the normal impulse m |vn| that stops the particle also carries the condition's friction
      // (wall_conditions.hpp): the force loop's follows the stress at the plane, and a particle
      // held by this constraint instead would otherwise slide freely
      const Vec<D> vt = v - wall_velocity_[w] - vn * wall.normal;
      const Vec<D> v_new = wall_velocity_[w] + with_wall_condition(wall.condition, [&](auto condition) {
                             return decltype(condition)::template contact_tangential<D>(vt, vn, wall.friction);
                           });
      p_.velocity.row(i) = v_new.transpose();
      contact_loss_[i] += 0.5 * p_.mass[i] * (v.squaredNorm() - v_new.squaredNorm());
    }
  }
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sphsand
