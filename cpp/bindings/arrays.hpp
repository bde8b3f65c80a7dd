// Zero-copy NumPy views of engine arrays, and conversions from NumPy input.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/types.hpp"

namespace itsph::bindings {

namespace py = pybind11;

/// (N, 3) float64 view of a Vec3 array; `owner` is kept alive by the view.
inline py::array vec3_view(std::vector<Vec3>& data, py::handle owner, bool writable) {
    py::array a(py::dtype::of<Real>(), {static_cast<py::ssize_t>(data.size()), py::ssize_t(3)},
                {static_cast<py::ssize_t>(sizeof(Vec3)), static_cast<py::ssize_t>(sizeof(Real))},
                data.empty() ? nullptr : data.data()->data(), owner);
    if (!writable) a.attr("setflags")(py::arg("write") = false);
    return a;
}

/// (N,) view of a scalar array; `owner` is kept alive by the view.
template <class T>
py::array scalar_view(std::vector<T>& data, py::handle owner, bool writable) {
    py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(data.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                data.empty() ? nullptr : data.data(), owner);
    if (!writable) a.attr("setflags")(py::arg("write") = false);
    return a;
}

/// Copy an (N, 3) array-like of floats into Vec3s; `field` names it in errors.
inline std::vector<Vec3> to_vec3s(const py::handle& obj, const char* field) {
    auto a = py::array_t<Real, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a) throw py::value_error(std::string(field) + " must be an array of floats");
    if (a.ndim() == 1 && a.shape(0) == 0) return {};
    if (a.ndim() != 2 || a.shape(1) != 3)
        throw py::value_error(std::string(field) + " must have shape (N, 3), got " +
                              py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))).cast<std::string>());
    std::vector<Vec3> out(static_cast<std::size_t>(a.shape(0)));
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) out[i] = Vec3(r(i, 0), r(i, 1), r(i, 2));
    return out;
}

inline Vec3 to_vec3(const py::handle& obj, const char* field) {
    std::vector<Real> v;
    try {
        v = obj.cast<std::vector<Real>>();
    } catch (const py::cast_error&) {
        throw py::value_error(std::string(field) + " must be 3 floats, got " + py::repr(obj).cast<std::string>());
    }
    if (v.size() != 3) throw py::value_error(std::string(field) + " must be 3 floats, got " + py::repr(obj).cast<std::string>());
    return Vec3(v[0], v[1], v[2]);
}

/// A copy of `p` as a new (N, 3) array.
inline py::array_t<Real> vec3_copy(const std::vector<Vec3>& p) {
    py::array_t<Real> out({static_cast<py::ssize_t>(p.size()), py::ssize_t(3)});
    auto o = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int a = 0; a < 3; ++a) o(i, a) = p[i][a];
    return out;
}

inline py::tuple vec3_tuple(const Vec3& v) { return py::make_tuple(v[0], v[1], v[2]); }

}  // namespace itsph::bindings
