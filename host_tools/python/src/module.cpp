// module.cpp — `roam._roam`, the compiled half of the Python package `roam`: the module, the
// error translation, scenes, LASA files and the benchmark metrics (models and learning are in
// model.cpp). The Python half (host_tools/python/roam/) gives these their public names.
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "roam_codegen/export.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_plot/plot.hpp"

namespace roam_python {

namespace {

using roam_host::InputError;
namespace metrics = roam_host::metrics;

constexpr int kMaxSteps = 10'000'000;  // as roam rollout: beyond this the arrays are gigabytes

void check_steps(double dt, int steps) {
  if (!(dt > 0.0 && std::isfinite(dt))) {
    fail("dt: must be a finite number > 0 (got " + std::to_string(dt) + ")");
  }
  if (steps < 1 || steps > kMaxSteps) {
    fail("steps: must be 1 to " + std::to_string(kMaxSteps) + " (got " + std::to_string(steps) + ")");
  }
}

py::array_t<double> trajectory_array(const metrics::Trajectory& t) {
  py::array_t<double> a({static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(t.dim)});
  std::copy(t.x.begin(), t.x.end(), a.mutable_data());
  return a;
}

metrics::Trajectory as_trajectory(const py::handle& value, const std::string& what, int dimension) {
  const Points a = as_points(value, what, dimension);
  require_finite(a, what);
  return metrics::Trajectory{dimension, std::vector<double>(a.data(), a.data() + a.size())};
}

}  // namespace

/// Every step is taken (stop speed 0), as `roam rollout` does: steps + 1 rows.
py::tuple rollout_arrays(const metrics::VectorField& field, const std::vector<double>& start,
                         double dt, int steps) {
  check_steps(dt, steps);
  metrics::Rollout r;
  {
    py::gil_scoped_release release;
    r = metrics::rollout(field, start, dt, steps, 0.0);
  }
  return py::make_tuple(trajectory_array(r.path), trajectory_array(r.velocity));
}

roam_host::metrics::VectorField scene_vector_field(const SceneObject& scene) {
  return [&scene](const double* x, double* v) {
    std::visit(
        [&](const auto& s) {
          constexpr int D = std::decay_t<decltype(s.dynamics.attractor)>::RowsAtCompileTime;
          const roam::Result<double, D> r =
              roam::evaluate(s, roam::Vector<double, D>(Eigen::Map<const roam::Vector<double, D>>(x)));
          for (int i = 0; i < D; ++i) v[i] = r.velocity[i];
        },
        scene.scene);
  };
}

namespace {

const char* kSceneDoc = R"(A scene as roam's scene files hold it (the compiled part of roam.Scene).

Made by SceneData.load(path) or SceneData.parse(json_text, source); the scene file's checks
apply, and errors are ValueError "source: json.path: what".)";

// A field (a SceneData, or a ModelData with an optional SceneData) as the metrics' VectorField.
metrics::VectorField any_field(const py::handle& field, const py::handle& scene, int* dimension) {
  if (py::isinstance<SceneObject>(field)) {
    if (!scene.is_none()) fail("scene: only with a model (a scene has its own obstacles)");
    const SceneObject& s = field.cast<const SceneObject&>();
    *dimension = roam_host::dimension_of(s.scene);
    return scene_vector_field(s);
  }
  if (py::isinstance<ModelObject>(field)) {
    const ModelObject& model = field.cast<const ModelObject&>();
    *dimension = model.data.dimension;
    const SceneObject* obstacles = scene.is_none() ? nullptr : &scene.cast<const SceneObject&>();
    return model_vector_field(model, obstacles);
  }
  fail("field: expected a roam.Scene or a roam.Model");
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<SceneObject>(m, "SceneData", kSceneDoc)
      .def_static(
          "load",
          [](const std::string& path) { return SceneObject{roam_host::load_scene(path), path}; },
          py::arg("path"), "Reads and checks a scene file (JSON).")
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source) {
            return SceneObject{roam_host::parse_scene(text, source), source};
          },
          py::arg("text"), py::arg("source"),
          "Checks a scene document given as JSON text; `source` names it in messages.")
      .def_property_readonly("dimension",
                             [](const SceneObject& s) { return roam_host::dimension_of(s.scene); })
      .def_readonly("source", &SceneObject::source)
      .def_property_readonly("method",
                             [](const SceneObject& s) {
                               return std::string(roam_host::method_name(
                                   std::visit([](const auto& x) { return x.method; }, s.scene)));
                             })
      .def_property_readonly("attractor",
                             [](const SceneObject& s) {
                               return std::visit(
                                   [](const auto& x) {
                                     const auto& a = x.dynamics.attractor;
                                     return std::vector<double>(a.data(), a.data() + a.size());
                                   },
                                   s.scene);
                             })
      .def("to_json", [](const SceneObject& s) { return roam_host::format_scene(s.scene); },
           "The scene as scene-file JSON (what save() writes).")
      .def("save", [](const SceneObject& s, const std::string& path) { roam_host::save_scene(s.scene, path); },
           py::arg("path"), "Writes the scene file, atomically.")
      .def(
          "evaluate",
          [](const SceneObject& s, const py::handle& points, const std::string& method, int threads) {
            const roam_host::AnyScene scene = with_method(s, method);
            return std::visit(
                [&](const auto& x) {
                  constexpr int D = std::decay_t<decltype(x.dynamics.attractor)>::RowsAtCompileTime;
                  const Points p = as_points(points, "points", D);
                  return evaluate_batch<D>(
                      [&x](const roam::Vector<double, D>& q) { return roam::evaluate(x, q); }, p,
                      threads);
                },
                scene);
          },
          py::arg("points"), py::arg("method") = "", py::arg("threads") = 1,
          "Velocities (N, D) and status bits (N,) at points (N, D).")
      .def(
          "rollout",
          [](const SceneObject& s, const py::handle& start, double dt, int steps, const std::string& method) {
            const SceneObject scene{with_method(s, method), s.source};
            const std::vector<double> x0 = as_start(start, roam_host::dimension_of(scene.scene));
            return rollout_arrays(scene_vector_field(scene), x0, dt, steps);
          },
          py::arg("start"), py::arg("dt") = 0.01, py::arg("steps") = 3000, py::arg("method") = "",
          "Explicit Euler from start: positions and velocities, steps + 1 rows each.")
      .def(
          "export_header",
          [](const SceneObject& s, const std::string& scalar, const std::string& name) {
            return roam_codegen::scene_header(s.scene, roam_codegen::parse_scalar(scalar), name, s.source);
          },
          py::arg("scalar"), py::arg("name"), "The scene as a constexpr table header (roam export).")
      .def("default_plot_range",
           [](const SceneObject& s) {
             if (roam_host::dimension_of(s.scene) != 2) fail(s.source + ": is a 3D scene; plots are 2D only");
             const roam_host::PlotRange r = roam_host::default_plot_range(std::get<roam_host::Scene2d>(s.scene));
             return py::make_tuple(r.xmin, r.xmax, r.ymin, r.ymax);
           })
      .def(
          "plot_png",
          [](const SceneObject& s, const std::string& path, int width, int height) {
            if (roam_host::dimension_of(s.scene) != 2) fail(s.source + ": is a 3D scene; plots are 2D only");
            roam_host::PlotOptions options;
            options.width = width;
            options.height = height;
            py::gil_scoped_release release;
            roam_host::plot_field_png(std::get<roam_host::Scene2d>(s.scene), options, path);
          },
          py::arg("path"), py::arg("width") = 900, py::arg("height") = 700,
          "The picture `roam plot --scene` draws (cairo), as a PNG file.");
}

}  // namespace roam_python

