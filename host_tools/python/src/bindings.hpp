// bindings.hpp — what the two translation units of the Python module `roam._roam` share: the
// objects it wraps (a scene, a model), numpy argument checks with messages that name the
// argument, and the evaluation loop that runs over a batch of points without the GIL.
//
// Nothing here computes roam's answers: scenes, models, learning, metrics and export are the
// host libraries' (roam_schema, roam_demonstrations, roam_learning, roam_plot, roam_codegen)
// and the core's. Every user error is a roam_host::InputError, which the module raises as
// ValueError with the same message.
#ifndef ROAM_PYTHON_BINDINGS_HPP_INCLUDED
#define ROAM_PYTHON_BINDINGS_HPP_INCLUDED

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "roam_learning/metrics.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"
#include "roam_schema/model_field.hpp"
#include "roam_schema/scene_io.hpp"

namespace roam_python {

namespace py = pybind11;

using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A scene as read from a file or a document; `source` names it in messages.
struct SceneObject {
  roam_host::AnyScene scene;
  std::string source;
};

/// A learned model; `path` is the file it was read from or last saved to (empty: none), the
/// name its exported header gives as its source.
struct ModelObject {
  roam_host::ModelData data;
  std::string path;
};

[[noreturn]] inline void fail(const std::string& what) { throw roam_host::InputError(what); }

/// `value` as a C-contiguous float64 array of `ndim` dimensions (the last one `columns` wide
/// unless it is -1). Numbers of any real dtype (floats, integers) are accepted and converted;
/// anything else is a ValueError naming `what` and the dtype or shape it got.
inline Points as_array(const py::handle& value, const std::string& what, int ndim, int columns,
                       const std::string& expected) {
  py::array a;
  try {
    a = py::array::ensure(value);
  } catch (const py::error_already_set&) {
    a = py::array();
  }
  if (!a) fail(what + ": expected " + expected + " of numbers, got " +
               std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    fail(what + ": expected " + expected + " of numbers (float64), got dtype " +
         std::string(py::str(a.dtype())));
  }
  std::string shape = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    shape += (i ? ", " : "") + std::to_string(a.shape(i));
  }
  shape += a.ndim() == 1 ? ",)" : ")";
  if (a.ndim() != ndim || (columns >= 0 && a.shape(ndim - 1) != columns)) {
    fail(what + ": expected " + expected + ", got shape " + shape);
  }
  return Points::ensure(a);
}

/// (N, D) points.
inline Points as_points(const py::handle& value, const std::string& what, int dimension) {
  return as_array(value, what, 2, dimension, "an (N, " + std::to_string(dimension) + ") array");
}

/// Throws unless every number of `a` is finite: "what[i, j]: must be a finite number (got nan)".
inline void require_finite(const Points& a, const std::string& what) {
  const double* p = a.data();
  const auto n = static_cast<std::size_t>(a.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p[i])) {
      std::string where;
      if (a.ndim() == 2) {
        const auto columns = static_cast<std::size_t>(a.shape(1));
        where = "[" + std::to_string(i / columns) + ", " + std::to_string(i % columns) + "]";
      } else {
        where = "[" + std::to_string(i) + "]";
      }
      fail(what + where + ": must be a finite number (got " + std::to_string(p[i]) + ")");
    }
  }
}

/// A start point (D,), finite.
inline std::vector<double> as_start(const py::handle& start, int dimension) {
  const Points a = as_array(start, "start", 1, dimension,
                            "a (" + std::to_string(dimension) + ",) array");
  require_finite(a, "start");
  return std::vector<double>(a.data(), a.data() + a.size());
}

/// 0: every core; negative: an error.
inline unsigned thread_count(int threads) {
  if (threads < 0) fail("threads: must be >= 0 (0: one per core; got " + std::to_string(threads) + ")");
  if (threads == 0) return std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(threads);
}

/// Velocities (N, D) and status bits (N,) of `field` (x ↦ roam::Result<double, D>) at every
/// row of `points`: the loop runs in C++ with the GIL released, in `threads` threads (each a
/// contiguous block of rows; the results do not depend on the number of threads).
template <int D, typename Field>
std::pair<py::array_t<double>, py::array_t<std::uint32_t>> evaluate_batch(const Field& field,
                                                                         const Points& points,
                                                                         int threads) {
  const auto n = static_cast<std::size_t>(points.shape(0));
  py::array_t<double> velocity({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(D)});
  py::array_t<std::uint32_t> status(static_cast<py::ssize_t>(n));
  const double* x = points.data();
  double* v = velocity.mutable_data();
  std::uint32_t* s = status.mutable_data();
  const unsigned wanted = thread_count(threads);
  {
    py::gil_scoped_release release;
    const auto run = [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const roam::Result<double, D> r =
            field(roam::Vector<double, D>(Eigen::Map<const roam::Vector<double, D>>(x + i * D)));
        for (int d = 0; d < D; ++d) v[i * D + static_cast<std::size_t>(d)] = r.velocity[d];
        s[i] = r.status;
      }
    };
    constexpr std::size_t kMinRowsPerThread = 256;  // below this a thread costs more than it saves
    const std::size_t parts =
        std::max<std::size_t>(1, std::min<std::size_t>(wanted, n / kMinRowsPerThread));
    if (parts == 1) {
      run(0, n);
    } else {
      std::vector<std::thread> workers;
      const std::size_t block = (n + parts - 1) / parts;
      for (std::size_t p = 1; p < parts; ++p) {
        workers.emplace_back(run, std::min(n, p * block), std::min(n, (p + 1) * block));
      }
      run(0, std::min(n, block));
      for (std::thread& w : workers) w.join();
    }
  }
  return {std::move(velocity), std::move(status)};
}

/// The scene's field, with `method` ("rotation", "modulation", "none"; empty: the scene's own).
inline roam_host::AnyScene with_method(const SceneObject& scene, const std::string& method) {
  roam_host::AnyScene copy = scene.scene;
  if (!method.empty()) {
    const auto m = roam_host::method_from_name(method);
    if (!m) fail("method: expected \"rotation\", \"modulation\" or \"none\" (got \"" + method + "\")");
    roam_host::set_method(copy, *m);
  }
  return copy;
}

/// Calls `body(std::integral_constant<int, D>)` for the model's dimension (2 or 3).
template <typename Body>
decltype(auto) with_dimension(int dimension, Body&& body) {
  if (dimension == 3) return body(std::integral_constant<int, 3>{});
  return body(std::integral_constant<int, 2>{});
}

/// The learned field (with the scene's obstacles when `scene` is not null) as the metrics'
/// VectorField. `model` and `scene` must outlive it.
roam_host::metrics::VectorField model_vector_field(const ModelObject& model, const SceneObject* scene);
/// The scene's field as the metrics' VectorField.
roam_host::metrics::VectorField scene_vector_field(const SceneObject& scene);

/// Explicit Euler from `start`, every step taken (stop speed 0, as `roam rollout`): a tuple of
/// positions and velocities, steps + 1 rows each. dt and steps are checked first.
py::tuple rollout_arrays(const roam_host::metrics::VectorField& field,
                         const std::vector<double>& start, double dt, int steps);

void bind_scene(py::module_& m);
void bind_model(py::module_& m);

}  // namespace roam_python

#endif  // ROAM_PYTHON_BINDINGS_HPP_INCLUDED
