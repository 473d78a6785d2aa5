// model.cpp — learned models in `roam._roam`: learning (from arrays, LASA .mat and CSV files),
// model files, evaluation with a scene's obstacles, rollouts, export and the plot helpers.
//
// Arrays go to the learner through the CSV demonstration reader (roam_demonstrations): written
// as CSV text with %.17g (which reads back to the same doubles) and read by the same code as
// `roam learn --csv`, so velocities, subsampling and the data hash are that loader's, and the
// same demonstrations and seed give the same model file, byte for byte.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "roam_codegen/export.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_learning/learner.hpp"
#include "roam_plot/plot.hpp"
#include "roam_schema/csv_io.hpp"

namespace roam_python {

namespace {

namespace metrics = roam_host::metrics;

constexpr const char* kInMemory = "model";  // an exported header's source when never saved

// `clusters="auto"` or a fixed K, the values `roam learn --clusters` takes.
int clusters_option(const py::handle& clusters) {
  if (py::isinstance<py::str>(clusters) && clusters.cast<std::string>() == "auto") return 0;
  if (py::isinstance<py::int_>(clusters) && !py::isinstance<py::bool_>(clusters)) {
    const long long k = clusters.cast<long long>();
    if (k >= 1 && k <= 64) return static_cast<int>(k);
  }
  fail("clusters: expected \"auto\" or a number of clusters 1..64 (got " +
       std::string(py::repr(clusters)) + ")");
}

void check_subsample(int subsample) {
  if (subsample < 1) fail("subsample: must be >= 1 (got " + std::to_string(subsample) + ")");
}

ModelObject learn(const roam_host::DemonstrationSet& set, const py::handle& clusters,
                  std::uint64_t seed, const std::vector<int>& demos, int subsample) {
  roam_host::LearnOptions options;
  options.clusters = clusters_option(clusters);
  options.seed = seed;
  ModelObject model;
  {
    py::gil_scoped_release release;
    model.data = roam_host::learn_model(set, options);
  }
  // What `roam learn` records besides the learner's own fields.
  model.data.training.demos = demos;
  model.data.training.subsample = subsample;
  return model;
}

// A list of arrays (not one array, whose rows a sequence would iterate).
std::vector<py::handle> as_list(const py::handle& value, const std::string& what,
                                const std::string& expected) {
  if (py::isinstance<py::array>(value) || !py::isinstance<py::sequence>(value) ||
      py::isinstance<py::str>(value)) {
    fail(what + ": expected a list of " + expected + " (one per demonstration), got " +
         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  std::vector<py::handle> items;
  for (const py::handle item : value.cast<py::sequence>()) items.push_back(item);
  return items;
}

ModelObject learn_arrays(const py::handle& demos, const py::handle& velocities,
                         const py::handle& times, double dt, int subsample,
                         const py::handle& clusters, std::uint64_t seed, const std::string& source) {
  check_subsample(subsample);
  const std::vector<py::handle> items = as_list(demos, "demos", "(T, D) position arrays");
  if (items.empty()) fail("demos: expected at least one demonstration, got an empty list");
  const Points first = as_array(items[0], "demos[0]", 2, -1, "a (T, D) array of positions");
  const int dim = static_cast<int>(first.shape(1));
  if (dim != 2 && dim != 3) {
    fail("demos[0]: expected 2 or 3 columns (x, y[, z]), got " + std::to_string(dim));
  }
  std::vector<Points> x, v, t;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string name = "demos[" + std::to_string(i) + "]";
    x.push_back(as_points(items[i], name, dim));
    require_finite(x.back(), name);
    if (x.back().shape(0) < 2) {
      fail(name + ": has " + std::to_string(x.back().shape(0)) + " sample(s), needs at least 2");
    }
  }
  const auto same_count = [&](const std::vector<py::handle>& list, const std::string& what) {
    if (list.size() != items.size()) {
      fail(what + ": expected one array per demonstration (" + std::to_string(items.size()) +
           "), got " + std::to_string(list.size()));
    }
  };
  if (!velocities.is_none()) {
    const std::vector<py::handle> list = as_list(velocities, "velocities", "(T, D) velocity arrays");
    same_count(list, "velocities");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string name = "velocities[" + std::to_string(i) + "]";
      v.push_back(as_points(list[i], name, dim));
      require_finite(v.back(), name);
      if (v.back().shape(0) != x[i].shape(0)) {
        fail(name + ": expected " + std::to_string(x[i].shape(0)) + " rows (as demos[" +
             std::to_string(i) + "]), got " + std::to_string(v.back().shape(0)));
      }
    }
  }
  if (!times.is_none()) {
    const std::vector<py::handle> list = as_list(times, "t", "(T,) time arrays");
    same_count(list, "t");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string name = "t[" + std::to_string(i) + "]";
      t.push_back(as_array(list[i], name, 1, static_cast<int>(x[i].shape(0)),
                           "a (" + std::to_string(x[i].shape(0)) + ",) array of times"));
      require_finite(t.back(), name);
      const double* ti = t.back().data();
      for (py::ssize_t k = 1; k < t.back().shape(0); ++k) {
        if (!(ti[k] > ti[k - 1])) {
          fail(name + "[" + std::to_string(k) + "]: times must increase (" + std::to_string(ti[k]) +
               " after " + std::to_string(ti[k - 1]) + ")");
        }
      }
    }
  } else if (!(dt > 0.0 && std::isfinite(dt))) {
    fail("dt: must be a finite number > 0 (got " + std::to_string(dt) + ")");
  }

