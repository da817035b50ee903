// granular.Hexatic, granular.RDF, granular.StructureFactor: the analysis headers
// (analysis/hexatic.hpp, rdf.hpp, structure_factor.hpp) behind freud-style objects. The object
// holds the parameters, compute() returns it, results are read-only attributes. compute(...,
// reset=False) adds the frame to the frames before it, as structure_analysis does over a dump;
// the loops run without the GIL.
#include "arrays.hpp"

#include <granular/analysis/hexatic.hpp>
#include <granular/analysis/rdf.hpp>
#include <granular/analysis/structure_factor.hpp>

#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <optional>

namespace granular::python {

namespace {

using points_arg = py::array_t<real, py::array::c_style | py::array::forcecast>;

/// A random-phase null of Psi6 (hexatic.hpp): frame averages of the mean and 95th percentile.
struct psi6_null_result {
  real mean, p95, fraction_above;
  std::size_t draws, patches_per_side;
};

/// The library's functor F behind a Python object: made anew from the options when compute()
/// is called with reset (the default), else kept to add the frame to the frames before it.
template <class F, class Options>
struct frames_of {
  const char* name;
  Options opt;
  std::unique_ptr<F> f;

  /// The functor for the next frame; true if it was made anew.
  bool next(bool reset) {
    if (f && !reset) return false;
    f = std::make_unique<F>(opt);
    return true;
  }
  const F& done() const {
    if (!f || f->frames() == 0) throw py::value_error(std::string(name) + ": call compute(box=..., points=...) first");
    return *f;
  }
};

struct hexatic : frames_of<hexatic_order, hexatic_options> {
  hexatic& compute(const py::sequence& box, const points_arg& points, bool reset) {
    const periodic_box b = box_2d(box);
    const auto xy = points_2d(points, "points");
    next(reset);
    py::gil_scoped_release release;
    f->sample(xy, b, static_cast<real>(f->frames()));
    return *this;
  }
};

struct rdf : frames_of<radial_distribution, rdf_options> {
  rdf& compute(const py::sequence& box, const points_arg& points, const std::optional<points_arg>& query, bool reset) {
    const periodic_box b = box_2d(box);
    const auto a = points_2d(points, "points");
    const auto q = query ? points_2d(*query, "query_points") : std::vector<Eigen::Vector2d>{};
    next(reset);
    py::gil_scoped_release release;
    if (query) f->sample(a, q, b);
    else f->sample(a, b);
    return *this;
  }
};

struct structure : frames_of<structure_factor, structure_factor_options> {
  structure& compute(const py::sequence& box, const points_arg& points, bool reset) {
    const periodic_box b = box_2d(box);
    const auto xy = points_2d(points, "points");
    const bool first = next(reset);
    py::gil_scoped_release release;
    static std::mutex planner;  // FFTW's planner (first sample) is not thread-safe
    std::unique_lock lock(planner, std::defer_lock);
    if (first) lock.lock();
    f->sample(xy, b);
    return *this;
  }
  py::array_t<real> map() const {
    const auto& f = done();
    const auto v = f.map();
    py::array_t<real> a({static_cast<py::ssize_t>(f.rows()), static_cast<py::ssize_t>(f.cols())});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return read_only(std::move(a));
  }
  py::array_t<real> axis(bool x) const {
    const auto& f = done();
    const int n = x ? f.n_max_x() : f.n_max_y();
    std::vector<real> k;
    for (int i = -n; i <= n; ++i) k.push_back(x ? f.kx(i) : f.ky(i));
    return array_1d(k);
  }
};

psi6_null_result null_of(const hexatic_order& h, bool patch) {
  if (patch) return {h.patch_null_mean(), h.patch_null_p95(), h.fraction_above_patch_null(), h.null_draws(), h.null_patches()};
  return {h.null_mean(), h.null_p95(), h.fraction_above_null(), h.null_draws(), 0};
}

void bind_hexatic(py::module_& m) {
  py::class_<psi6_null_result>(m, "Psi6Null", "A random-phase null of Psi6 (frame averages since the last reset)")
      .def_readonly("mean", &psi6_null_result::mean)
      .def_readonly("p95", &psi6_null_result::p95, "95th percentile: Psi6 above it is 'ordered against this null'")
      .def_readonly("fraction_above", &psi6_null_result::fraction_above, "fraction of frames whose Psi6 exceeds their own p95")
      .def_readonly("draws", &psi6_null_result::draws)
      .def_readonly("patches_per_side", &psi6_null_result::patches_per_side, "0 for the particle null")
      .def("__repr__", [](const psi6_null_result& n) {
        return "<granular.Psi6Null mean " + std::to_string(n.mean) + ", p95 " + std::to_string(n.p95) + ">";
      });
  py::class_<hexatic>(m, "Hexatic", "Hexatic order Psi6 with Voronoi neighbours in a 2D periodic box (analysis/hexatic.hpp)")
      .def(py::init([](std::size_t null_draws, std::size_t null_patches, std::uint64_t seed) {
             return hexatic{{"Hexatic", hexatic_options{.null_draws = null_draws, .null_patches = null_patches, .null_seed = seed}, {}}};
           }),
           py::kw_only(), py::arg("null_draws") = 64, py::arg("null_patches") = 4, py::arg("seed") = hexatic_options{}.null_seed)
      .def("compute", &hexatic::compute, py::kw_only(), py::arg("box"), py::arg("points"), py::arg("reset") = true,
           py::return_value_policy::reference_internal)
      .def_property_readonly("order", [](const hexatic& x) { return x.done().last(); }, "|Psi6| of the last frame")
      .def_property_readonly("particle_order", [](const hexatic& x) { return array_1d(x.done().local()); },
                             "(N,) complex psi6_i of the last frame")
      .def_property_readonly("local_order", [](const hexatic& x) { return mean_abs_psi6(x.done().local()); },
                             "(1/N) sum_i |psi6_i| of the last frame")
      .def_property_readonly("neighbor_counts", [](const hexatic& x) {
        const auto& t = x.done().tessellation();
        std::vector<std::int64_t> n(t.size());
        for (std::size_t i = 0; i < n.size(); ++i) n[i] = static_cast<std::int64_t>(t.count(i));
        return array_1d(n);
      }, "(N,) Voronoi neighbours of each point")
      .def_property_readonly("null", [](const hexatic& x) { return null_of(x.done(), true); },
                             "patch null (what structure_analysis reports as patch_null)")
      .def_property_readonly("particle_null", [](const hexatic& x) { return null_of(x.done(), false); })
      .def_property_readonly("frames", [](const hexatic& x) { return x.f ? x.f->frames() : 0; })
      .def_property_readonly("orders", [](const hexatic& x) { return array_1d(x.done().values()); }, "Psi6 per frame")
      .def_property_readonly("mean_order", [](const hexatic& x) { return x.done().mean(); })
      .def_property_readonly("order_stderr", [](const hexatic& x) { return x.done().standard_error(); },
                             "block-average standard error of mean_order (NaN below 2 frames)");
}

void bind_rdf(py::module_& m) {
  py::class_<rdf>(m, "RDF", "g(R) in a 2D periodic box (analysis/rdf.hpp); lengths in units of diameter")
      .def(py::init([](real bin_width, real r_max, real diameter) {
             rdf x{{"RDF", rdf_options{.diameter = diameter, .bin_width = bin_width, .r_max = r_max}, {}}};
             radial_distribution check(x.opt);  // refuses bad options now, with the header's message
             return x;
           }),
           py::kw_only(), py::arg("bin_width"), py::arg("r_max") = 0.0, py::arg("diameter") = 1.0)
      .def("compute", &rdf::compute, py::kw_only(), py::arg("box"), py::arg("points"), py::arg("query_points") = py::none(),
           py::arg("reset") = true, py::return_value_policy::reference_internal)
      .def_property_readonly("bin_centers", [](const rdf& x) { return array_1d(x.done().r_over_d()); })
      .def_property_readonly("rdf", [](const rdf& x) { return array_1d(x.done().g()); })
      .def_property_readonly("rdf_err", [](const rdf& x) { return array_1d(x.done().g_err()); },
                             "block-average standard error per bin (NaN below 2 frames)")
      .def_property_readonly("n_r", [](const rdf& x) { return array_1d(x.done().coordination()); },
                             "running coordination number at each bin's outer edge")
      .def_property_readonly("frames", [](const rdf& x) { return x.f ? x.f->frames() : 0; });
}

void bind_structure_factor(py::module_& m) {
  py::class_<structure>(m, "StructureFactor",
                        "S(k) = |rho(k)|^2 / N on the box's wave vectors (analysis/structure_factor.hpp); k in units of 1/diameter")
      .def(py::init([](std::optional<int> n_max, std::optional<real> k_max, real diameter, int spread) {
             if (n_max.has_value() == k_max.has_value())
               throw py::value_error("StructureFactor: give exactly one of n_max (wave numbers per axis) and k_max");
             if (n_max && *n_max < 1) throw py::value_error("StructureFactor: n_max = " + std::to_string(*n_max) + " must be >= 1");
             structure x{{"StructureFactor", structure_factor_options{.diameter = diameter, .k_max = k_max.value_or(1.0),
                                                                        .n_max = n_max.value_or(0), .spread = spread}, {}}};
             structure_factor check(x.opt);
             return x;
           }),
           py::kw_only(), py::arg("n_max") = py::none(), py::arg("k_max") = py::none(), py::arg("diameter") = 1.0,
           py::arg("spread") = 12)
      .def("compute", &structure::compute, py::kw_only(), py::arg("box"), py::arg("points"), py::arg("reset") = true,
           py::return_value_policy::reference_internal)
      .def_property_readonly("kx", [](const structure& x) { return x.axis(true); }, "(2 n_max_x + 1,) k_x of the map's rows")
      .def_property_readonly("ky", [](const structure& x) { return x.axis(false); }, "(2 n_max_y + 1,) k_y of its columns")
      .def_property_readonly("S", &structure::map, "(rows, cols) frame-averaged S map, S[i, j] at (kx[i], ky[j])")
      .def_property_readonly("k_radial", [](const structure& x) { return array_1d(x.done().radial_k()); })
      .def_property_readonly("S_radial", [](const structure& x) { return array_1d(x.done().radial_s()); })
      .def_property_readonly("S_radial_err", [](const structure& x) { return array_1d(x.done().radial_err()); })
      .def_property_readonly("radial_modes", [](const structure& x) {
        const auto m = x.done().radial_modes();
        return array_1d(std::vector<std::int64_t>(m.begin(), m.end()));
      })
      .def_property_readonly("frames", [](const structure& x) { return x.f ? x.f->frames() : 0; });
}

}  // namespace

void bind_analysis(py::module_& m) {
  bind_hexatic(m);
  bind_rdf(m);
  bind_structure_factor(m);
}

}  // namespace granular::python
