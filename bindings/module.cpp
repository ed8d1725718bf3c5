// sphsand._core: the compiled engine. Everything user-facing lives in the Python package.
#include "register.hpp"
#include "sphsand_engine_identity.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "sphsand C++ SPH engine (Eigen, OpenMP)";
  sphsand::bind::register_simulation(m);
  sphsand::bind::register_models(m);
  sphsand::bind::register_tools(m);
  m.attr("git_revision") = sphsand::bind::git_revision();  // informative: the record carries it
  // what keys checkpoints and workflow jobs: a hash of the engine's sources and build options
  m.attr("engine_identity") = SPHSAND_ENGINE_IDENTITY;
  m.attr("build_options") = SPHSAND_BUILD_OPTIONS;
  m.attr("version") = SPHSAND_VERSION;
}
