// Python dict (already validated and resolved by sphsand.config) -> the engine's typed structs.
// A missing key here is a programming error of the Python layer, reported as ValueError.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "sphsand/scene.hpp"

namespace py = pybind11;

namespace sphsand::bind {

inline py::object need(const py::dict& d, const char* key) {
  if (!d.contains(key)) throw py::value_error(std::string("missing key '") + key + "'");
  return d[key];
}
inline double num(const py::dict& d, const char* key) { return need(d, key).cast<double>(); }
inline double num_or(const py::dict& d, const char* key, double fallback) {
  return d.contains(key) && !d[key].is_none() ? d[key].cast<double>() : fallback;
}

template <int K>
inline Eigen::Matrix<Real, K, 1> vec(const py::dict& d, const char* key) {
  auto v = need(d, key).cast<std::vector<double>>();
  if (static_cast<int>(v.size()) != K)
    throw py::value_error(std::string(key) + " must have " + std::to_string(K) + " components");
  Eigen::Matrix<Real, K, 1> out;
  for (int k = 0; k < K; ++k) out[k] = v[k];
  return out;
}

ModelParams model_params(const py::dict& d);
/// {model name: its parameter names, in the order of the parameter struct}
py::dict model_parameters();
Numerics numerics(const py::dict& d);
template <int D>
SceneSpec<D> scene_spec(const py::dict& d);

}  // namespace sphsand::bind
