// Model: one constitutive model at one material point (for the element driver and tests).
#include "convert.hpp"
#include "register.hpp"
#include "sphsand/element_driver.hpp"
#include "sphsand/models/registry.hpp"
#ifdef SPHSAND_RETURN_COUNTERS
#include "../core/src/simsand_counters.hpp"
#endif

namespace sphsand::bind {

namespace {
State to_state(const std::vector<double>& v) {
  State s{};
  for (std::size_t k = 0; k < v.size() && k < static_cast<std::size_t>(kMaxState); ++k) s[k] = v[k];
  return s;
}
std::vector<double> from_state(const State& s) { return {s.begin(), s.end()}; }

const Simsand& as_simsand(const ConstitutiveModel& m) {
  auto p = dynamic_cast<const Simsand*>(&m);
  if (!p) throw py::value_error("this function needs a simsand model");
  return *p;
}

py::dict driver_result(const ElementPath& r) {
  py::dict d;
  d["eps_a"] = r.eps_a;
  d["eps_v"] = r.eps_v;
  d["p"] = r.p;
  d["q"] = r.q;
  d["stress"] = r.stress;
  d["state"] = r.state;
  return d;
}
}  // namespace

void register_models(py::module_& m) {
  m.def("model_parameters", &model_parameters,
        "{model name: its parameter names}: the models this engine was built with");
  using Ptr = std::shared_ptr<ConstitutiveModel>;
  py::class_<ConstitutiveModel, Ptr>(m, "Model")
      .def(py::init([](const py::dict& d) { return std::const_pointer_cast<ConstitutiveModel>(make_model(model_params(d))); }))
      .def_property_readonly("name", &ConstitutiveModel::name)
      .def_property_readonly("critical_friction_angle", &ConstitutiveModel::critical_friction_angle,
                             "friction angle at large strain (degrees), 0 without one")
      .def_property_readonly("at_rest_coefficient", &ConstitutiveModel::at_rest_coefficient,
                             "K0 of the material at rest under its own weight")
      .def_property_readonly("state_names", &ConstitutiveModel::state_names)
      .def("initial_state", [](const ConstitutiveModel& mdl, const Voigt6& stress, double rho) {
        return from_state(mdl.initial_state(stress, rho));
      })
      .def("update", [](const ConstitutiveModel& mdl, const Voigt6& stress, const Voigt6& de,
                        const std::vector<double>& state) {
        Voigt6 s = stress;
        State st = to_state(state);
        mdl.update(s, de, st);
        return py::make_tuple(s, from_state(st));
      })
      .def("update_many", [](const ConstitutiveModel& mdl,
                             py::array_t<double, py::array::c_style | py::array::forcecast> stress,
                             py::array_t<double, py::array::c_style | py::array::forcecast> de,
                             py::array_t<double, py::array::c_style | py::array::forcecast> state) {
        // rows of (stress, strain increment, state) through the stress step's block update
        const auto n = stress.shape(0);
        if (stress.ndim() != 2 || stress.shape(1) != 6 || de.ndim() != 2 || de.shape(0) != n ||
            de.shape(1) != 6 || state.ndim() != 2 || state.shape(0) != n || state.shape(1) > kMaxState)
          throw py::value_error("update_many needs stress (n, 6), de (n, 6) and state (n, <= " +
                                std::to_string(kMaxState) + ")");
        std::vector<Voigt6> s(n), d(n);
        std::vector<State> st(n, State{});
        for (py::ssize_t i = 0; i < n; ++i) {
          for (int k = 0; k < 6; ++k) s[i][k] = stress.at(i, k), d[i][k] = de.at(i, k);
          for (py::ssize_t k = 0; k < state.shape(1); ++k) st[i][k] = state.at(i, k);
        }
        mdl.update_many(n, s.data(), d.data(), st.data());
        py::array_t<double> s_out({n, py::ssize_t(6)}), st_out({n, py::ssize_t(kMaxState)});
        for (py::ssize_t i = 0; i < n; ++i) {
          for (int k = 0; k < 6; ++k) s_out.mutable_at(i, k) = s[i][k];
          for (int k = 0; k < kMaxState; ++k) st_out.mutable_at(i, k) = st[i][k];
        }
        return py::make_tuple(s_out, st_out);
      })
      .def("wave_speed", [](const ConstitutiveModel& mdl, const Voigt6& stress,
                            const std::vector<double>& state, double rho) {
        return mdl.wave_speed(stress, to_state(state), rho);
      });

  // Test hooks (tests/test_simsand.py): SIMSAND's internals at one point; not part of the API
  py::module_ testing = m.def_submodule("testing", "test hooks: SIMSAND's internals at one point (not part of the API)");
#ifdef SPHSAND_RETURN_COUNTERS
  // a measurement build's counts of SIMSAND's stress-update paths (simsand_counters.hpp)
  testing.def("simsand_return_counters", [] {
    namespace sc = simsand_counters;
    const sc::Block b = sc::total();
    static const char* names[] = {"points", "by_point_large", "by_point_failed", "lane_finer_levels",
                                  "substeps", "substep_apex", "substep_elastic", "substep_plastic",
                                  "newton_evaluations", "newton_to_apex", "largest_normal", "largest_shear",
                                  "point_updates", "point_substep_levels", "point_last_resort",
                                  "cutting_plane_calls", "cutting_plane_failures"};
    static_assert(sizeof(names) / sizeof(names[0]) == sc::kCount);
    py::dict out;
    for (int k = 0; k < sc::kCount; ++k) out[names[k]] = b.count[k];
    out["substeps_per_point"] = std::vector<long>(b.substeps_per_point.begin(), b.substeps_per_point.end());
    out["evaluations_per_solve"] = std::vector<long>(b.evaluations_per_solve.begin(), b.evaluations_per_solve.end());
    return out;
  });
  testing.def("simsand_reset_return_counters", [] { simsand_counters::reset(); });
#endif
  testing.def("simsand_update_path", [](const ConstitutiveModel& mdl, const Voigt6& stress, const Voigt6& de,
                                        const std::vector<double>& state) {
    // update() of a SIMSAND point, with the integration path it took (engine convention)
    Voigt6 s = stress;
    State st = to_state(state);
    const auto path = as_simsand(mdl).update_point_traced(s, de, st);
    const char* name = path == Simsand::UpdatePath::direct ? "direct"
                       : path == Simsand::UpdatePath::sub_stepped ? "sub_stepped" : "last_resort";
    return py::make_tuple(s, from_state(st), name);
  });
  // SIMSAND internals, soil-mechanics convention (compression positive)
  testing.def("simsand_evaluate", [](const ConstitutiveModel& mdl, const Voigt6& sig, double e, double ed) {
    const SimsandPoint r = as_simsand(mdl).evaluate(sig, e, ed);
    py::dict d;
    d["p"] = r.p; d["q"] = r.q; d["s3"] = r.s3; d["eta"] = r.eta;
    d["bulk"] = r.bulk; d["shear"] = r.shear; d["e_c"] = r.e_c;
    d["m_peak"] = r.m_peak; d["m_pt"] = r.m_pt; d["hardening"] = r.hardening; d["f"] = r.f;
    return d;
  });
  testing.def("simsand_yield_gradient", [](const ConstitutiveModel& mdl, const Voigt6& sig, double e, double ed) {
    return as_simsand(mdl).yield_gradient(sig, e, ed);
  });
  testing.def("simsand_flow_direction", [](const ConstitutiveModel& mdl, const Voigt6& sig, double e) {
    return as_simsand(mdl).flow_direction(sig, e);
  });
  testing.def("simsand_hardening_modulus", [](const ConstitutiveModel& mdl, const Voigt6& sig, double e, double ed) {
    return as_simsand(mdl).hardening_modulus(sig, e, ed);
  });

  m.def("element_path", [](const Ptr& model, const std::string& kind, double p0, double total,
                           double increment, long record_every) {
        ElementPath r;
        {
          py::gil_scoped_release release;
          r = run_element_path(*model, element_kind_from_name(kind), p0, total, increment, record_every);
        }
        return driver_result(r);
      },
      py::arg("model"), py::arg("kind"), py::arg("p0"), py::arg("total_strain"),
      py::arg("increment"), py::arg("record_every") = 1);
}

}  // namespace sphsand::bind
