// The registration functions of the extension module; module.cpp only calls them.
#pragma once

#include <pybind11/pybind11.h>

namespace sphsand::bind {
void register_simulation(pybind11::module_& m);
void register_models(pybind11::module_& m);
void register_tools(pybind11::module_& m);
/// the git revision of the build (bindings/revision.cpp)
const char* git_revision();
}  // namespace sphsand::bind
