// No heap in an evaluation. Every allocation function of the program is replaced by a counting
// one; the evaluations of every scene, method, dimension and scalar run with counting armed and
// must leave the count at zero. EIGEN_RUNTIME_NO_MALLOC additionally makes Eigen assert if it
// tried to allocate. The test first proves that the counters see an allocation.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "counting_allocator.hpp"
#include "example_scenes.hpp"

#include <cstdlib>
#include <random>

namespace {

// Counting, and Eigen's own check.
struct Armed : roam_test::AllocationsArmed {
  Armed() { Eigen::internal::set_is_malloc_allowed(false); }
  ~Armed() { Eigen::internal::set_is_malloc_allowed(true); }
};

template <typename S, int D, int N>
double run(roam::Scene<S, D, N> s, int points) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-5, 5);
  double sum = 0;
  for (roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
    s.method = m;
    for (int i = 0; i < points; ++i) {
      roam::Vector<S, D> x;
      for (int j = 0; j < D; ++j) x[j] = S(u(rng));
      sum += double(roam::evaluate(s, x).velocity.norm());
    }
  }
  return sum;
}

}  // namespace

TEST_CASE("the counters see an allocation (so the next test can fail)") {
  CHECK(roam_test::allocations_seen_by_probe() == 2);
}

TEST_CASE("evaluating every scene, method, dimension and scalar allocates nothing") {
  double sink = 0;
  long seen;
  {
    Armed armed;
    sink += run(roam_test::ellipse_box_2d<double>(), 2000);
    sink += run(roam_test::boundary_2d<double>(), 2000);
    sink += run(roam_test::wide_radius_2d<double>(), 2000);
    sink += run(roam_test::ellipse_box_2d<float>(), 2000);
    sink += run(roam_test::ellipsoid_3d<double>(), 1000);
    sink += run(roam_test::mixed_3d<double>(), 1000);
    sink += run(roam_test::hull_3d<float>(), 1000);
    seen = armed.count();
  }
  CHECK(sink > 0);
  CHECK(seen == 0);
}
