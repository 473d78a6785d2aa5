// case_min_gamma — the smallest Γ of a path against a scene's obstacles (HIL checker).
//
//   roam-hil-min-gamma SCENE.json PATH.csv [--running-only] [--no-margin]
//                      [--expect-below G | --expect-at-least G]
//
// PATH.csv has a header naming columns x and y (a `roam stream --log` or `roam rollout`
// output); with --running-only and a `phase` column, only rows with phase 2 (the streamer's
// "running") count. --no-margin measures against the obstacles themselves (margins set to 0):
// the margin is the clearance the field keeps, which a lagging drive may cut into. Prints "min gamma G at row R (x, y)"; exit 0 if the expectation holds,
// 1 if not, 2 on bad input.
#include <roam/obstacle.hpp>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "roam_schema/errors.hpp"
#include "roam_schema/scene_io.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: roam-hil-min-gamma SCENE.json PATH.csv [--running-only] "
                 "[--expect-below G | --expect-at-least G]\n";
    return 2;
  }
  bool running_only = false;
  bool no_margin = false;
  double below = std::numeric_limits<double>::quiet_NaN();
  double at_least = 1.0;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--running-only") running_only = true;
    else if (a == "--no-margin") no_margin = true;
    else if (a == "--expect-below" && i + 1 < argc) below = std::atof(argv[++i]);
    else if (a == "--expect-at-least" && i + 1 < argc) at_least = std::atof(argv[++i]);
    else { std::cerr << "roam-hil-min-gamma: unknown argument " << a << "\n"; return 2; }
  }
  try {
    const roam_host::AnyScene any = roam_host::load_scene(argv[1]);
    roam_host::AnyScene copy = any;
    auto* scene = std::get_if<roam_host::Scene2d>(&copy);
    if (scene != nullptr && no_margin) {
      for (int k = 0; k < scene->obstacles.size(); ++k) scene->obstacles[k].margin = 0.0;
    }
    if (scene == nullptr || scene->obstacles.size() == 0) {
      std::cerr << "roam-hil-min-gamma: " << argv[1] << ": needs a 2D scene with obstacles\n";
      return 2;
    }
    std::ifstream in(argv[2]);
    std::string line;
    if (!in || !std::getline(in, line)) { std::cerr << "roam-hil-min-gamma: cannot read " << argv[2] << "\n"; return 2; }
    int cx = -1, cy = -1, cphase = -1, n = 0;
    {
      std::stringstream h(line);
      for (std::string col; std::getline(h, col, ','); ++n) {
        if (col == "x") cx = n;
        if (col == "y") cy = n;
        if (col == "phase") cphase = n;
      }
    }
    if (cx < 0 || cy < 0) { std::cerr << "roam-hil-min-gamma: " << argv[2] << ": no x,y columns\n"; return 2; }
    double min_g = std::numeric_limits<double>::infinity(), mx = 0, my = 0;
    long row = 0, min_row = -1, used = 0;
    while (std::getline(in, line)) {
      ++row;
      std::vector<double> v;
      std::stringstream s(line);
      for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::strtod(cell.c_str(), nullptr));
      if (int(v.size()) != n) { std::cerr << "roam-hil-min-gamma: " << argv[2] << ":" << row + 1 << ": wrong column count\n"; return 2; }
      if (running_only && cphase >= 0 && v[std::size_t(cphase)] != 2.0) continue;
      ++used;
      const roam::Vector<double, 2> p(v[std::size_t(cx)], v[std::size_t(cy)]);
      for (int k = 0; k < scene->obstacles.size(); ++k) {
        const double g = roam::gamma_at(scene->obstacles[k], p);
        if (g < min_g) { min_g = g; min_row = row; mx = p[0]; my = p[1]; }
      }
    }
    if (used == 0) { std::cerr << "roam-hil-min-gamma: " << argv[2] << ": no rows\n"; return 2; }
    std::cout << "min gamma " << min_g << " at row " << min_row << " (" << mx << ", " << my << ") over " << used << " rows\n";
    if (below == below) return min_g < below ? 0 : 1;
    return min_g >= at_least ? 0 : 1;
  } catch (const roam_host::InputError& e) {
    std::cerr << "roam-hil-min-gamma: " << e.what() << "\n";
    return 2;
  }
}
