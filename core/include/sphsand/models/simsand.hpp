// SIMSAND critical-state sand model (Jin, Yin, Shen & Hicher 2016; as used by Yin, Jin, Kotronis
// & Wu 2018, Int. J. Geomech. 18(11), Table 1; parameters of Toyoura sand in their Table 2).
// Soil-mechanics convention inside (sigma' = -sigma, compression positive); the conversion is
// done in update_point and nowhere else.
//   elasticity   K = K0 p_at (2.97 - e)^2 / (1 + e) (p'/p_at)^n,  G = 3K(1 - 2nu) / (2(1 + nu))
//   CSL          e_c = e_ref - lambda (p'/p_at)^xi
//   interlocking tan(phi_p) = (e_c/e)^n_p tan(phi_mu),  tan(phi_pt) = (e_c/e)^(-n_d) tan(phi_mu)
//   3D strength  M = 6 sin(phi)/(3 - sin(phi)) g(S3, c), c = (3 - sin phi)/(3 + sin phi),
//                g = [2c^4 / (1 + c^4 - (1 - c^4) S3)]^(1/4)   (Sheng, Sloan & Yu 2000)
//   yield        f = q - H p',  H = M_p eps_d^p / (k_p + eps_d^p)   (Table 1's q/p' - H times p')
//   flow         dg/dp' = A_d (M_pt - q/p'),  dg/dq = 1
//   void ratio   de = -(1 + e) d eps_v
// Stress integration (simsand_return.cpp): explicit moduli per sub-step, elastic trial, and the
// backward-Euler (closest-point) return sigma' = trial - dlambda D:m(sigma'), f = 0. Because
// dg/dq = 1, the deviatoric part of D:m is 3G s/q: the deviator stays parallel to the trial
// one (a radial return, as in J2 plasticity; Simo & Hughes 1998, Computational Inelasticity)
// and the Lode angle keeps its trial value, so the return is a Newton solve on (p', dlambda)
// alone with q = q_trial - 3G dlambda (the cutting plane of Ortiz & Simo 1986,
// moves along the same path with the flow direction of each iterate; the Newton solve returns
// to the backward-Euler point in 2-4 evaluations). A Newton iterate in tension (p' <= p_t)
// sends the point to the apex, as the cutting plane does; a return that would cross the
// hydrostatic axis or does not converge in 12 iterations fails, and the increment is taken
// again at four times finer sub-steps (up to 64 times the increment's own); at the finest the
// cutting plane refined to backward Euler (simsand_cutting_plane.cpp) takes a failed sub-step,
// and where that fails too the stress is projected onto the yield surface at fixed p'.
// Sub-steps of at most max_substep_strain a component. Low-pressure safeguards
// (docs/method.md): stiffness from max(p', p_min), tension cut-off to the apex p' = p_t, the
// yield test in the multiplied form (no division by p'), the void ratio kept in
// [void_ratio_lower, void_ratio_upper].
// State: [void_ratio, deviatoric_plastic_strain].
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sphsand/models/model.hpp"

