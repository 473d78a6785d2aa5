// Evaluates the compiled-in model the way a control loop would: one evaluation per 1 ms step,
// Euler-integrated from each demonstration's start, with an obstacle placed on the path. Exit
// status 0 when every rollout reaches the attractor without entering the obstacle.
#include <cstdio>

#include <roam/roam.hpp>

#include "arch.hpp"  // generated at build time by roam_add_model

int main() {
  using S = arch::Scalar;  // float, as exported
  static_assert(arch::kDimension == 2, "the demonstrations are planar");
  std::printf("arch: %d clusters, %d support vectors, %zu bytes of tables\n", arch::kClusters,
              arch::kSupportVectors, arch::kTableBytes);

  // An obstacle the demonstrations never saw, on top of the arch.
  roam::ObstacleSet<S, 2, 1> obstacles;
  roam::Obstacle<S, 2> box;
  box.shape = roam::Shape::box;
  box.center = roam::Vector<S, 2>(-20.f, 22.f);
  box.semi_axes = roam::Vector<S, 2>(3.f, 2.f);
  obstacles.push_back(box);
  const roam::RoamParams<S> params;

  const roam::Vector<S, 2> starts[] = {{-40.f, 0.f}, {-46.f, 0.f}, {-30.f, 30.f}, {-10.f, -10.f}};
  bool all_ok = true;
  for (const auto& start : starts) {
    roam::Vector<S, 2> x = start;
    S closest = S(1e9);  // smallest Γ met: > 1 means never inside the obstacle
    int steps = 0;
    for (; steps < 60000 && x.norm() > 0.5f; ++steps) {  // at most 60 s of 1 kHz control
      const roam::Result<S, 2> r = roam::evaluate<1>(arch::model, obstacles.view(), params, x);
      if (!r.ok()) break;  // a fault: a real controller would stop the drives here
      x += S(0.001) * r.velocity;
      const S g = roam::gamma_at(box, x);
      if (g < closest) closest = g;
    }
    const bool ok = x.norm() <= 0.5f && closest > 1.f;
    std::printf("from (%6.1f, %6.1f): %s after %5d steps, smallest obstacle Gamma %.3f\n", double(start[0]),
                double(start[1]), ok ? "reached" : "FAILED ", steps, double(closest));
    all_ok = all_ok && ok;
  }
  return all_ok ? 0 : 1;
}
