// numpy <-> std::vector helpers shared by the native modules (_inshape, _identify): one place for
// the conversion rules and their error messages.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace inshape::python {

namespace py = pybind11;

// A C-contiguous float64 array; anything array-like (lists, ints, float32) is converted on the way in.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A fresh numpy array holding a copy of `v`.
template <typename T>
py::array_t<T> to_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The elements of a one-dimensional array; `what` names the argument in the error.
inline std::vector<double> to_vector(const Array& a, const char* what = "array") {
  if (a.ndim() != 1) throw std::invalid_argument(std::string(what) + " must be a one-dimensional array");
  return std::vector<double>(a.data(), a.data() + a.size());
}

// True for a Python int or float (not bool-like arrays): the "scalar in, scalar out" rule.
inline bool is_scalar(const py::handle& h) {
  return py::isinstance<py::float_>(h) || py::isinstance<py::int_>(h) ||
         (py::isinstance<py::array>(h) && py::reinterpret_borrow<py::array>(h).ndim() == 0);
}

}  // namespace inshape::python
