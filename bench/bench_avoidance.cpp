// ns per evaluation of the example scenes over a grid of points (free space and obstacles
// alike, as a controller would meet them). One benchmark iteration = one evaluation.
#include <benchmark/benchmark.h>

#include "example_scenes.hpp"

#include <vector>

namespace {

template <typename S, int D>
std::vector<roam::Vector<S, D>> grid(const roam::Vector<double, D>& lo,
                                     const roam::Vector<double, D>& hi, int per_axis) {
  std::vector<roam::Vector<S, D>> pts;
  int total = 1;
  for (int i = 0; i < D; ++i) total *= per_axis;
  for (int k = 0; k < total; ++k) {
    roam::Vector<S, D> x;
    int rest = k;
    for (int i = 0; i < D; ++i) {
      const int j = rest % per_axis;
      rest /= per_axis;
      x[i] = S(lo[i] + (hi[i] - lo[i]) * (j + 0.5) / per_axis);
    }
    pts.push_back(x);
  }
  return pts;
}

template <typename Scene, typename S, int D>
void run(benchmark::State& state, const Scene& scene, const std::vector<roam::Vector<S, D>>& pts) {
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = roam::evaluate(scene, pts[i]);
    benchmark::DoNotOptimize(r);
    if (++i == pts.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

template <typename S>
const std::vector<roam::Vector<S, 2>>& grid2() {
  static const auto g = grid<S, 2>(roam::Vector<double, 2>(-4, -5), roam::Vector<double, 2>(6, 4), 40);
  return g;
}

template <typename S>
void BM_Roam2D_Ellipse(benchmark::State& state) {
  run(state, roam_test::ellipse_2d<S>(), grid2<S>());
}
template <typename S>
void BM_Roam2D_EllipseBox(benchmark::State& state) {
  run(state, roam_test::ellipse_box_2d<S>(), grid2<S>());
}
template <typename S>
void BM_Roam2D_Boundary(benchmark::State& state) {
  static const auto g =
      grid<S, 2>(roam::Vector<double, 2>(-5, -3.2), roam::Vector<double, 2>(5, 3.2), 40);
  run(state, roam_test::boundary_2d<S>(), g);
}
template <typename S>
void BM_Roam3D_Ellipsoid(benchmark::State& state) {
  static const auto g =
      grid<S, 3>(roam::Vector<double, 3>(-3, -3, -3), roam::Vector<double, 3>(4, 3, 3), 12);
  run(state, roam_test::ellipsoid_3d<S>(), g);
}
template <typename S>
void BM_Roam3D_EllipsoidBox(benchmark::State& state) {
  static const auto g =
      grid<S, 3>(roam::Vector<double, 3>(-3, -3, -3), roam::Vector<double, 3>(4, 3, 3), 12);
  run(state, roam_test::mixed_3d<S>(), g);
}
template <typename S>
void BM_Modulation2D_Ellipse(benchmark::State& state) {
  auto scene = roam_test::ellipse_2d<S>();
  scene.method = roam::Method::modulation;
  run(state, scene, grid2<S>());
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Roam2D_Ellipse, float);
BENCHMARK_TEMPLATE(BM_Roam2D_Ellipse, double);
BENCHMARK_TEMPLATE(BM_Roam2D_EllipseBox, float);
BENCHMARK_TEMPLATE(BM_Roam2D_EllipseBox, double);
BENCHMARK_TEMPLATE(BM_Roam2D_Boundary, float);
BENCHMARK_TEMPLATE(BM_Roam2D_Boundary, double);
BENCHMARK_TEMPLATE(BM_Roam3D_Ellipsoid, float);
BENCHMARK_TEMPLATE(BM_Roam3D_Ellipsoid, double);
BENCHMARK_TEMPLATE(BM_Roam3D_EllipsoidBox, float);
BENCHMARK_TEMPLATE(BM_Roam3D_EllipsoidBox, double);
BENCHMARK_TEMPLATE(BM_Modulation2D_Ellipse, float);
BENCHMARK_TEMPLATE(BM_Modulation2D_Ellipse, double);

BENCHMARK_MAIN();