namespace sphsand {

struct LodeStrength;  // simsand_strength.hpp

struct SimsandParams {
  static constexpr const char* kName = "simsand";
  // no defaults here: every value comes from the schema entry (schemas/models/simsand.yaml)
  Real bulk_modulus_ref = 0;      ///< K0, dimensionless
  Real poisson_ratio = 0;         ///< nu
  Real elastic_exponent = 0;      ///< n
  Real friction_angle_cs = 0;     ///< phi_mu, degrees
  Real void_ratio_ref = 0;        ///< e_ref
  Real csl_lambda = 0;            ///< lambda
  Real csl_xi = 0;                ///< xi
  Real dilatancy_constant = 0;    ///< A_d
  Real hardening_constant = 0;    ///< k_p
  Real interlocking_peak = 0;     ///< n_p
  Real interlocking_pt = 0;       ///< n_d
  Real atmospheric_pressure = 0;  ///< p_at, Pa (Yin et al. 2018, Table 1 note)
  Real initial_void_ratio = 0;    ///< e0
  Real min_pressure = 0;          ///< p_min, Pa: stiffness floor
  Real tension_cutoff = 0;        ///< p_t, Pa: apex of the tension cut-off
  Real void_ratio_lower = 0;
  Real void_ratio_upper = 0;
  Real yield_tolerance = 0;       ///< on f / max(p', p_min)
  Real max_substep_strain = 0;    ///< largest strain-increment component per sub-step
  int max_iterations = 0;
  template <class F>
  static void for_each_parameter(F&& f) {
    f("bulk_modulus_ref", &SimsandParams::bulk_modulus_ref);
    f("poisson_ratio", &SimsandParams::poisson_ratio);
    f("elastic_exponent", &SimsandParams::elastic_exponent);
    f("friction_angle_cs", &SimsandParams::friction_angle_cs);
    f("void_ratio_ref", &SimsandParams::void_ratio_ref);
    f("csl_lambda", &SimsandParams::csl_lambda);
    f("csl_xi", &SimsandParams::csl_xi);
    f("dilatancy_constant", &SimsandParams::dilatancy_constant);
    f("hardening_constant", &SimsandParams::hardening_constant);
    f("interlocking_peak", &SimsandParams::interlocking_peak);
    f("interlocking_pt", &SimsandParams::interlocking_pt);
    f("atmospheric_pressure", &SimsandParams::atmospheric_pressure);
    f("initial_void_ratio", &SimsandParams::initial_void_ratio);
    f("min_pressure", &SimsandParams::min_pressure);
    f("tension_cutoff", &SimsandParams::tension_cutoff);
    f("void_ratio_lower", &SimsandParams::void_ratio_lower);
    f("void_ratio_upper", &SimsandParams::void_ratio_upper);
    f("yield_tolerance", &SimsandParams::yield_tolerance);
    f("max_substep_strain", &SimsandParams::max_substep_strain);
    f("max_iterations", &SimsandParams::max_iterations);
  }
};

/// Quantities of the model at one state, in the soil-mechanics convention, for tests and driver.
struct SimsandPoint {
  Real p, q, s3, eta;        ///< p', q, Lode S3, q/p'
  Real bulk, shear;          ///< K, G at max(p', p_min)
  Real e_c, m_peak, m_pt;    ///< critical void ratio, Lode-scaled M_p and M_pt
  Real hardening;            ///< H
  Real f;                    ///< q - H p'
};

class Simsand final : public ModelBase<Simsand> {
 public:
  using Params = SimsandParams;
  explicit Simsand(const SimsandParams& p);
  std::string name() const override { return Params::kName; }
  Real critical_friction_angle() const override { return p_.friction_angle_cs; }
  /// Jaky's 1 - sin(phi_c)
  Real at_rest_coefficient() const override {
    return 1.0 - std::sin(p_.friction_angle_cs * (kPi / 180.0));
  }
  std::vector<std::string> state_names() const override {
    return {"void_ratio", "deviatoric_plastic_strain"};
  }
  State initial_state(const Voigt6& stress, Real density) const override;
  void update_point(Voigt6& stress, const Voigt6& strain_increment, State& state) const;
  /// Which integration update_point took: the increment's own sub-steps (direct), four or more
  /// times finer sub-steps after a failed return (sub_stepped), or neither the Newton return nor
  /// the cutting plane converged at 64 times finer and the stress was projected onto the yield
  /// surface at fixed p' (last_resort).
  enum class UpdatePath { direct, sub_stepped, last_resort };
  /// update_point, telling the path (for the tests: every path has one that reaches it)
  UpdatePath update_point_traced(Voigt6& stress, const Voigt6& strain_increment, State& state) const;
  /// update_point for n points, their returns interleaved (simsand_block.cpp); the same result.
  void update_block(std::ptrdiff_t n, Voigt6* stress, const Voigt6* strain_increment,
                    State* state) const;
  Real wave_speed_point(const Voigt6& stress, const State& state, Real density) const;

  // Soil-mechanics convention (compression positive) below.
  SimsandPoint evaluate(const Voigt6& sigma_eff, Real void_ratio, Real eps_d) const;
  /// df/dsigma' of f = q - H p' at fixed (e, eps_d), including the Lode and e_c(p') terms.
  Voigt6 yield_gradient(const Voigt6& sigma_eff, Real void_ratio, Real eps_d) const;
  /// dg/dsigma' = A_d (M_pt - eta) I/3 + 3 s/(2q).
  Voigt6 flow_direction(const Voigt6& sigma_eff, Real void_ratio) const;
  /// -df/d eps_d / p' = dH/d eps_d = M_p k_p / (k_p + eps_d)^2.
  Real hardening_modulus(const Voigt6& sigma_eff, Real void_ratio, Real eps_d) const;
  const SimsandParams& params() const { return p_; }

