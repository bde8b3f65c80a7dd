// Bindings of the stand-alone building blocks, for tests against NumPy references.
#include <pybind11/stl.h>

#include "sph/boundary.hpp"
#include "core/kernel.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "sph/wcsph.hpp"
#include "arrays.hpp"

namespace py = pybind11;
using namespace itsph;
using namespace itsph::bindings;

void register_kernels(py::module_& m) {
    m.def(
        "kernel_w",
        [](py::array_t<Real, py::array::c_style | py::array::forcecast> r, Real h, const std::string& kernel) {
            const SmoothingKernel k(h, parse_choice<KernelKind>("kernel", kernel));
            py::array_t<Real> out(r.size());
            const Real* in = r.data();
            Real* o = out.mutable_data();
            for (py::ssize_t i = 0; i < r.size(); ++i) o[i] = k.w(in[i]);
            return out;
        },
        py::arg("r"), py::arg("h"), py::arg("kernel") = "cubic",
        "W(r) for distances r (flattened), kernel 'cubic' or 'wendland' of support h");
    m.def(
        "kernel_grad_w",
        [](py::handle x, Real h, const std::string& kernel) {
            const SmoothingKernel k(h, parse_choice<KernelKind>("kernel", kernel));
            std::vector<Vec3> xs = to_vec3s(x, "x");
            for (Vec3& v : xs) v = k.grad_w(v);
            py::array_t<Real> out({static_cast<py::ssize_t>(xs.size()), py::ssize_t(3)});
            auto o = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < xs.size(); ++i)
                for (int a = 0; a < 3; ++a) o(i, a) = xs[i][a];
            return out;
        },
        py::arg("x"), py::arg("h"), py::arg("kernel") = "cubic",
        "∇W at offsets x (N, 3), kernel 'cubic' or 'wendland' of support h");
    m.def("simd_level", &simd_level, "the instruction set of the neighbour search's distance test: avx512, avx2, sse2 or scalar");
    m.def("set_simd_level", &set_simd_level, py::arg("level"),
          "choose it: auto, avx512, avx2, sse2 or scalar (the same pairs from each; for tests and measurements)");
    m.def(
        "find_neighbors",
        [](py::handle query, py::handle points, Real h, const Box& domain, std::optional<std::vector<Index>> rows) {
            const std::vector<Vec3> q = to_vec3s(query, "query"), x = to_vec3s(points, "points");
            if (rows)
                for (Index r : *rows)
                    if (r >= q.size()) throw py::value_error("rows: index " + std::to_string(r) + " out of range");
            NeighborGrid grid(domain, h);
            grid.build(x);
            NeighborList out;
            grid.find_neighbors(q, x, rows ? &*rows : nullptr, out);
            return py::make_tuple(py::array_t<Index>(out.offsets.size(), out.offsets.data()),
                                  py::array_t<Index>(out.indices.size(), out.indices.data()));
        },
        py::arg("query"), py::arg("points"), py::arg("h"), py::arg("domain"), py::arg("rows") = py::none(),
        "CSR neighbour lists of query points (or the subset `rows`) among points, |x_ij| < h");
    m.def(
        "akinci_volumes",
        [](py::handle x, Real h) {
            const std::vector<Real> v = akinci_volumes(to_vec3s(x, "x"), SmoothingKernel(h));
            return py::array_t<Real>(v.size(), v.data());
        },
        py::arg("x"), py::arg("h"));
    m.def(
        "sample_box_surface",
        [](const Box& b, Real spacing, bool open_top) {
            return vec3_copy(sample_box_surface(b, spacing, open_top));
        },
        py::arg("box"), py::arg("spacing"), py::arg("open_top") = false);
    m.def(
        "wall_normals",
        [](py::handle x, Real h) {
            const std::vector<Vec3> p = to_vec3s(x, "x");
            const SmoothingKernel kernel(h);
            return vec3_copy(wall_normals(p, akinci_volumes(p, kernel), kernel));
        },
        py::arg("x"), py::arg("h"),
        "(B, 3) the unit normal line of a one-layer wall at each point (sign arbitrary; 0 without neighbours): "
        "the smallest principal axis of the neighbours within h, or at an edge or corner the bisector of the faces");
    m.def(
        "lattice_kernel_sum",
        [](Real h, Real spacing, const std::string& kernel) {
            return lattice_kernel_sum(SmoothingKernel(h, parse_choice<KernelKind>("kernel", kernel)), spacing);
        },
        py::arg("h"), py::arg("spacing"), py::arg("kernel") = "cubic");
}
