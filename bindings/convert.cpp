// Dict -> typed structs (see convert.hpp).
#include "convert.hpp"

#include "sphsand/wall_conditions.hpp"

namespace sphsand::bind {

ModelParams model_params(const py::dict& d) {
  const auto name = need(d, "name").cast<std::string>();
  ModelParams out;
  bool found = false;
  Models::for_each([&](const auto* tag) {
    using Params = typename std::remove_cv_t<std::remove_pointer_t<decltype(tag)>>::Params;
    if (found || name != Params::kName) return;
    Params p;
    Params::for_each_parameter([&](const char* key, auto member) {
      using Value = std::remove_reference_t<decltype(p.*member)>;
      p.*member = static_cast<Value>(num(d, key));
    });
    out = p;
    found = true;
  });
  if (!found) {
    std::string allowed;
    for (const auto& n : model_names()) allowed += (allowed.empty() ? "" : ", ") + n;
    throw py::value_error("model.name = '" + name + "': allowed: " + allowed);
  }
  return out;
}

py::dict model_parameters() {
  py::dict out;
  Models::for_each([&](const auto* tag) {
    using Params = typename std::remove_cv_t<std::remove_pointer_t<decltype(tag)>>::Params;
    py::list keys;
    Params::for_each_parameter([&](const char* key, auto) { keys.append(key); });
    out[Params::kName] = keys;
  });
  return out;
}

Numerics numerics(const py::dict& d) {
  // every key is required: the defaults are the schema's, filled by the Python boundary
  Numerics n;
  n.kernel = kernel_from_name(need(d, "kernel").cast<std::string>());
  Numerics::for_each_number([&](const char* key, auto member) { n.*member = num(d, key); });
  Numerics::for_each_switch([&](const char* key, auto member) { n.*member = need(d, key).cast<bool>(); });
  n.sort_interval = static_cast<int>(num(d, "sort_interval"));
  // null in the schema: no bound, and the adaptive step
  const py::object max_dt = need(d, "max_dt");
  n.max_dt = max_dt.is_none() ? std::numeric_limits<Real>::infinity() : max_dt.cast<Real>();
  n.time_step = num_or(d, "time_step", 0.0);
  return n;
}

namespace {
template <int K>
RowBlock<K> rows(const py::object& o) {
  if (o.is_none()) return RowBlock<K>();
  auto a = o.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  if (a.ndim() != 2 || a.shape(1) != K)
    throw py::value_error("array must have shape (N, " + std::to_string(K) + ")");
  return Eigen::Map<const RowBlock<K>>(a.data(), a.shape(0), K);
}
}  // namespace

template <int D>
SceneSpec<D> scene_spec(const py::dict& d) {
  SceneSpec<D> s;
  s.spacing = num(d, "spacing");
  s.density = num(d, "density");
  s.gravity = vec<D>(d, "gravity");
  const py::dict domain = need(d, "domain");
  s.domain_lower = vec<D>(domain, "lower");
  s.domain_upper = vec<D>(domain, "upper");
  s.numerics = numerics(need(d, "numerics"));
  s.model = model_params(need(d, "model"));
  s.positions = rows<D>(need(d, "positions"));
  if (d.contains("velocities")) s.velocities = rows<D>(d["velocities"]);
  if (d.contains("stresses")) s.stresses = rows<6>(d["stresses"]);
  for (const auto& item : need(d, "walls").cast<py::list>()) {
    const py::dict w = item.cast<py::dict>();
    WallSpec<D> wall;
    wall.name = need(w, "name").cast<std::string>();
    wall.point = vec<D>(w, "point");
    wall.normal = vec<D>(w, "normal").normalized();
    wall.lower = vec<D - 1>(w, "lower");
    wall.upper = vec<D - 1>(w, "upper");
    wall.condition = wall_condition_named(need(w, "condition").cast<std::string>());
    wall.friction = num(w, "friction");
    wall.velocity = vec<D>(w, "velocity");
    wall.motion_start = num(w, "motion_start");
    wall.motion_end = num_or(w, "motion_end", std::numeric_limits<Real>::infinity());
    wall.removal_time = num_or(w, "removal_time", std::numeric_limits<Real>::infinity());
    wall.layers = static_cast<int>(num(w, "layers"));
    s.walls.push_back(wall);
  }
  return s;
}

template SceneSpec<2> scene_spec<2>(const py::dict&);
template SceneSpec<3> scene_spec<3>(const py::dict&);

}  // namespace sphsand::bind
