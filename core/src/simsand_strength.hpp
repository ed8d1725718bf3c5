// The Lode-scaled strength of SIMSAND, M(phi, S3) = 6 sin(phi)/(3 - sin(phi)) g(S3, c), with
// c = (3 - sin phi)/(3 + sin phi) and g = [2c^4 / (1 + c^4 - (1 - c^4) S3)]^(1/4) (Sheng, Sloan &
// Yu 2000; Yin et al. 2018, Table 1), and its derivatives. Inline: the return mapping evaluates
// it for M_p and M_pt in each iteration, and the two independent evaluations overlap.
#pragma once

#include <cmath>

#include "sphsand/types.hpp"

namespace sphsand {

struct LodeStrength {
  Real m, dm_dtan, dm_ds3;  ///< M(tan phi, S3), dM/d tan(phi), dM/dS3
};

inline LodeStrength lode_scaled_strength(Real tan_phi, Real s3) {
  // four divisions and three square roots (the return mapping calls this 2-3 times an iteration)
  const Real T = tan_phi;
  const Real cos_phi = 1.0 / std::sqrt(1.0 + T * T);
  const Real s = T * cos_phi;                        // sin(phi)
  const Real ds_dT = cos_phi * cos_phi * cos_phi;    // d sin(phi) / d tan(phi)
  const Real inv_minus = 1.0 / (3.0 - s), inv_plus = 1.0 / (3.0 + s);
  const Real m0 = 6.0 * s * inv_minus;
  const Real dm0_ds = 18.0 * inv_minus * inv_minus;
  const Real c = (3.0 - s) * inv_plus;
  const Real dc_ds = -6.0 * inv_plus * inv_plus;
  const Real c3 = c * c * c, c4 = c3 * c;
  const Real inv_B = 1.0 / (1.0 - s3 + c4 * (1.0 + s3));
  const Real g = std::sqrt(std::sqrt(2.0 * c4 * inv_B));
  const Real dg_dc = g * ((3.0 + s) * inv_minus - c3 * (1.0 + s3) * inv_B);  // 1/c = (3+s)/(3-s)
  const Real dg_ds3 = 0.25 * g * (1.0 - c4) * inv_B;
  const Real dm_ds = dm0_ds * g + m0 * dg_dc * dc_ds;
  return {m0 * g, dm_ds * ds_dT, m0 * dg_ds3};
}

}  // namespace sphsand
