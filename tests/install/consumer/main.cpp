#include <roam/roam.hpp>

int main() {
  roam::Scene<float, 2, 2> scene;
  scene.dynamics.attractor << 4.f, 1.f;
  roam::Obstacle<float, 2> ellipse;
  ellipse.center << 1.f, 0.5f;
  ellipse.semi_axes << 1.f, 2.f;
  scene.obstacles.push_back(ellipse);
  const auto r = roam::evaluate(scene, roam::Vector<float, 2>(-2.f, 0.f));
  return r.ok() && r.velocity.norm() > 0.f ? 0 : 1;
}