namespace {

using namespace roam_python;

py::list load_lasa(const std::string& path, const std::vector<int>& demos, int subsample) {
  const roam_host::DemonstrationSet set = roam_host::load_lasa(path, demos, subsample);
  py::list out;
  for (const roam_host::Demonstration& d : set.demos) {
    const auto n = static_cast<py::ssize_t>(d.size());
    py::array_t<double> t(n), position({n, py::ssize_t(2)}), velocity({n, py::ssize_t(2)});
    std::copy(d.t.begin(), d.t.end(), t.mutable_data());
    std::copy(d.position.begin(), d.position.end(), position.mutable_data());
    std::copy(d.velocity.begin(), d.velocity.end(), velocity.mutable_data());
    out.append(py::make_tuple(t, position, velocity));
  }
  return out;
}

double field_metric(const py::handle& field, const py::handle& scene, const py::handle& positions,
                    const py::handle& velocities, bool rmse) {
  int dimension = 0;
  const metrics::VectorField f = any_field(field, scene, &dimension);
  const metrics::Trajectory x = as_trajectory(positions, "positions", dimension);
  const metrics::Trajectory v = as_trajectory(velocities, "velocities", dimension);
  if (x.size() != v.size()) {
    fail("velocities: expected as many rows as positions (" + std::to_string(x.size()) + "), got " +
         std::to_string(v.size()));
  }
  py::gil_scoped_release release;
  return rmse ? metrics::velocity_rmse(f, x, v) : metrics::edot(f, x, v);
}

}  // namespace

