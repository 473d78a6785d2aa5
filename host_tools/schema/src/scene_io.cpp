#include "roam_schema/scene_io.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <type_traits>

#include "json_input.hpp"
#include "roam_schema/atomic_file.hpp"
#include "roam_schema/errors.hpp"

namespace roam_host {

namespace {

template <int D>
roam::Vector<double, D> read_vector(const JsonNode& node) {
  roam::Vector<double, D> v;
  read_numbers(node, v.data(), D, "one per dimension");
  return v;
}

template <int D>
roam::Vector<double, D> read_positive_vector(const JsonNode& node) {
  const roam::Vector<double, D> v = read_vector<D>(node);
  for (int i = 0; i < D; ++i) {
    if (!(v[i] > 0.0)) {
      node.element(static_cast<std::size_t>(i))
          .fail("must be > 0 (got " + format_number(v[i]) + ")");
    }
  }
  return v;
}

roam::Matrix<double, 2> read_orientation(const JsonNode& node, std::integral_constant<int, 2>) {
  if (!node.json().is_number()) {
    node.fail(std::string("must be an angle in rad in 2D (got ") + node.json().type_name() + ")");
  }
  return roam::rotation_2d(node.number());
}

roam::Matrix<double, 3> read_orientation(const JsonNode& node, std::integral_constant<int, 3>) {
  if (!node.json().is_object()) {
    node.fail(std::string("must be a unit quaternion {\"w\", \"x\", \"y\", \"z\"} in 3D (got ") +
              node.json().type_name() + ")");
  }
  const UnitQuaternion q = read_unit_quaternion(node);
  return roam::rotation_from_quaternion(q.w, q.x, q.y, q.z);
}

template <int D>
roam::Obstacle<double, D> read_obstacle(const JsonNode& node) {
  node.expect_object_with_keys({"shape", "center", "semi_axes", "orientation", "margin", "boundary",
                                "reference_point", "velocity"});
  roam::Obstacle<double, D> obs;

  const JsonNode shape = node.member("shape");
  const std::string shape_name = shape.string();
  if (shape_name == "ellipse") {
    obs.shape = roam::Shape::ellipse;
  } else if (shape_name == "box") {
    obs.shape = roam::Shape::box;
  } else {
    shape.fail("unknown shape \"" + shape_name + "\" (known: ellipse, box)");
  }
  obs.center = read_vector<D>(node.member("center"));
  obs.semi_axes = read_positive_vector<D>(node.member("semi_axes"));
  if (auto orientation = node.optional_member("orientation")) {
    obs.rotation = read_orientation(*orientation, std::integral_constant<int, D>{});
  }
  if (auto boundary = node.optional_member("boundary")) obs.boundary = boundary->boolean();
  if (auto margin = node.optional_member("margin")) {
    obs.margin = margin->number();
    if (!(obs.margin >= 0.0)) margin->fail("must be >= 0 (got " + format_number(obs.margin) + ")");
    // A boundary's margin shrinks the hull; at or beyond the smallest semi-axis nothing is left.
    const double smallest = obs.semi_axes.minCoeff();
    if (obs.boundary && !(obs.margin < smallest)) {
      margin->fail("must be smaller than every semi-axis of a boundary (got " +
                   format_number(obs.margin) + ", smallest semi-axis " + format_number(smallest) +
                   ")");
    }
  }
  if (auto reference = node.optional_member("reference_point")) {
    obs.reference_point = read_vector<D>(*reference);
    // The avoiders need the obstacle star-shaped around its reference point, which holds for
    // any point strictly inside these convex shapes.
    roam::Obstacle<double, D> core_shape = obs;
    core_shape.boundary = false;
    core_shape.margin = 0.0;
    const double gamma = roam::gamma_at(
        core_shape, roam::Vector<double, D>(obs.center + obs.rotation * obs.reference_point));
    if (!(gamma < 1.0)) {
      reference->fail("must lie inside the obstacle (its shape without margin)");
    }
  }
  if (auto velocity = node.optional_member("velocity")) obs.velocity = read_vector<D>(*velocity);
  return obs;
}

template <int D>
Scene<D> read_scene(const JsonNode& root) {
  Scene<D> scene;

  const JsonNode dynamics = root.member("dynamics");
  dynamics.expect_object_with_keys({"type", "attractor", "gain", "max_speed"});
  const JsonNode type = dynamics.member("type");
  if (type.string() != "linear") {
    type.fail("unknown dynamics type \"" + type.string() + "\" (known: linear)");
  }
  scene.dynamics.attractor = read_vector<D>(dynamics.member("attractor"));
  if (auto gain = dynamics.optional_member("gain")) scene.dynamics.gain = read_positive(*gain);
  if (auto max_speed = dynamics.optional_member("max_speed")) {
    scene.dynamics.max_speed = read_positive(*max_speed);
  }

  if (auto obstacles = root.optional_member("obstacles")) {
    const std::size_t count = obstacles->array_size();
    if (count > static_cast<std::size_t>(kSceneCapacity)) {
      obstacles->fail("too many obstacles: " + std::to_string(count) + " (at most " +
                      std::to_string(kSceneCapacity) + ")");
    }
    for (std::size_t i = 0; i < count; ++i) {
      scene.obstacles.push_back(read_obstacle<D>(obstacles->element(i)));
    }
  }

  if (auto avoidance = root.optional_member("avoidance")) {
    avoidance->expect_object_with_keys(
        {"method", "convergence_radius", "smoothness", "sticky_surface"});
    if (auto method = avoidance->optional_member("method")) {
      const std::string name = method->string();
      const std::optional<roam::Method> m = method_from_name(name);
      if (!m) method->fail("unknown method \"" + name + "\" (known: rotation, modulation, none)");
      scene.method = *m;
    }
    if (auto radius = avoidance->optional_member("convergence_radius")) {
      const double r = radius->number();
      if (!(r > 0.0 && r <= roam::math::pi<double>())) {
        radius->fail("must be in (0, pi] (got " + format_number(r) + ")");
      }
      scene.roam.convergence_radius = r;
    }
    if (auto smoothness = avoidance->optional_member("smoothness")) {
      scene.roam.smoothness = read_positive(*smoothness);
    }
    if (auto sticky = avoidance->optional_member("sticky_surface")) {
      scene.roam.sticky_surface = sticky->boolean();
    }
  }
  return scene;
}

// ---- writing ---------------------------------------------------------------------------------

using ordered_json = nlohmann::ordered_json;

template <int D>
ordered_json vector_json(const roam::Vector<double, D>& v) {
  ordered_json a = ordered_json::array();
  for (int i = 0; i < D; ++i) a.push_back(v[i]);
  return a;
}

ordered_json orientation_json(const roam::Matrix<double, 2>& r) {
  return std::atan2(r(1, 0), r(0, 0));
}

ordered_json orientation_json(const roam::Matrix<double, 3>& r) {
  const Eigen::Quaterniond q(r);
  return ordered_json{{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
}

template <int D>
ordered_json scene_json(const Scene<D>& scene) {
  ordered_json dynamics{{"type", "linear"},
                        {"attractor", vector_json<D>(scene.dynamics.attractor)},
                        {"gain", scene.dynamics.gain}};
  if (scene.dynamics.max_speed > 0.0) dynamics["max_speed"] = scene.dynamics.max_speed;

  ordered_json obstacles = ordered_json::array();
  for (const roam::Obstacle<double, D>& obs : scene.obstacles) {
    obstacles.push_back(ordered_json{{"shape", obs.shape == roam::Shape::box ? "box" : "ellipse"},
                                     {"center", vector_json<D>(obs.center)},
                                     {"semi_axes", vector_json<D>(obs.semi_axes)},
                                     {"orientation", orientation_json(obs.rotation)},
                                     {"margin", obs.margin},
                                     {"boundary", obs.boundary},
                                     {"reference_point", vector_json<D>(obs.reference_point)},
                                     {"velocity", vector_json<D>(obs.velocity)}});
  }
  return ordered_json{{"dimension", D},
                      {"dynamics", dynamics},
                      {"obstacles", obstacles},
                      {"avoidance",
                       {{"method", method_name(scene.method)},
                        {"convergence_radius", scene.roam.convergence_radius},
                        {"smoothness", scene.roam.smoothness},
                        {"sticky_surface", scene.roam.sticky_surface}}}};
}

}  // namespace

AnyScene parse_scene(std::string_view text, const std::string& source) {
  const nlohmann::json document = parse_json_document(text, source);
  const JsonNode root(document, "", source);
  root.expect_object_with_keys({"dimension", "dynamics", "obstacles", "avoidance"});
  const JsonNode dimension = root.member("dimension");
  const long long d = dimension.integer();
  if (d == 2) return read_scene<2>(root);
  if (d == 3) return read_scene<3>(root);
  dimension.fail("must be 2 or 3 (got " + std::to_string(d) + ")");
}

AnyScene load_scene(const std::filesystem::path& file) {
  return parse_scene(read_text_file(file), file.string());
}

std::string format_scene(const AnyScene& scene) {
  return std::visit([](const auto& s) { return scene_json(s).dump(2) + "\n"; }, scene);
}

void save_scene(const AnyScene& scene, const std::filesystem::path& file) {
  write_text_file_atomically(file, format_scene(scene));
}

int dimension_of(const AnyScene& scene) { return scene.index() == 0 ? 2 : 3; }

void set_method(AnyScene& scene, roam::Method method) {
  std::visit([method](auto& s) { s.method = method; }, scene);
}

std::optional<roam::Method> method_from_name(std::string_view name) {
  if (name == "rotation") return roam::Method::rotation;
  if (name == "modulation") return roam::Method::modulation;
  if (name == "none") return roam::Method::none;
  return std::nullopt;
}

const char* method_name(roam::Method method) {
  switch (method) {
    case roam::Method::rotation:
      return "rotation";
    case roam::Method::modulation:
      return "modulation";
    case roam::Method::none:
      return "none";
  }
  return "rotation";
}

}  // namespace roam_host
