// Built with -fno-exceptions -fno-rtti -DEIGEN_NO_MALLOC, as on a microcontroller: the core must
// compile and give the same answers there. Exit status 0 when the evaluations are sane.
#include "example_scenes.hpp"

#include <cstdio>

int main() {
  const auto s2 = roam_test::ellipse_box_2d<float>();
  const auto r2 = roam::evaluate(s2, roam::Vector<float, 2>(-2.f, 0.3f));
  const auto s3 = roam_test::mixed_3d<float>();
  const auto r3 = roam::evaluate(s3, roam::Vector<float, 3>(-2.f, 0.3f, 0.1f));
  const bool ok = r2.ok() && r3.ok() && r2.velocity.norm() > 0.f && r3.velocity.norm() > 0.f;
  std::printf("freestanding core: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
