// Scene files: every example loads and equals its in-code twin (tests/support), defaults, the
// writer round trip, and one bad input per class of mistake with the JSON path it must name.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "example_scenes.hpp"
#include "host_checks.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/scene_io.hpp"

namespace fs = std::filesystem;
using roam_host::AnyScene;
using roam_host::InputError;

namespace {

const fs::path kScenes = fs::path(ROAM_SOURCE_DIR) / "examples" / "scenes";

// The message of the InputError parsing `text` throws ("" if it throws none).
std::string parse_error_of(const std::string& text) {
  return roam_test::error_of([&] { (void)roam_host::parse_scene(text, "bad.json"); });
}

template <int D, int NA, int NB>
void check_same_scene(const roam::Scene<double, D, NA>& a, const roam::Scene<double, D, NB>& b,
                      double rotation_tolerance) {
  CHECK(a.dynamics.attractor == b.dynamics.attractor);
  CHECK(a.dynamics.gain == b.dynamics.gain);
  CHECK(a.dynamics.max_speed == b.dynamics.max_speed);
  CHECK(a.method == b.method);
  CHECK(a.roam.convergence_radius == b.roam.convergence_radius);
  CHECK(a.roam.smoothness == b.roam.smoothness);
  CHECK(a.roam.sticky_surface == b.roam.sticky_surface);
  REQUIRE(a.obstacles.size() == b.obstacles.size());
  for (int i = 0; i < a.obstacles.size(); ++i) {
    CAPTURE(i);
    const auto& p = a.obstacles[i];
    const auto& q = b.obstacles[i];
    CHECK(p.shape == q.shape);
    CHECK(p.center == q.center);
    CHECK(p.semi_axes == q.semi_axes);
    CHECK((p.rotation - q.rotation).cwiseAbs().maxCoeff() <= rotation_tolerance);
    CHECK(p.margin == q.margin);
    CHECK(p.boundary == q.boundary);
    CHECK(p.reference_point == q.reference_point);
    CHECK(p.velocity == q.velocity);
  }
}

template <int D>
const roam_host::Scene<D>& as(const AnyScene& scene) {
  REQUIRE(std::holds_alternative<roam_host::Scene<D>>(scene));
  return std::get<roam_host::Scene<D>>(scene);
}

}  // namespace

TEST_CASE("every example scene loads") {
  int count = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".json") continue;
    CAPTURE(entry.path().string());
    CHECK_NOTHROW((void)roam_host::load_scene(entry.path()));
    ++count;
  }
  CHECK(count >= 7);
}

TEST_CASE("example scenes equal their in-code twins") {
  const auto load = [](const char* name) { return roam_host::load_scene(kScenes / name); };
  check_same_scene(as<2>(load("ellipse_2d.json")), roam_test::ellipse_2d<double>(), 0.0);
  check_same_scene(as<2>(load("ellipse_box_2d.json")), roam_test::ellipse_box_2d<double>(), 0.0);
  check_same_scene(as<2>(load("boundary_2d.json")), roam_test::boundary_2d<double>(), 0.0);
  check_same_scene(as<2>(load("wide_radius_2d.json")), roam_test::wide_radius_2d<double>(), 0.0);
  check_same_scene(as<3>(load("ellipsoid_3d.json")), roam_test::ellipsoid_3d<double>(), 0.0);
  check_same_scene(as<3>(load("mixed_3d.json")), roam_test::mixed_3d<double>(), 0.0);
  check_same_scene(as<3>(load("hull_3d.json")), roam_test::hull_3d<double>(), 0.0);
}

TEST_CASE("optional keys take their documented defaults") {
  const AnyScene scene = roam_host::parse_scene(
      R"({"dimension": 2, "dynamics": {"type": "linear", "attractor": [1, 2]},
          "obstacles": [{"shape": "box", "center": [0, 0], "semi_axes": [1, 1]}]})",
      "minimal.json");
  const roam_host::Scene2d& s = as<2>(scene);
  CHECK(s.dynamics.gain == 1.0);
  CHECK(s.dynamics.max_speed == 0.0);  // no limit
  CHECK(s.method == roam::Method::rotation);
  CHECK(s.roam.convergence_radius == doctest::Approx(3.14159265358979323846 / 2));
  CHECK(s.roam.smoothness == 0.3);
  CHECK(s.roam.sticky_surface);
  REQUIRE(s.obstacles.size() == 1);
  CHECK(s.obstacles[0].rotation == roam::Matrix<double, 2>::Identity());
  CHECK(s.obstacles[0].margin == 0.0);
  CHECK_FALSE(s.obstacles[0].boundary);
  CHECK(s.obstacles[0].reference_point.isZero());
  CHECK(s.obstacles[0].velocity.isZero());

  const AnyScene empty = roam_host::parse_scene(
      R"({"dimension": 3, "dynamics": {"type": "linear", "attractor": [0, 0, 0]}, "obstacles": []})",
      "empty.json");
  CHECK(as<3>(empty).obstacles.empty());
}