  // The CSV demonstration format, read back by the same reader as `roam learn --csv`.
  std::vector<std::string> header = {"demo", "t", "x", "y"};
  if (dim == 3) header.push_back("z");
  if (!v.empty()) {
    header.insert(header.end(), {"vx", "vy"});
    if (dim == 3) header.push_back("vz");
  }
  std::string text = roam_host::csv_header_line(header);
  std::vector<double> row(header.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (py::ssize_t k = 0; k < x[i].shape(0); ++k) {
      row[0] = static_cast<double>(i + 1);
      row[1] = t.empty() ? static_cast<double>(k) * dt : t[i].data()[k];
      for (int d = 0; d < dim; ++d) {
        row[2 + static_cast<std::size_t>(d)] = x[i].data()[k * dim + d];
        if (!v.empty()) row[2 + static_cast<std::size_t>(dim + d)] = v[i].data()[k * dim + d];
      }
      roam_host::append_csv_row(text, row.data(), static_cast<int>(row.size()));
    }
  }
  std::istringstream in(text);
  const roam_host::DemonstrationSet set = roam_host::parse_demonstration_csv(in, source, subsample);
  return learn(set, clusters, seed, {}, subsample);
}

const SceneObject* checked_scene(const ModelObject& model, const SceneObject* scene) {
  if (scene != nullptr) roam_host::check_scene_for_model(scene->scene, model.data.dimension, scene->source);
  return scene;
}

template <int D>
const roam_host::Scene<D>* obstacles_of(const SceneObject* scene) {
  return scene != nullptr ? &std::get<roam_host::Scene<D>>(scene->scene) : nullptr;
}

void require_2d(const ModelObject& model, const char* what) {
  if (model.data.dimension != 2) {
    fail(std::string(what) + ": the model is " + std::to_string(model.data.dimension) + "D; plots are 2D only");
  }
}

py::dict training_dict(const roam_host::TrainingInfo& t, int dimension) {
  py::dict d;
  d["source"] = t.source;
  d["data_hash"] = t.data_hash;
  d["demos"] = t.demos;
  d["subsample"] = t.subsample;
  d["clusters"] = t.clusters_option;
  d["seed"] = t.seed;
  d["samples"] = t.samples;
  d["clipped_fraction"] = t.clipped_fraction;
  d["training_time_s"] = t.training_time_s;
  d["sequence_gap"] = t.sequence_gap;  // the progress split the learner kept (not in model files)
  // Each demonstration's shift onto the mean end point (learn_mat of a ds-opt file); [] when
  // they ended at one point.
  py::list shifts;
  for (std::size_t i = 0; dimension > 0 && i + std::size_t(dimension) <= t.end_shift.size(); i += std::size_t(dimension)) {
    shifts.append(std::vector<double>(t.end_shift.begin() + std::ptrdiff_t(i),
                                      t.end_shift.begin() + std::ptrdiff_t(i) + dimension));
  }
  d["end_shift"] = shifts;
  return d;
}

const char* kModelDoc = R"(A learned model (the compiled part of roam.Model): the tables of the core's
evaluator and how it was trained, as model files hold them.)";

}  // namespace

