// sphsand._core: the compiled engine. Everything user-facing lives in the Python package.
#include "register.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "sphsand C++ SPH engine (Eigen, OpenMP)";
  sphsand::bind::register_simulation(m);
  sphsand::bind::register_models(m);
  sphsand::bind::register_tools(m);
  m.attr("git_revision") = SPHSAND_GIT_REVISION;
  m.attr("version") = SPHSAND_VERSION;
}
