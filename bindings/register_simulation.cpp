// Simulation2D / Simulation3D: the engine behind the Python class sphsand.Simulation.
// Particle fields are NumPy views of the engine's storage (no copy), kept alive by the object.
#include <Python.h>

#include <string_view>
#include <utility>

#include "convert.hpp"
#include "register.hpp"
#include "sphsand/simulation.hpp"

namespace sphsand::bind {

namespace {

/// The energy ledger's terms by the names Python sees (the record's `work_<name>`), with what
/// each one books: one list for both directions of the conversion and for `_core.ledger_terms`.
struct LedgerTerm {
  const char* name;
  Real EnergyLedger::*member;
  const char* description;
};
constexpr LedgerTerm kLedgerTerms[] = {
    {"internal", &EnergyLedger::internal, "integral of the stress power sum V sigma:D (stored + plastic)"},
    {"stress", &EnergyLedger::stress, "work done against the material stress forces (momentum side)"},
    {"viscous", &EnergyLedger::viscous, "energy dissipated by artificial viscosity"},
    {"friction", &EnergyLedger::friction, "energy dissipated by sliding wall friction"},
    {"damping", &EnergyLedger::damping, "energy removed by viscous damping"},
    {"wall", &EnergyLedger::wall, "work done on the material by the walls (pressure and sticking friction)"},
    {"contact", &EnergyLedger::contact, "kinetic energy removed by the rigid wall-contact backstop"}};
/// The step's phases by the names Python sees.
constexpr std::pair<const char*, double PhaseTimes::*> kPhases[] = {
    {"neighbours", &PhaseTimes::neighbours},
    {"neighbour_rebuild", &PhaseTimes::neighbour_rebuild},
    {"forces", &PhaseTimes::forces},
    {"velocity_gradient", &PhaseTimes::velocity_gradient},
    {"stress_update", &PhaseTimes::stress_update},
    {"integration", &PhaseTimes::integration}};

template <class M>
py::array view(M& m, std::ptrdiff_t rows, py::handle owner) {
  constexpr int cols = M::ColsAtCompileTime;
  if constexpr (cols == 1) {
    return py::array_t<typename M::Scalar>({rows}, {sizeof(typename M::Scalar)}, m.data(), owner);
  } else {
    const std::ptrdiff_t c = m.cols();
    return py::array_t<typename M::Scalar>({rows, c},
                                           {sizeof(typename M::Scalar) * c, sizeof(typename M::Scalar)},
                                           m.data(), owner);
  }
}

/// The evolving material fields by the names Python sees: the particles' one list
/// (Particles::for_each_field) less `wall`, which is -1 on every material row. It serves the
/// live views, the checkpoint's restore and `_core.particle_fields`.
template <int D, class F>
void for_each_field(F&& f) {
  Particles<D>::for_each_field([&f](const char* name, auto member) {
    if (std::string_view(name) != "wall") f(name, member);
  });
}

/// Live NumPy views of the material rows of each particle field (current storage order; `id`
/// maps rows to original particles), kept alive by the simulation object.
template <int D, class Cls>
void def_views(Cls& cls) {
  using Sim = Simulation<D>;
  for_each_field<D>([&cls](const char* name, auto member) {
    cls.def_property_readonly(name, [member](py::object self) {
      auto& p = self.cast<Sim&>().particles();
      return view(p.*member, p.n_soil, self);
    });
  });
}

template <int D>
void register_dim(py::module_& m, const char* name) {
  using Sim = Simulation<D>;
  py::class_<Sim> cls(m, name);
  def_views<D>(cls);
  cls
      .def(py::init([](const py::dict& d) { return std::make_unique<Sim>(scene_spec<D>(d)); }))
      .def("step", [](Sim& s) {
        py::gil_scoped_release release;
        s.step();
      })
      .def(
          "advance",
          [](Sim& s, double t_target, long max_steps, py::object progress, long every) {
            std::function<void(long, Real)> cb;
            if (!progress.is_none()) {
              cb = [&progress](long steps, Real time) {
                py::gil_scoped_acquire acquire;
                progress(steps, time);
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
              };
            } else {
              cb = [](long, Real) {
                py::gil_scoped_acquire acquire;
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
              };
            }
            py::gil_scoped_release release;
            return s.advance(t_target, max_steps, cb, every);
          },
          py::arg("t_target"), py::arg("max_steps"), py::arg("progress") = py::none(),
          py::arg("every") = 100)
      .def_property_readonly("time", &Sim::time)
      .def_property_readonly("dt", &Sim::dt)
      .def_property_readonly("steps", &Sim::steps)
      .def_property_readonly("smoothing_length", &Sim::smoothing_length)
      .def_property_readonly("n_material", [](const Sim& s) { return s.particles().n_soil; })
      .def_property_readonly("n_total", [](const Sim& s) { return s.particles().n_total; })
      .def_property_readonly("n_pairs", [](const Sim& s) { return s.pairs().size(); })
      .def_property_readonly("n_candidates", &Sim::n_candidates)
      .def_property_readonly("neighbour_builds", &Sim::neighbour_builds)
      .def_property_readonly("state_names", [](const Sim& s) { return s.model().state_names(); })
      .def_property_readonly("model_name", [](const Sim& s) { return s.model().name(); })
      .def("kinetic_energy", &Sim::kinetic_energy)
      .def("potential_energy", &Sim::potential_energy)
      .def("ledger", [](const Sim& s) {
        py::dict d;
        for (const auto& term : kLedgerTerms) d[term.name] = s.ledger().*term.member;
        return d;
      })
      .def("set_ledger", [](Sim& s, const py::dict& d) {
        EnergyLedger l;
        for (const auto& term : kLedgerTerms) l.*term.member = num(d, term.name);
        s.set_ledger(l);
      })
      .def("clock", [](const Sim& s) {
        const auto c = s.clock();
        return py::make_tuple(c.time, c.dt, c.dt_previous, c.steps);
      })
      .def("set_clock", [](Sim& s, double t, double dt, double dt_prev, long steps) {
        s.set_clock({t, dt, dt_prev, steps});
      })
      .def("velocity_gradient", [](Sim& s) { return s.velocity_gradient(); })
      .def("zero_velocities", &Sim::zero_velocities)
      .def("set_damping", &Sim::set_damping)
      .def("phase_times", [](const Sim& s) {
        py::dict d;
        for (const auto& [name, member] : kPhases) d[name] = s.phase_times().*member;
        d["steps"] = s.phase_times().steps;
        return d;
      })
      .def("reset_phase_times", &Sim::reset_phase_times)
      .def("arm_energy_guard", &Sim::arm_energy_guard, py::arg("potential_at_release"),
           py::arg("kinetic_at_release"), py::arg("limit"), py::arg("scale"))
      // live field views: def_views above
      .def_property_readonly("wall_position", [](const Sim& s) {
        const auto& p = s.particles();
        return RowBlock<D>(p.position.bottomRows(p.n_total - p.n_soil));
      })
      .def_property_readonly("wall_index", [](const Sim& s) {
        const auto& p = s.particles();
        return IndexColumn(p.wall.bottomRows(p.n_total - p.n_soil));
      })
      .def("restore", [](Sim& s, const py::dict& d) {
        // restore the evolving material arrays (checkpoint restart); shapes must match
        auto& p = s.particles();
        auto put = [&](auto& block, const char* key) {
          using B = std::decay_t<decltype(block)>;
          auto a = need(d, key).template cast<py::array_t<typename B::Scalar, py::array::c_style | py::array::forcecast>>();
          const std::ptrdiff_t cols = block.cols();
          if (a.size() != p.n_soil * cols) throw py::value_error(std::string("checkpoint field ") + key + " has the wrong size");
          std::copy(a.data(), a.data() + a.size(), block.data());
        };
        for_each_field<D>([&](const char* name, auto member) { put(p.*member, name); });
        auto walls = need(d, "wall_position").cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
        const std::ptrdiff_t nw = p.n_total - p.n_soil;
        if (walls.size() != nw * D) throw py::value_error("checkpoint wall_position has the wrong size");
        std::copy(walls.data(), walls.data() + walls.size(), p.position.data() + D * p.n_soil);
        s.invalidate_neighbours();
      });
}

}  // namespace

void register_simulation(py::module_& m) {
  py::register_exception<GuardError>(m, "GuardError", PyExc_RuntimeError);
  register_dim<2>(m, "Simulation2D");
  register_dim<3>(m, "Simulation3D");
  py::list names;
  for_each_field<2>([&names](const char* name, auto) { names.append(name); });
  m.attr("particle_fields") = py::tuple(names);
  py::dict terms;
  for (const auto& term : kLedgerTerms) terms[term.name] = term.description;
  m.attr("ledger_terms") = terms;
}

}  // namespace sphsand::bind