TEST_CASE("written scenes load back to the same scene") {
  for (const fs::directory_entry& entry : fs::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".json") continue;
    CAPTURE(entry.path().string());
    const AnyScene original = roam_host::load_scene(entry.path());
    const AnyScene again = roam_host::parse_scene(roam_host::format_scene(original), "written");
    REQUIRE(original.index() == again.index());
    if (original.index() == 0) {
      check_same_scene(std::get<0>(original), std::get<0>(again), 1e-15);
    } else {
      check_same_scene(std::get<1>(original), std::get<1>(again), 1e-15);
    }
  }
}

TEST_CASE("at most kSceneCapacity obstacles") {
  const auto scene_with = [](int n) {
    std::string obstacles;
    for (int i = 0; i < n; ++i) {
      obstacles += std::string(i ? "," : "") + R"({"shape": "ellipse", "center": [)" +
                   std::to_string(3 * i) + R"(, 0], "semi_axes": [1, 1]})";
    }
    return R"({"dimension": 2, "dynamics": {"type": "linear", "attractor": [-5, 0]},
               "obstacles": [)" +
           obstacles + "]}";
  };
  CHECK(as<2>(roam_host::parse_scene(scene_with(roam_host::kSceneCapacity), "full.json"))
            .obstacles.size() == roam_host::kSceneCapacity);
  CHECK(parse_error_of(scene_with(roam_host::kSceneCapacity + 1)) ==
        "bad.json: obstacles: too many obstacles: 33 (at most 32)");
}

TEST_CASE("a missing file is an error naming it") {
  try {
    (void)roam_host::load_scene("/nonexistent/scene.json");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("/nonexistent/scene.json: cannot open") == 0);
  }
}

// One bad input per class of mistake. Each text differs from a valid scene in one place;
// the message must start with the file and the JSON path, and say what is wrong.
struct BadScene {
  const char* what;
  std::string text;
  std::string expected;  // the message starts with it
};

namespace {

// A valid 2D scene with `obstacle` as its only obstacle and `extra` appended to the top level.
std::string scene_2d(const std::string& obstacle, const std::string& extra = "") {
  return R"({"dimension": 2, "dynamics": {"type": "linear", "attractor": [4, 1]},
             "obstacles": [)" +
         obstacle + "]" + extra + "}";
}
std::string scene_3d(const std::string& obstacle) {
  return R"({"dimension": 3, "dynamics": {"type": "linear", "attractor": [4, 1, 0]},
             "obstacles": [)" +
         obstacle + "]}";
}
const std::string kEllipse = R"({"shape": "ellipse", "center": [1, 0.5], "semi_axes": [1, 2]})";

std::string ellipse_with(const std::string& keys) {
  return R"({"shape": "ellipse", "center": [1, 0.5], "semi_axes": [1, 2], )" + keys + "}";
}
std::string ellipsoid_with(const std::string& keys) {
  return R"({"shape": "ellipse", "center": [1, 0.5, 0], "semi_axes": [1, 2, 1], )" + keys + "}";
}

}  // namespace

