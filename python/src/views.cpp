#include "bindings.hpp"

namespace granular_rods {

py::array view(const double* data, py::ssize_t rows, py::ssize_t columns, py::ssize_t row_stride,
               py::handle owner, bool writable) {
  std::vector<py::ssize_t> shape{rows}, strides{row_stride};
  if (columns > 0) {
    shape.push_back(columns);
    strides.push_back(static_cast<py::ssize_t>(sizeof(double)));
  }
  static const double none = 0.0;  // an empty array still needs an address to view
  py::array a(py::dtype::of<double>(), shape, strides, data ? data : &none, owner);
  if (!writable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array vec3_view(const std::vector<Eigen::Vector3d>& v, py::handle owner, bool writable) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "3-vectors without padding");
  return view(v.empty() ? nullptr : v.front().data(), static_cast<py::ssize_t>(v.size()), 3,
              static_cast<py::ssize_t>(sizeof(Eigen::Vector3d)), owner, writable);
}

py::array scalar_view(const std::vector<double>& v, py::handle owner) {
  return view(v.data(), static_cast<py::ssize_t>(v.size()), 0, static_cast<py::ssize_t>(sizeof(double)), owner);
}

}  // namespace granular_rods