PYBIND11_MODULE(_roam, m) {
  m.doc() = "roam's compiled core and host tools; use the package `roam`, not this module.";
  m.attr("__version__") = ROAM_VERSION;

  // InputError is what every host library throws for a user's mistake: ValueError, same text.
  // The metrics' std::invalid_argument / std::domain_error are pybind11's ValueError already.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const roam_host::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.attr("STATUS_OK") = static_cast<std::uint32_t>(roam::kStatusOk);
  m.attr("FAULT_NON_FINITE_INPUT") = static_cast<std::uint32_t>(roam::kFaultNonFiniteInput);
  m.attr("FAULT_NON_FINITE_RESULT") = static_cast<std::uint32_t>(roam::kFaultNonFiniteResult);
  m.attr("INFO_INSIDE_OBSTACLE") = static_cast<std::uint32_t>(roam::kInfoInsideObstacle);
  m.attr("INFO_CAPACITY_EXCEEDED") = static_cast<std::uint32_t>(roam::kInfoCapacityExceeded);
  m.attr("INFO_OUTSIDE_REGIONS") = static_cast<std::uint32_t>(roam::kInfoOutsideRegions);
  m.attr("FAULT_MASK") = static_cast<std::uint32_t>(roam::kFaultMask);
  m.attr("SCENE_CAPACITY") = roam_host::kSceneCapacity;

  bind_scene(m);
  bind_model(m);

  m.def("load_lasa", &load_lasa, py::arg("path"), py::arg("demos"), py::arg("subsample"),
        "LASA .mat demonstrations as (t, position, velocity) arrays.");
  m.def(
      "metric_rmse",
      [](const py::handle& field, const py::handle& scene, const py::handle& x, const py::handle& v) {
        return field_metric(field, scene, x, v, true);
      },
      py::arg("field"), py::arg("scene"), py::arg("positions"), py::arg("velocities"));
  m.def(
      "metric_edot",
      [](const py::handle& field, const py::handle& scene, const py::handle& x, const py::handle& v) {
        return field_metric(field, scene, x, v, false);
      },
      py::arg("field"), py::arg("scene"), py::arg("positions"), py::arg("velocities"));
  m.def(
      "metric_dtwd",
      [](const py::handle& field, const py::handle& scene, const py::handle& demo, int start_index,
         double dt, int steps) {
        int dimension = 0;
        const metrics::VectorField f = any_field(field, scene, &dimension);
        const metrics::Trajectory d = as_trajectory(demo, "demo", dimension);
        if (start_index < 0 || static_cast<std::size_t>(start_index) >= d.size()) {
          fail("start_index: must be 0 to " + std::to_string(d.size()) + " - 1 (got " +
               std::to_string(start_index) + ")");
        }
        check_steps(dt, steps);
        py::gil_scoped_release release;
        return metrics::dtwd_from_demo(f, d, static_cast<std::size_t>(start_index), dt, steps).value;
      },
      py::arg("field"), py::arg("scene"), py::arg("demo"), py::arg("start_index"), py::arg("dt"),
      py::arg("steps"));
  m.def(
      "metric_dtwd_split",
      [](const py::handle& field, const py::handle& scene, const py::handle& demos, int start_index,
         double dt, int steps) {
        int dimension = 0;
        const metrics::VectorField f = any_field(field, scene, &dimension);
        std::vector<metrics::Trajectory> split;
        for (const py::handle d : demos.cast<py::sequence>()) {
          split.push_back(as_trajectory(d, "demos[" + std::to_string(split.size()) + "]", dimension));
          if (start_index < 0 || static_cast<std::size_t>(start_index) >= split.back().size()) {
            fail("start_index: must be below every demo's length (got " + std::to_string(start_index) + ")");
          }
        }
        if (split.empty()) fail("demos: expected at least one demonstration");
        check_steps(dt, steps);
        std::vector<double> values;
        {
          py::gil_scoped_release release;
          for (const metrics::Dtwd& r : metrics::dtwd_split(f, split, static_cast<std::size_t>(start_index), dt, steps)) {
            values.push_back(r.value);
          }
        }
        return values;
      },
      py::arg("field"), py::arg("scene"), py::arg("demos"), py::arg("start_index"), py::arg("dt"),
      py::arg("steps"));
  m.def(
      "metric_direction_bound",
      [](const py::handle& train_x, const py::handle& train_v, const py::handle& test_x,
         const py::handle& test_v, const std::vector<int>& neighbours) {
        const Points px = as_array(train_x, "train_positions", 2, -1, "an (N, D) array");
        const int dim = static_cast<int>(px.shape(1));
        const metrics::Trajectory tx = as_trajectory(train_x, "train_positions", dim);
        const metrics::Trajectory tv = as_trajectory(train_v, "train_velocities", dim);
        const metrics::Trajectory sx = as_trajectory(test_x, "test_positions", dim);
        const metrics::Trajectory sv = as_trajectory(test_v, "test_velocities", dim);
        if (tx.size() != tv.size()) fail("train_velocities: expected as many rows as train_positions");
        if (sx.size() != sv.size()) fail("test_velocities: expected as many rows as test_positions");
        metrics::DirectionBound b;
        {
          py::gil_scoped_release release;
          b = metrics::nearest_direction_bound(tx, tv, sx, sv, neighbours);
        }
        return py::make_tuple(b.edot, b.neighbours);  // Python objects: with the GIL held
      },
      py::arg("train_positions"), py::arg("train_velocities"), py::arg("test_positions"),
      py::arg("test_velocities"), py::arg("neighbours"));
  m.def(
      "metric_dtw",
      [](const py::handle& a, const py::handle& b) {
        const Points pa = as_array(a, "a", 2, -1, "an (N, D) array");
        const int dim = static_cast<int>(pa.shape(1));
        const metrics::Trajectory ta = as_trajectory(a, "a", dim);
        const metrics::Trajectory tb = as_trajectory(b, "b", dim);
        py::gil_scoped_release release;
        return metrics::dtw_distance(ta, tb);
      },
      py::arg("a"), py::arg("b"));
}