roam_host::metrics::VectorField model_vector_field(const ModelObject& model, const SceneObject* scene) {
  checked_scene(model, scene);
  return with_dimension(model.data.dimension, [&](auto dc) -> metrics::VectorField {
    constexpr int D = decltype(dc)::value;
    const roam_host::ModelField<D> field(model.data, obstacles_of<D>(scene));
    return [field](const double* x, double* v) {
      const roam::Result<double, D> r =
          field(roam::Vector<double, D>(Eigen::Map<const roam::Vector<double, D>>(x)));
      for (int i = 0; i < D; ++i) v[i] = r.velocity[i];
    };
  });
}

void bind_model(py::module_& m) {
  py::class_<ModelObject>(m, "ModelData", kModelDoc)
      .def_static(
          "load",
          [](const std::string& path) { return ModelObject{roam_host::read_model_file(path), path}; },
          py::arg("path"), "Reads and checks a model file.")
      .def(
          "save",
          [](ModelObject& model, const std::string& path) {
            roam_host::write_model_file(model.data, path);
            model.path = path;
          },
          py::arg("path"), "Writes the model file (atomically), as roam learn does.")
      .def_readonly("path", &ModelObject::path)
      .def_property_readonly("dimension", [](const ModelObject& o) { return o.data.dimension; })
      .def_property_readonly("cluster_count", [](const ModelObject& o) { return o.data.cluster_count; })
      .def_property_readonly("support_vector_count",
                             [](const ModelObject& o) { return o.data.support_vector_count(); })
      .def_property_readonly("attractor", [](const ModelObject& o) { return o.data.physical_attractor(); })
      .def_property_readonly("parents", [](const ModelObject& o) { return o.data.parent; })
      .def_property_readonly("training", [](const ModelObject& o) { return training_dict(o.data.training, o.data.dimension); })
      .def(
          "evaluate",
          [](const ModelObject& o, const py::handle& points, const SceneObject* scene, int threads) {
            checked_scene(o, scene);
            return with_dimension(o.data.dimension, [&](auto dc) {
              constexpr int D = decltype(dc)::value;
              const Points p = as_points(points, "points", D);
              return evaluate_batch<D>(roam_host::ModelField<D>(o.data, obstacles_of<D>(scene)), p, threads);
            });
          },
          py::arg("points"), py::arg("scene") = py::none(), py::arg("threads") = 1,
          "Velocities (N, D) and status bits (N,) at points (N, D).")
      .def(
          "rollout",
          [](const ModelObject& o, const py::handle& start, double dt, int steps, const SceneObject* scene) {
            const std::vector<double> x0 = as_start(start, o.data.dimension);
            return rollout_arrays(model_vector_field(o, scene), x0, dt, steps);
          },
          py::arg("start"), py::arg("dt") = 0.01, py::arg("steps") = 3000, py::arg("scene") = py::none())
      .def(
          "export_header",
          [](const ModelObject& o, const std::string& scalar, const std::string& name) {
            return roam_codegen::model_header(o.data, roam_codegen::parse_scalar(scalar), name,
                                              o.path.empty() ? kInMemory : o.path);
          },
          py::arg("scalar"), py::arg("name"))
      .def(
          "table_bytes",
          [](const ModelObject& o, const std::string& scalar) {
            return roam_codegen::table_bytes(o.data, roam_codegen::parse_scalar(scalar));
          },
          py::arg("scalar"))
      .def(
          "region_outline",
          [](const ModelObject& o, int k) {
            require_2d(o, "region_outline");
            if (k < 0 || k >= o.data.cluster_count) {
              fail("k: must be 0 to " + std::to_string(o.data.cluster_count - 1) + " (got " + std::to_string(k) + ")");
            }
            const roam_host::Polyline outline = roam_host::region_outline(o.data, k);
            py::array_t<double> a({static_cast<py::ssize_t>(outline.size()), py::ssize_t(2)});
            double* p = a.mutable_data();
            for (std::size_t i = 0; i < outline.size(); ++i) {
              p[2 * i] = outline[i][0];
              p[2 * i + 1] = outline[i][1];
            }
            return a;
          },
          py::arg("k"), "The border of cluster k's region, a closed polygon (M, 2).")
      .def(
          "default_plot_range",
          [](const ModelObject& o, const SceneObject* scene) {
            require_2d(o, "default_plot_range");
            checked_scene(o, scene);
            roam_host::ModelPlot plot;
            plot.model = &o.data;
            plot.scene = obstacles_of<2>(scene);
            const roam_host::PlotRange r = roam_host::default_plot_range(plot);
            return py::make_tuple(r.xmin, r.xmax, r.ymin, r.ymax);
          },
          py::arg("scene") = py::none())
      .def(
          "plot_png",
          [](const ModelObject& o, const std::string& path, const SceneObject* scene,
             const py::handle& demos, bool rollouts, int width, int height) {
            require_2d(o, "plot_png");
            checked_scene(o, scene);
            roam_host::ModelPlot plot;
            plot.model = &o.data;
            plot.scene = obstacles_of<2>(scene);
            plot.rollouts = rollouts;
            if (!demos.is_none()) {
              const std::vector<py::handle> list = as_list(demos, "demos", "(T, 2) position arrays");
              for (std::size_t i = 0; i < list.size(); ++i) {
                const Points p = as_points(list[i], "demos[" + std::to_string(i) + "]", 2);
                roam_host::PlotDemonstration d;
                d.trained = true;
                for (py::ssize_t k = 0; k < p.shape(0); ++k) {
                  d.path.emplace_back(p.data()[2 * k], p.data()[2 * k + 1]);
                }
                plot.demonstrations.push_back(std::move(d));
              }
            }
            roam_host::PlotOptions options;
            options.width = width;
            options.height = height;
            py::gil_scoped_release release;
            roam_host::plot_model_png(plot, options, path);
          },
          py::arg("path"), py::arg("scene") = py::none(), py::arg("demos") = py::none(),
          py::arg("rollouts") = true, py::arg("width") = 900, py::arg("height") = 700,
          "The picture `roam plot --model` draws (cairo), as a PNG file.");

  m.def("learn_arrays", &learn_arrays, py::arg("demos"), py::arg("velocities"), py::arg("t"),
        py::arg("dt"), py::arg("subsample"), py::arg("clusters"), py::arg("seed"), py::arg("source"));
  m.def(
      "learn_mat",
      [](const std::string& path, const std::vector<int>& demos, int subsample,
         const py::handle& clusters, std::uint64_t seed) {
        check_subsample(subsample);
        return learn(roam_host::load_mat(path, demos, subsample), clusters, seed, demos, subsample);
      },
      py::arg("path"), py::arg("demos"), py::arg("subsample"), py::arg("clusters"), py::arg("seed"));
  m.def(
      "learn_csv",
      [](const std::string& path, int subsample, const py::handle& clusters, std::uint64_t seed) {
        check_subsample(subsample);
        return learn(roam_host::load_demonstration_csv(path, subsample), clusters, seed, {}, subsample);
      },
      py::arg("path"), py::arg("subsample"), py::arg("clusters"), py::arg("seed"));
}

}  // namespace roam_python
