// Kernels, neighbour search and threads, exposed for tests and analysis.
#include "convert.hpp"
#include "register.hpp"
#include "sphsand/kernels.hpp"
#include "sphsand/neighbours.hpp"
#include "sphsand/parallel.hpp"
#include "sphsand/walls.hpp"

namespace sphsand::bind {

namespace {
template <int D>
py::tuple kernel_eval(KernelKind kind, const Eigen::VectorXd& r, double h) {
  Eigen::VectorXd w(r.size()), dw(r.size());
  with_kernel<D>(kind, h, [&](const auto& k) {
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      w[i] = k.value(r[i]);
      dw[i] = k.derivative(r[i]);
    }
  });
  return py::make_tuple(w, dw);
}

template <int D>
py::tuple neighbours(const RowBlock<D>& x, double radius) {
  CellGrid<D> grid;
  std::vector<char> active(x.rows(), 1);
  grid.build(x, active, radius);
  PairList<D> pairs;
  grid.find_pairs(x, active, x.rows(), WendlandC2<D>(0.5 * radius), pairs);
  return py::make_tuple(pairs.offset, pairs.j);
}
}  // namespace

void register_tools(py::module_& m) {
  m.def("kernel", [](const std::string& name, int dim, const Eigen::VectorXd& r, double h) {
        const KernelKind kind = kernel_from_name(name);
        if (dim == 2) return kernel_eval<2>(kind, r, h);
        if (dim == 3) return kernel_eval<3>(kind, r, h);
        throw py::value_error("dimension must be 2 or 3");
      },
      "(W, dW/dr) of the named kernel at distances r", py::arg("name"), py::arg("dim"),
      py::arg("r"), py::arg("h"));
  m.def("neighbours_2d", &neighbours<2>, py::arg("positions"), py::arg("radius"));
  m.def("neighbours_3d", &neighbours<3>, py::arg("positions"), py::arg("radius"));
  m.def("wall_tangents", [](const Eigen::VectorXd& n) -> Eigen::MatrixXd {
        if (n.size() == 2) return wall_tangents<2>(n.normalized());
        if (n.size() == 3) return wall_tangents<3>(n.normalized());
        throw py::value_error("normal must have 2 or 3 components");
      },
      "the engine's tangent vectors (columns) of a wall normal");
  m.def("set_num_threads", &set_threads);
  m.def("max_threads", &max_threads);
}

}  // namespace sphsand::bind