TEST_CASE("bad scene files are rejected with the JSON path") {
  const std::vector<BadScene> cases = {
      {"unknown top-level key", scene_2d(kEllipse, R"(, "obstacle": [])"),
       "bad.json: obstacle: unknown key"},
      {"unknown obstacle key", scene_2d(ellipse_with(R"("colour": "red")")),
       "bad.json: obstacles[0].colour: unknown key"},
      {"unknown avoidance key", scene_2d(kEllipse, R"(, "avoidance": {"smoothnes": 0.3})"),
       "bad.json: avoidance.smoothnes: unknown key"},
      {"unknown dynamics key",
       R"({"dimension": 2, "dynamics": {"type": "linear", "attractor": [0, 0], "speed": 1}})",
       "bad.json: dynamics.speed: unknown key"},
      {"unknown quaternion key",
       scene_3d(ellipsoid_with(R"("orientation": {"w": 1, "x": 0, "y": 0, "z": 0, "q": 0})")),
       "bad.json: obstacles[0].orientation.q: unknown key"},
      {"dimension as a string", R"({"dimension": "2"})",
       "bad.json: dimension: must be an integer (got string)"},
      {"dimension not an integer", R"({"dimension": 2.5})",
       "bad.json: dimension: must be an integer (got 2.5)"},
      {"dimension 4", R"({"dimension": 4, "dynamics": {}})",
       "bad.json: dimension: must be 2 or 3 (got 4)"},
      {"missing dimension", R"({"dynamics": {}})", "bad.json: dimension: missing"},
      {"top level not an object", "[1, 2]", "bad.json: top level: must be an object (got array)"},
      {"vector as a string",
       scene_2d(R"({"shape": "ellipse", "center": "1,2", "semi_axes": [1, 1]})"),
       "bad.json: obstacles[0].center: must be an array (got string)"},
      {"number as a string", scene_2d(ellipse_with(R"("margin": "0.1")")),
       "bad.json: obstacles[0].margin: must be a number (got string)"},
      {"boolean as a string", scene_2d(kEllipse, R"(, "avoidance": {"sticky_surface": "yes"})"),
       "bad.json: avoidance.sticky_surface: must be true or false (got string)"},
      {"obstacles not an array",
       R"({"dimension": 2, "dynamics": {"type": "linear", "attractor": [0, 0]}, "obstacles": {}})",
       "bad.json: obstacles: must be an array (got object)"},
      {"obstacle not an object", scene_2d("[1, 2]"),
       "bad.json: obstacles[0]: must be an object (got array)"},
      {"unknown shape", scene_2d(R"({"shape": "circle", "center": [1, 0.5], "semi_axes": [1, 2]})"),
       "bad.json: obstacles[0].shape: unknown shape \"circle\""},
      {"missing shape", scene_2d(R"({"center": [1, 0.5], "semi_axes": [1, 2]})"),
       "bad.json: obstacles[0].shape: missing"},
      {"negative semi-axis",
       scene_2d(kEllipse + R"(, {"shape": "box", "center": [2, 2], "semi_axes": [-1, 0.5]})"),
       "bad.json: obstacles[1].semi_axes[0]: must be > 0 (got -1)"},
      {"zero semi-axis", scene_2d(R"({"shape": "box", "center": [2, 2], "semi_axes": [1, 0]})"),
       "bad.json: obstacles[0].semi_axes[1]: must be > 0 (got 0)"},
      {"vector too long",
       scene_2d(R"({"shape": "ellipse", "center": [1, 0.5, 0], "semi_axes": [1, 2]})"),
       "bad.json: obstacles[0].center: must have 2 numbers, one per dimension (got 3)"},
      {"vector too short",
       scene_3d(R"({"shape": "ellipse", "center": [1, 0.5], "semi_axes": [1, 2, 1]})"),
       "bad.json: obstacles[0].center: must have 3 numbers, one per dimension (got 2)"},
      {"number too large for a double",
       scene_2d(R"({"shape": "ellipse", "center": [1e999, 0.5], "semi_axes": [1, 2]})"),
       "bad.json: obstacles[0].center[0]: must be a finite number (got 1e999, line 2"},
      {"negative number too large", scene_2d(ellipse_with(R"("velocity": [0, -1e999])")),
       "bad.json: obstacles[0].velocity[1]: must be a finite number (got -1e999"},
      {"non-unit quaternion",
       scene_3d(ellipsoid_with(R"("orientation": {"w": 1, "x": 0.1, "y": 0, "z": 0})")),
       "bad.json: obstacles[0].orientation: must be a unit quaternion (got norm 1.00498"},
      {"3D orientation as an angle", scene_3d(ellipsoid_with(R"("orientation": 0.5)")),
       "bad.json: obstacles[0].orientation: must be a unit quaternion {\"w\", \"x\", \"y\", \"z\"} "
       "in 3D (got number)"},
      {"2D orientation as a quaternion",
       scene_2d(ellipse_with(R"("orientation": {"w": 1, "x": 0, "y": 0, "z": 0})")),
       "bad.json: obstacles[0].orientation: must be an angle in rad in 2D (got object)"},
      {"negative margin", scene_2d(ellipse_with(R"("margin": -0.1)")),
       "bad.json: obstacles[0].margin: must be >= 0 (got -0.1)"},
      {"boundary margin too big", scene_2d(ellipse_with(R"("boundary": true, "margin": 1.0)")),
       "bad.json: obstacles[0].margin: must be smaller than every semi-axis of a boundary (got 1, "
       "smallest semi-axis 1)"},
      {"reference point outside", scene_2d(ellipse_with(R"("reference_point": [1.5, 0])")),
       "bad.json: obstacles[0].reference_point: must lie inside the obstacle"},
      {"unknown method", scene_2d(kEllipse, R"(, "avoidance": {"method": "rotate"})"),
       "bad.json: avoidance.method: unknown method \"rotate\""},
      {"convergence radius above pi",
       scene_2d(kEllipse, R"(, "avoidance": {"convergence_radius": 3.2})"),
       "bad.json: avoidance.convergence_radius: must be in (0, pi] (got 3.2)"},
      {"zero smoothness", scene_2d(kEllipse, R"(, "avoidance": {"smoothness": 0})"),
       "bad.json: avoidance.smoothness: must be > 0 (got 0)"},
      {"unknown dynamics type",
       R"({"dimension": 2, "dynamics": {"type": "lasa", "attractor": [0, 0]}})",
       "bad.json: dynamics.type: unknown dynamics type \"lasa\""},
      {"missing attractor", R"({"dimension": 2, "dynamics": {"type": "linear"}})",
       "bad.json: dynamics.attractor: missing"},
      {"zero gain",
       R"({"dimension": 2, "dynamics": {"type": "linear", "attractor": [0, 0], "gain": 0}})",
       "bad.json: dynamics.gain: must be > 0 (got 0)"},
      {"negative max speed",
       R"({"dimension": 2, "dynamics": {"type": "linear", "attractor": [0, 0], "max_speed": -1}})",
       "bad.json: dynamics.max_speed: must be > 0 (got -1)"},
      {"duplicate key", scene_2d(ellipse_with(R"("margin": 0.1, "margin": 0.2)")),
       "bad.json: obstacles[0].margin: duplicate key"},
      {"malformed JSON (missing colon)", "{\n  \"dimension\": 2,\n  \"dynamics\" {}\n}",
       "bad.json: parse error at line 3, column"},
      {"malformed JSON (trailing comma)", "{\"dimension\": 2,\n}",
       "bad.json: parse error at line 2"},
      {"empty file", "", "bad.json: parse error at line 1, column 1"},
  };
  CHECK(cases.size() >= 15);
  for (const BadScene& c : cases) {
    CAPTURE(c.what);
    CAPTURE(c.text);
    const std::string message = parse_error_of(c.text);
    CAPTURE(message);
    CHECK(message.rfind(c.expected, 0) == 0);
  }
}

