// Point-by-point comparison with the author's Python implementation. The CSV files in
// tests/reference/ were produced by running that implementation (pinned commits, with its
// listed bugs patched at run time); tests/reference/README.md records exactly how.
#include <doctest/doctest.h>

#include "example_scenes.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using roam::Vector;

namespace {

struct Row {
  std::vector<double> x, v;
};

struct ReferenceFile {
  bool compare_speed = true;
  std::vector<Row> rows;
};

ReferenceFile load(const std::string& stem, int dim) {
  const std::string path = std::string(ROAM_SOURCE_DIR) + "/tests/reference/" + stem + ".csv";
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "cannot open ", path);
  ReferenceFile file;
  std::string line;
  std::getline(in, line);
  REQUIRE(line.rfind("# scene=", 0) == 0);
  file.compare_speed = line.find("compare=velocity") != std::string::npos;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    Row row;
    for (int i = 0; i < 2 * dim; ++i) {
      REQUIRE(std::getline(ss, cell, ','));
      (i < dim ? row.x : row.v).push_back(std::stod(cell));
    }
    file.rows.push_back(row);
  }
  return file;
}

template <int D, int N>
void compare(const std::string& stem, const roam::Scene<double, D, N>& scene) {
  const ReferenceFile ref = load(stem, D);
  REQUIRE(ref.rows.size() >= 200);
  double worst_angle = 0, worst_speed = 0;
  for (const Row& row : ref.rows) {
    Vector<double, D> x, v_ref;
    for (int i = 0; i < D; ++i) {
      x[i] = row.x[i];
      v_ref[i] = row.v[i];
    }
    const auto r = roam::evaluate(scene, x);
    REQUIRE(r.ok());
    const Vector<double, D>& v = r.velocity;
    const double angle = roam::angle_between<double, D>(v.normalized(), v_ref.normalized());
    const double speed = std::abs(v.norm() - v_ref.norm()) / v_ref.norm();
    INFO(stem, " at ", x.transpose(), ": roam ", v.transpose(), " reference ", v_ref.transpose());
    CHECK(angle < 1e-7);  // measured worst: 8e-9 rad (5e-7°); the target is "well below 0.01°"
    if (ref.compare_speed) CHECK(speed < 1e-9);
    worst_angle = std::max(worst_angle, angle);
    if (ref.compare_speed) worst_speed = std::max(worst_speed, speed);
  }
  std::printf("reference %-15s %zu points: worst direction %.2e rad (%.2e deg), worst speed %.2e\n",
              stem.c_str(), ref.rows.size(), worst_angle, worst_angle * 180 / M_PI, worst_speed);
}

}  // namespace

TEST_CASE("ROAM reproduces the reference implementation point by point") {
  compare("ellipse_2d", roam_test::ellipse_2d<double>());
  compare("ellipse_box_2d", roam_test::ellipse_box_2d<double>());
  compare("boundary_2d", roam_test::boundary_2d<double>());
  compare("wide_radius_2d", roam_test::wide_radius_2d<double>());
  compare("ellipsoid_3d", roam_test::ellipsoid_3d<double>());
  compare("mixed_3d", roam_test::mixed_3d<double>());
  compare("hull_3d", roam_test::hull_3d<double>());
}
