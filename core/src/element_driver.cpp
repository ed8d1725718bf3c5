// Material-point driver (see element_driver.hpp).
#include "sphsand/element_driver.hpp"

#include <cmath>
#include <stdexcept>

#include "sphsand/tensor.hpp"

namespace sphsand {

ElementKind element_kind_from_name(const std::string& name) {
  if (name == "drained_triaxial") return ElementKind::drained_triaxial;
  if (name == "undrained_triaxial") return ElementKind::undrained_triaxial;
  if (name == "isotropic") return ElementKind::isotropic;
  throw std::invalid_argument("element test '" + name +
                              "': allowed: drained_triaxial, undrained_triaxial, isotropic");
}

namespace {
// engine convention in, compression-positive lateral stress out
Voigt6 strain(double da, double dr) {  // compression positive -> engine increment
  Voigt6 e = Voigt6::Zero();
  e[0] = -da;
  e[1] = -dr;
  e[2] = -dr;
  return e;
}
}  // namespace

ElementPath run_element_path(const ConstitutiveModel& model, ElementKind kind, double p0,
                             double total, double increment, long record_every) {
  if (!(p0 > 0) || !(increment > 0) || !(total > 0) || record_every < 1)
    throw std::invalid_argument("p0, total_strain and increment must be > 0, record_every >= 1");
  const long n = static_cast<long>(std::ceil(total / increment - 1e-9));
  const double da = total / n;
  Voigt6 sigma = -p0 * identity_voigt();
  State state = model.initial_state(sigma, 1.0);
  double eps_a = 0, eps_r = 0, dr_guess = (kind == ElementKind::isotropic) ? da : -0.5 * da;
  ElementPath out;
  std::vector<Voigt6> stresses;
  std::vector<State> states;
  auto record = [&]() {
    const Voigt6 sig = -sigma;
    out.eps_a.push_back(eps_a);
    out.eps_v.push_back(eps_a + 2 * eps_r);
    out.p.push_back(mean(sig));
    out.q.push_back(sig[0] - 0.5 * (sig[1] + sig[2]));
    stresses.push_back(sig);
    states.push_back(state);
  };
  record();
  for (long k = 1; k <= n; ++k) {
    double dr = dr_guess;
    Voigt6 s_new = sigma;
    State st_new = state;
    if (kind == ElementKind::drained_triaxial) {
      auto lateral = [&](double d, Voigt6& s, State& st) {
        s = sigma;
        st = state;
        model.update(s, strain(da, d), st);
        return -0.5 * (s[1] + s[2]) - p0;  // sigma'_r - p0
      };
      // secant from the last increment's lateral strain; if that stalls (non-smooth response
      // at large increments), bracket the root (sigma'_r grows with d) and use regula falsi
      double d_prev = dr + 1e-3 * da + 1e-12, r_prev = lateral(d_prev, s_new, st_new);
      double r = lateral(dr, s_new, st_new);
      const double tol = 1e-10 * p0;
      for (int it = 0; it < 30 && std::abs(r) > tol; ++it) {
        const double slope = (r - r_prev) / (dr - d_prev);
        if (!(slope > 0) || !std::isfinite(slope)) break;
        d_prev = dr;
        r_prev = r;
        dr -= r / slope;
        r = lateral(dr, s_new, st_new);
      }
      if (!(std::abs(r) <= tol)) {
        double lo = dr, hi = dr, r_lo = r, r_hi = r, step = std::max(da, 1e-12);
        for (int it = 0; it < 60 && r_lo > 0; ++it) r_lo = lateral(lo -= step, s_new, st_new), step *= 2;
        step = std::max(da, 1e-12);
        for (int it = 0; it < 60 && r_hi < 0; ++it) r_hi = lateral(hi += step, s_new, st_new), step *= 2;
        if (!(r_lo <= 0 && r_hi >= 0))
          throw std::runtime_error("drained triaxial: no lateral strain holds the cell pressure at step " +
                                   std::to_string(k));
        for (int it = 0; it < 200; ++it) {
          dr = (r_hi - r_lo > 0) ? lo - r_lo * (hi - lo) / (r_hi - r_lo) : 0.5 * (lo + hi);
          if (!(dr > lo && dr < hi)) dr = 0.5 * (lo + hi);
          r = lateral(dr, s_new, st_new);
          if (std::abs(r) <= tol || hi - lo < 1e-15) break;
          if (r < 0) { lo = dr; r_lo = r; } else { hi = dr; r_hi = r; }
          if (it % 3 == 2) {  // keep the bracket shrinking even when one side sticks
            const double mid = 0.5 * (lo + hi);
            const double rm = lateral(mid, s_new, st_new);
            if (rm < 0) { lo = mid; r_lo = rm; } else { hi = mid; r_hi = rm; }
          }
        }
        r = lateral(dr, s_new, st_new);
      }
      if (std::abs(r) > 1e-6 * p0)
        throw std::runtime_error("drained triaxial: lateral stress not held at step " + std::to_string(k));
    } else {
      dr = (kind == ElementKind::isotropic) ? da : -0.5 * da;
      model.update(s_new, strain(da, dr), st_new);
    }
    sigma = s_new;
    state = st_new;
    eps_a += da;
    eps_r += dr;
    dr_guess = dr;
    if (k % record_every == 0 || k == n) record();
  }
  out.stress.resize(static_cast<Eigen::Index>(stresses.size()), 6);
  out.state.resize(static_cast<Eigen::Index>(states.size()), kMaxState);
  for (std::size_t i = 0; i < stresses.size(); ++i) {
    out.stress.row(i) = stresses[i].transpose();
    for (int c = 0; c < kMaxState; ++c) out.state(i, c) = states[i][c];
  }
  return out;
}

}  // namespace sphsand
