// check_arm_log — what a `roam stream --robot` run did to the arm, from its --log (the joint
// positions the drives themselves reported), checked independently of the streamer's code:
//
//   roam-hil-check-arm ROBOT.json LOG.csv [--scene SCENE.json] [--attractor X,Y[,Z]]
//                      [--tolerance M] [--limit-slack RAD]
//
// Over every running row (phase 2): every joint within its limits (+ --limit-slack, default
// 0.01); the tool point (FK here, from the joint columns) outside every obstacle of the scene
// (Γ ≥ 1 without the margins); every link — 200 points along each segment between joint
// origins, with its radius — outside every obstacle (Γ − 1 ≥ radius); and, with --attractor, the
// last row's tool within --tolerance (default 0.02 m) of it. --expect-blocked (with
// --attractor): the straight line from the first running row's tool to the attractor enters an
// obstacle — the obstacle is in the way, so the run proves something. Prints the extremes;
// exit 0 when all hold, 1 if not, 2 on bad input.
#include <roam/roam.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "roam_schema/errors.hpp"
#include "roam_schema/robot_io.hpp"
#include "roam_schema/scene_io.hpp"

namespace {

std::vector<double> numbers(const std::string& text) {
  std::vector<double> v;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) v.push_back(std::strtod(item.c_str(), nullptr));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: roam-hil-check-arm ROBOT.json LOG.csv [--scene S] [--attractor X,Y[,Z]] [--tolerance M]\n";
    return 2;
  }
  std::string scene_file;
  std::vector<double> attractor;
  double tolerance = 0.02, slack = 0.01;
  bool expect_blocked = false;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scene" && i + 1 < argc) scene_file = argv[++i];
    else if (a == "--attractor" && i + 1 < argc) attractor = numbers(argv[++i]);
    else if (a == "--tolerance" && i + 1 < argc) tolerance = std::atof(argv[++i]);
    else if (a == "--limit-slack" && i + 1 < argc) slack = std::atof(argv[++i]);
    else if (a == "--expect-blocked") expect_blocked = true;
    else { std::cerr << "roam-hil-check-arm: unknown argument " << a << "\n"; return 2; }
  }
  try {
    const roam_host::Robot robot = roam_host::load_robot(argv[1]);
    std::optional<roam_host::AnyScene> scene;
    if (!scene_file.empty()) scene = roam_host::load_scene(scene_file);
    return roam_host::visit_chain(robot, [&](const auto& chain) -> int {
      using Chain = std::decay_t<decltype(chain)>;
      constexpr int D = Chain::kTaskDim;
      constexpr int N = Chain::kJoints;
      roam::ObstacleSet<double, D, roam_host::kSceneCapacity> obstacles;
      if (scene) {
        const auto* s = std::get_if<roam_host::Scene<D>>(&*scene);
        if (s == nullptr) throw roam_host::InputError(scene_file + ": not a " + std::to_string(D) + "D scene");
        for (const auto& o : s->obstacles) {
          roam::Obstacle<double, D> bare = o;
          bare.margin = 0.0;  // the obstacles themselves
          if (!bare.boundary) obstacles.push_back(bare);
        }
      }
      std::ifstream in(argv[2]);
      std::string line;
      if (!in || !std::getline(in, line)) throw roam_host::InputError(std::string(argv[2]) + ": cannot read");
      int cphase = -1, n = 0;
      int cq[N];
      for (int& c : cq) c = -1;
      {
        std::stringstream h(line);
        for (std::string col; std::getline(h, col, ','); ++n) {
          if (col == "phase") cphase = n;
          for (int k = 0; k < N; ++k) {
            if (col == robot.joints[std::size_t(k)].name) cq[k] = n;
          }
        }
      }
      for (int k = 0; k < N; ++k) {
        if (cq[k] < 0) throw roam_host::InputError(std::string(argv[2]) + ": no column " + robot.joints[std::size_t(k)].name);
      }
      if (cphase < 0) throw roam_host::InputError(std::string(argv[2]) + ": no phase column");
      double worst_limit = -1e9, least_tool = 1e9, least_link = 1e9;
      long rows = 0;
      roam::Vector<double, D> last_tool = roam::Vector<double, D>::Zero();
      roam::Vector<double, D> first_tool = roam::Vector<double, D>::Zero();
      bool ok = true;
      for (long row = 2; std::getline(in, line); ++row) {
        const std::vector<double> v = numbers(line);
        if (int(v.size()) != n) throw roam_host::InputError(std::string(argv[2]) + ":" + std::to_string(row) + ": wrong column count");
        if (v[std::size_t(cphase)] != 2.0) continue;
        ++rows;
        roam::Vector<double, N> q;
        for (int k = 0; k < N; ++k) q[k] = v[std::size_t(cq[k])];
        for (int k = 0; k < N; ++k) {
          worst_limit = std::fmax(worst_limit, std::fmax(q[k] - chain.limits.q_max[k], chain.limits.q_min[k] - q[k]));
        }
        last_tool = roam::tool_position(chain, q);
        if (rows == 1) first_tool = last_tool;
        roam::Vector<double, D> origins[Chain::kOrigins];
        const int m = roam::joint_origins(chain, q, origins);
        for (const auto& o : obstacles) {
          least_tool = std::fmin(least_tool, roam::gamma_at(o, last_tool) - 1.0);
          for (int l = 0; l + 1 < m; ++l) {
            for (int s = 0; s <= 200; ++s) {
              const roam::Vector<double, D> p = origins[l] + (origins[l + 1] - origins[l]) * (s / 200.0);
              least_link = std::fmin(least_link, roam::gamma_at(o, p) - 1.0 - roam::link_radius(chain, l));
            }
          }
        }
      }
      if (rows == 0) throw roam_host::InputError(std::string(argv[2]) + ": no running rows");
      std::cout << "rows " << rows << "; worst joint beyond a limit " << worst_limit << "; least tool distance "
                << (obstacles.empty() ? std::string("-") : std::to_string(least_tool)) << " m; least link clearance "
                << (obstacles.empty() ? std::string("-") : std::to_string(least_link)) << " m; final tool (";
      for (int i = 0; i < D; ++i) std::cout << (i ? ", " : "") << last_tool[i];
      std::cout << ")";
      if (worst_limit > slack) { std::cout << " JOINT LIMIT EXCEEDED"; ok = false; }
      if (!obstacles.empty() && least_tool < 0) { std::cout << " TOOL IN AN OBSTACLE"; ok = false; }
      if (!obstacles.empty() && least_link < 0) { std::cout << " LINK IN AN OBSTACLE"; ok = false; }
      if (!attractor.empty()) {
        if (int(attractor.size()) != D) throw roam_host::InputError("--attractor: " + std::to_string(D) + " numbers");
        double d2 = 0;
        for (int i = 0; i < D; ++i) d2 += (last_tool[i] - attractor[std::size_t(i)]) * (last_tool[i] - attractor[std::size_t(i)]);
        std::cout << "; distance to the attractor " << std::sqrt(d2);
        if (std::sqrt(d2) > tolerance) { std::cout << " NOT REACHED"; ok = false; }
        if (expect_blocked) {
          roam::Vector<double, D> goal;
          for (int i = 0; i < D; ++i) goal[i] = attractor[std::size_t(i)];
          double least = 1e9;
          for (int s = 0; s <= 1000; ++s) {
            for (const auto& o : obstacles) least = std::fmin(least, roam::gamma_at(o, roam::Vector<double, D>(first_tool + (goal - first_tool) * (s / 1000.0))));
          }
          std::cout << "; the straight path's least Γ " << least;
          if (!(least < 1.0)) { std::cout << " (NOT BLOCKED: the obstacle is not in the way)"; ok = false; }
        }
      }
      std::cout << "\n";
      return ok ? 0 : 1;
    });
  } catch (const roam_host::InputError& e) {
    std::cerr << "roam-hil-check-arm: " << e.what() << "\n";
    return 2;
  }
}
