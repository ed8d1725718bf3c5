// Kernels, neighbour search and threads, exposed for tests and analysis.
#include "convert.hpp"
#include "register.hpp"
#include "sphsand/kernels.hpp"
#include "sphsand/neighbours.hpp"
#include "sphsand/parallel.hpp"
#include "sphsand/wall_conditions.hpp"
#include "sphsand/walls.hpp"

namespace sphsand::bind {

namespace {
template <int D>
py::tuple kernel_eval(KernelKind kind, const Eigen::VectorXd& r, double h) {
  Eigen::VectorXd w(r.size()), dw(r.size()), factor(r.size());
  with_kernel<D>(kind, h, [&](const auto& k) {
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      w[i] = k.value(r[i]);
      dw[i] = k.derivative(r[i]);
      factor[i] = k.gradient_factor(r[i]);
    }
  });
  return py::make_tuple(w, dw, factor);
}

/// (W, dW/dr / r) as the pair filter evaluates them (value_and_gradient_factor), at r < 2h only
template <int D>
py::tuple kernel_pair_eval(KernelKind kind, const Eigen::VectorXd& r, double h) {
  Eigen::VectorXd w(r.size()), factor(r.size());
  with_kernel<D>(kind, h, [&](const auto& k) {
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      if (!(r[i] >= 0.0 && r[i] < k.support()))
        throw py::value_error("r = " + std::to_string(r[i]) + ": allowed 0 <= r < 2h (the pair filter evaluates no other)");
      k.value_and_gradient_factor(r[i], w[i], factor[i]);
    }
  });
  return py::make_tuple(w, factor);
}

/// The engine's neighbour path: a Verlet list of skin `skin` (m) built at x, then the pairs
/// within `radius` filtered from it at x_now (x when empty).
template <int D>
py::tuple neighbours(const RowBlock<D>& x, double radius, double skin, const RowBlock<D>& x_now) {
  const RowBlock<D>& now = x_now.rows() ? x_now : x;
  if (now.rows() != x.rows()) throw py::value_error("x_now must have as many rows as positions");
  std::vector<char> active(x.rows(), 1);
  VerletList<D> list;
  list.configure(radius, skin);
  CellGrid<D> grid;
  grid.build(x, active, list.cell_size());
  list.rebuild(grid, x, active, x.rows());
  PairList<D> pairs;
  list.filter_pairs(now, active, WendlandC2<D>(0.5 * radius), x.rows(), pairs);
  // compact (offset, j) in the order of the engine's list
  std::vector<std::int32_t> offset(x.rows() + 1, 0), j;
  for (std::ptrdiff_t i = 0; i < x.rows(); ++i) {
    for (std::int32_t k = pairs.begin(i); k < pairs.end(i); ++k) j.push_back(pairs.j[k]);
    offset[i + 1] = static_cast<std::int32_t>(j.size());
  }
  return py::make_tuple(offset, j, list.stale(now, active));
}
}  // namespace

void register_tools(py::module_& m) {
  m.def("kernel", [](const std::string& name, int dim, const Eigen::VectorXd& r, double h) {
        const KernelKind kind = kernel_from_name(name);
        if (dim == 2) return kernel_eval<2>(kind, r, h);
        if (dim == 3) return kernel_eval<3>(kind, r, h);
        throw py::value_error("dimension must be 2 or 3");
      },
      "(W, dW/dr, dW/dr / r) of the named kernel at distances r", py::arg("name"), py::arg("dim"),
      py::arg("r"), py::arg("h"));
  m.def("kernel_pair_data", [](const std::string& name, int dim, const Eigen::VectorXd& r, double h) {
        const KernelKind kind = kernel_from_name(name);
        if (dim == 2) return kernel_pair_eval<2>(kind, r, h);
        if (dim == 3) return kernel_pair_eval<3>(kind, r, h);
        throw py::value_error("dimension must be 2 or 3");
      },
      "(W, dW/dr / r) of the named kernel at distances r < 2h, as the pair filter evaluates them",
      py::arg("name"), py::arg("dim"), py::arg("r"), py::arg("h"));
  m.def("neighbours_2d", &neighbours<2>, py::arg("positions"), py::arg("radius"),
        py::arg("skin") = 0.0, py::arg("positions_now") = RowBlock<2>(),
        "(offset, j, stale) of the pairs within radius (Verlet list of the given skin)");
  m.def("neighbours_3d", &neighbours<3>, py::arg("positions"), py::arg("radius"),
        py::arg("skin") = 0.0, py::arg("positions_now") = RowBlock<3>(),
        "(offset, j, stale) of the pairs within radius (Verlet list of the given skin)");
  m.def("wall_tangents", [](const Eigen::VectorXd& n) -> Eigen::MatrixXd {
        if (n.size() == 2) return wall_tangents<2>(n.normalized());
        if (n.size() == 3) return wall_tangents<3>(n.normalized());
        throw py::value_error("normal must have 2 or 3 components");
      },
      "the engine's tangent vectors (columns) of a wall normal");
  // the names of the engine's wall conditions (wall_conditions.hpp), for the schema's test
  py::tuple conditions(std::tuple_size_v<WallConditionTypes>);
  std::size_t k = 0;
  std::apply([&](auto... policies) { ((conditions[k++] = py::str(policies.kName)), ...); }, WallConditionTypes{});
  m.attr("wall_conditions") = conditions;
  m.def("set_num_threads", &set_threads);
  m.def("max_threads", &max_threads);
}

}  // namespace sphsand::bind
