// NumPy conversions of the bindings: checked reads of float64 arrays, views of Eigen storage.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <cstring>
#include <initializer_list>
#include <string>

#include "eacik/types.hpp"

namespace eacik_python {

namespace py = pybind11;

/// A C-contiguous float64 array.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// "(3,)", "(6, 3, 3)": a shape as NumPy prints it.
inline std::string shape_text(const ssize_t* shape, ssize_t ndim) {
  std::string s = "(";
  for (ssize_t i = 0; i < ndim; ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (ndim == 1) s += ",";
  return s + ")";
}

inline std::string shape_text(std::initializer_list<ssize_t> shape) {
  return shape_text(shape.begin(), static_cast<ssize_t>(shape.size()));
}

/// obj as a C-contiguous float64 array: float64 C-contiguous arrays are used as they are, other
/// real arrays (float32, integers, strided views) and sequences are converted (copied). Arrays
/// of another kind (bool, complex, object, strings) are refused with TypeError naming `what`.
inline Array as_real(py::handle obj, const char* what) {
  if (obj.is_none()) throw py::type_error(std::string(what) + ": expected an array, got None");
  py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string(what) + ": expected an array of real numbers, got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(std::string(what) +
                         ": expected an array of real numbers (float or int), got dtype " +
                         std::string(py::str(a.dtype())));
  }
  Array out = Array::ensure(a);
  if (!out) throw py::type_error(std::string(what) + ": cannot be read as float64");
  return out;
}

/// Throws ValueError "<what>: expected shape (3,), got (4,)" unless `a` has exactly `shape`.
inline void require_shape(const py::array& a, std::initializer_list<ssize_t> shape,
                          const char* what) {
  bool ok = a.ndim() == static_cast<ssize_t>(shape.size());
  for (ssize_t i = 0; ok && i < a.ndim(); ++i) ok = a.shape(i) == shape.begin()[i];
  if (!ok) {
    throw py::value_error(std::string(what) + ": expected shape " + shape_text(shape) + ", got " +
                          shape_text(a.shape(), a.ndim()));
  }
}

/// obj read as a float64 array of exactly `shape`.
inline Array read(py::handle obj, std::initializer_list<ssize_t> shape, const char* what) {
  Array a = as_real(obj, what);
  require_shape(a, shape, what);
  return a;
}

/// obj's array header when obj is a NumPy array of native float64 with `ndim` dimensions (any
/// strides), else nullptr. The fast path of the reads below: in a control loop the inputs are
/// such arrays, and NumPy's conversion (PyArray_FromAny), though a no-op for them, costs about
/// 0.2 us per array.
inline const py::detail::PyArray_Proxy* float64_array(py::handle obj, int ndim) {
  if (!py::detail::npy_api::get().PyArray_Check_(obj.ptr())) return nullptr;
  const py::detail::PyArray_Proxy* a = py::detail::array_proxy(obj.ptr());
  if (a->nd != ndim) return nullptr;
  const py::detail::PyArrayDescr_Proxy* d = py::detail::array_descriptor_proxy(a->descr);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  constexpr char kSwapped = '<';
#else
  constexpr char kSwapped = '>';
#endif
  if (d->type_num != py::detail::npy_api::NPY_DOUBLE_ || d->byteorder == kSwapped) return nullptr;
  return a;
}

/// Element (i, j) of a float64 array header, through its strides (memcpy: the data of a NumPy
/// view need not be aligned).
inline double element(const py::detail::PyArray_Proxy* a, ssize_t i, ssize_t j = 0) {
  double x;
  std::memcpy(&x, a->data + i * a->strides[0] + (a->nd > 1 ? j * a->strides[1] : 0), sizeof x);
  return x;
}

/// "what part" ("left position"), or `what` alone; built only where a message needs it.
inline std::string name(const char* what, const char* part) {
  return part ? std::string(what) + " " + part : std::string(what);
}

/// Copies obj, of shape (n,), into v (already of size n); `what` (and `part`) name it in errors.
template <typename Vector>
void read_vector(py::handle obj, Vector& v, const char* what, const char* part = nullptr) {
  const auto n = static_cast<ssize_t>(v.size());
  if (const auto* a = float64_array(obj, 1); a && a->dimensions[0] == n) {
    for (ssize_t i = 0; i < n; ++i) v[i] = element(a, i);
    return;
  }
  const Array a = read(obj, {n}, name(what, part).c_str());
  v = Eigen::Map<const Eigen::VectorXd>(a.data(), v.size());
}

/// Copies a row-major (3, 3) block at p into R.
inline void read_rotation(const double* p, Eigen::Matrix3d& R) {
  R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p);
}

/// Copies obj, of shape (3, 3), into R.
inline void read_rotation(py::handle obj, Eigen::Matrix3d& R, const char* what,
                          const char* part = nullptr) {
  if (const auto* a = float64_array(obj, 2); a && a->dimensions[0] == 3 && a->dimensions[1] == 3) {
    for (ssize_t i = 0; i < 3; ++i) {
      for (ssize_t j = 0; j < 3; ++j) R(i, j) = element(a, i, j);
    }
    return;
  }
  const Array a = read(obj, {3, 3}, name(what, part).c_str());
  read_rotation(a.data(), R);
}

/// Marks a NumPy array read-only.
inline void set_readonly(py::array& a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

/// A NumPy view of Eigen storage (column-major), kept alive by `base`.
template <typename Derived>
py::array view(Eigen::PlainObjectBase<Derived>& m, py::handle base, bool writable) {
  constexpr ssize_t s = sizeof(double);
  py::array a;
  if constexpr (Derived::ColsAtCompileTime == 1) {
    a = py::array_t<double>({static_cast<ssize_t>(m.rows())}, {s}, m.data(), base);
  } else {
    a = py::array_t<double>({static_cast<ssize_t>(m.rows()), static_cast<ssize_t>(m.cols())},
                            {s, s * static_cast<ssize_t>(m.rows())}, m.data(), base);
  }
  if (!writable) set_readonly(a);
  return a;
}

/// A new (C-contiguous) NumPy copy of an Eigen vector or matrix.
template <typename Derived>
py::array copy(const Eigen::MatrixBase<Derived>& m) {
  if constexpr (Derived::ColsAtCompileTime == 1) {
    py::array_t<double> a(static_cast<ssize_t>(m.size()));
    Eigen::Map<Eigen::VectorXd>(a.mutable_data(), m.size()) = m;
    py::array out = std::move(a);
    return out;
  } else {
    py::array_t<double> a({static_cast<ssize_t>(m.rows()), static_cast<ssize_t>(m.cols())});
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        a.mutable_data(), m.rows(), m.cols()) = m;
    py::array out = std::move(a);
    return out;
  }
}

/// Reads a hand's pose into ref: a 4x4 homogeneous matrix (bottom row 0 0 0 1), a
/// (position (3,), rotation (3, 3)) pair, or a PoseReference (whose twist is taken too, unless
/// `twist` is given).
void read_pose(py::handle pose, py::handle twist, eacik::PoseReference<double>& ref,
               const char* what);

}  // namespace eacik_python