 private:
  /// M_p, M_pt and their derivatives at (p', e) for a given Lode S3: all the Newton return
  /// needs, and the scalar part of yield_state(). radial() gives M_p (all the yield test of an
  /// elastic point needs) and M_pt with_pt; add_phase_transformation() adds M_pt later.
  struct Radial {
    Real pe, e_c, log_ratio, dlog_dp;  ///< max(p', p_min), e_c, ln(e_c / e) and its p'-derivative
    Real m_peak, dm_peak_dp, dm_peak_ds3, m_pt, dm_pt_dp;
  };
  Radial radial(Real p, Real void_ratio, Real s3, bool with_pt) const;
  void add_phase_transformation(Radial& r, Real s3) const;
  /// M_pt and dM_pt/dp' into r from the strength at tan(phi_pt) (simsand_newton.hpp).
  void set_phase_transformation(Radial& r, const LodeStrength& pt, Real tan_pt) const;
  /// radial() of N points at once, every stage a loop over the points so that their
  /// independent exp/log/sqrt chains overlap (simsand_newton.hpp): radial() is N = 1, the
  /// block update N = 4; M_pt with WithPt.
  template <int N, bool WithPt>
  void radial_stages(const Real* p, const Real* e, const Real* s3, Radial* out) const;
  /// One state, evaluated in stages that share the invariants and the pow/exp calls: the yield
  /// function first (all an elastic point needs), then df/dsigma' and dg/dsigma' on demand.
  struct Full {
    SimsandPoint point;                ///< bulk, shear only from evaluate(); m_pt from add_flow
    Voigt6 deviator = Voigt6::Zero();  ///< s
    Real J2 = 0, J3 = 0;               ///< invariants of s
    Radial strengths{};                ///< M_p (and M_pt after add_flow) at this state
    Real chi = 0;                      ///< eps_d / (k_p + eps_d)
    Voigt6 gradient = Voigt6::Zero();  ///< df/dsigma' (add_gradient)
    Voigt6 flow = Voigt6::Zero();      ///< dg/dsigma' (add_flow)
    Real hardening_modulus = 0;        ///< dH/d eps_d
  };
  Full yield_state(const Voigt6& sigma_eff, Real void_ratio, Real eps_d) const;
  void add_gradient(Full& full) const;
  void add_flow(Full& full) const;
  /// K and G at max(p', p_min) alone (the elastic predictor and the wave speed need no strength).
  struct Moduli { Real bulk, shear; };
  Moduli moduli(Real p, Real void_ratio) const;
  /// One sub-step's backward-Euler return as a resumable Newton solve on (p', dlambda)
  /// (simsand_return.cpp): begin_return() forms the elastic trial, advance() takes the
  /// strengths at the current iterate and ends the solve or moves it to the next iterate.
  /// substep() runs one solve to its end; update_block() runs a block's solves four at a time.
  struct NewtonReturn {  // no initialisers: begin_return sets every member (update_block
                         // keeps 128 of them on the stack, and zeroing them would cost time)
    Voigt6 s_trial;                 ///< trial deviator
    Real p_trial, q_trial, s3;      ///< trial p', q and Lode S3 (kept by the return)
    Real shear, bulk_dilatancy;     ///< G and K A_d at the start of the sub-step
    Real void_ratio, eps_d_start;   ///< e after the sub-step's volumetric strain; eps_d
    Real p, dl;                     ///< the iterate (p', dlambda)
    int iteration;
  };
  enum class ReturnStep { pending, done, failed };
  /// The trial state of the sub-step deps from (sig, e, eps_d). Returns true when the trial is
  /// in tension: the point is then at the apex, in (sig, eps_d), and there is nothing to solve.
  bool begin_return(NewtonReturn& r, const Voigt6& sig, const Voigt6& deps, Real e, Real eps_d,
                    Voigt6& sig_out, Real& eps_d_out) const;
  /// One Newton step with m = radial(r.p, r.void_ratio, r.s3, with_pt) (M_pt added here when
  /// needed). done: the stress and eps_d are in (sig_out, eps_d_out); failed: the cutting
  /// plane takes the sub-step.
  ReturnStep advance(NewtonReturn& r, Radial& m, bool with_pt, Voigt6& sig_out, Real& eps_d_out) const;
  /// One sub-step; returns false when the return did not converge (the caller sub-steps
  /// finer), (sig, e, eps_d) then untouched unless the cutting plane was asked to try too.
  bool substep(Voigt6& sig, const Voigt6& deps, Real& e, Real& eps_d, bool with_cutting_plane) const;
  /// The sub-step levels: the increment's own sub-steps, then 4, 16 and 64 times finer; only
  /// the finest falls back to the cutting plane, and then to the radial projection.
  static constexpr int kSubstepLevels = 4;
  /// How much finer each level's sub-steps are than the last (update_point and update_block both
  /// refine with it, so that the block's levels are the point update's).
  static constexpr int kSubstepRefinement = 4;
  /// update_point from sub-step level `first_level` on (update_block hands a point over at
  /// the level its lanes could not take).
  UpdatePath update_point_from(int first_level, Voigt6& stress, const Voigt6& strain_increment,
                               State& state) const;
  /// The sub-steps of an increment whose largest component (in absolute value) is `largest`:
  /// ceil(largest / max_substep_strain), at least one (update_point and update_block both
  /// count with it, so that the block's sub-steps are the point update's)
  int substep_count(Real largest) const {
    return std::max(1, static_cast<int>(std::ceil(largest / p_.max_substep_strain)));
  }
  /// The same sub-step by the cutting plane refined to backward Euler (the fallback).
  bool substep_cutting_plane(Voigt6& sig, const Voigt6& deps, Real& e, Real& eps_d) const;
  bool backward_euler(Voigt6& sig, const Voigt6& trial, Real e, Real eps_d0, Real& eps_d, Real K,
                      Real G, Full start) const;
  SimsandParams p_;
  Real tan_mu_ = 0;
  Real inv_atmospheric_ = 0, shear_over_bulk_ = 0;
  bool square_root_stiffness_ = false;  ///< n = 0.5 (Toyoura): (p'/p_at)^n as one sqrt
};

}  // namespace sphsand