// JSON nesting is limited to 64 levels: deeper is an error with line and column, found before
// anything grows with the depth (100 000 '[' took gigabytes of path strings before the limit).
TEST_CASE("JSON nested deeper than 64 levels is refused with line and column") {
  const auto nested = [](int depth) {
    return std::string(std::size_t(depth), '[') + std::string(std::size_t(depth), ']');
  };
  // 64 levels are read (and the scene is then refused for what it is).
  CHECK(parse_error_of("{\"dimension\": 2, \"x\": " + nested(63) + "}") ==
        "bad.json: x: unknown key (known here: dimension, dynamics, obstacles, avoidance)");
  CHECK(parse_error_of(nested(64)) == "bad.json: top level: must be an object (got array)");
  // 65 are not: the 65th opening bracket is named.
  CHECK(parse_error_of(nested(65)) ==
        "bad.json: parse error at line 1, column 65: nested deeper than 64 levels");
  CHECK(parse_error_of("{\"dimension\": 2,\n \"x\": [{\"[\\\"{\": " + nested(63) + "}]}") ==
        "bad.json: parse error at line 2, column 78: nested deeper than 64 levels");
  const std::string deep(100000, '[');
  CHECK(parse_error_of(deep) ==
        "bad.json: parse error at line 1, column 65: nested deeper than 64 levels");
  const std::string deep_objects = [] {
    std::string t;
    for (int i = 0; i < 100000; ++i) t += "{\"a\":";
    return t;
  }();
  CHECK(parse_error_of(deep_objects) ==
        "bad.json: parse error at line 1, column 321: nested deeper than 64 levels");
  // Paths are still named exactly at depth (built only for the message).
  CHECK(parse_error_of("{\"x\": [[0, {\"a\": [1, {\"b\": 1, \"b\": 2}]}]]}") ==
        "bad.json: x[0][1].a[1].b: duplicate key");
  CHECK(parse_error_of("[{\"\": [[1e999]]}]") ==
        "bad.json: [0].[0][0]: must be a finite number (got 1e999, line 1, column 13)");
}

TEST_CASE("methods by name") {
  for (roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
    CHECK(roam_host::method_from_name(roam_host::method_name(m)) == m);
  }
  CHECK_FALSE(roam_host::method_from_name("Rotation").has_value());
}
