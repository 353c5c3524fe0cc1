// Internal to the Python module: the numpy arrays both of its files (module.cpp, retrieval.cpp)
// hand out, and the path argument they both take.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace reebshape::python {

namespace py = pybind11;

/// A read-only numpy array over `data` (no copy); `base` keeps the memory alive.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, py::handle base) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <class T>
py::array vector_view(const std::vector<T>& v, py::handle base) {
  return view(v.data(), {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, base);
}

/// A numpy array that owns a vector moved into it (data made by the call: no copy either), of the
/// given row-major shape; one dimension of the vector's size when `shape` is empty.
template <class T>
py::array owning_array(std::vector<T> v, std::vector<py::ssize_t> shape = {}) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  if (shape.empty()) shape = {static_cast<py::ssize_t>(heap->size())};
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (std::size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  return py::array_t<T>(std::move(shape), std::move(strides), heap->data(), owner);
}

/// os.fspath(x) when x is a str or a path-like object, else nullopt.
inline std::optional<std::string> as_path(py::handle x) {
  if (py::isinstance<py::str>(x)) return x.cast<std::string>();
  if (py::hasattr(x, "__fspath__")) return py::module_::import("os").attr("fspath")(x).cast<std::string>();
  return std::nullopt;
}

}  // namespace reebshape::python
