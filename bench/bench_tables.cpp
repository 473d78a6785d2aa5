// ns per evaluation of learned LASA models from their exported tables — the headers that
// `roam export` writes and firmware compiles in — in double, float and Q16.16, alone and with
// two obstacles, over a 40 × 40 grid of the box the tables assume (kRegionMin..kRegionMax).
// The models are learned at build time (demos 1–4, subsample 2, seed 1; cmake/RoamLasaModels.cmake).
#include <benchmark/benchmark.h>

#include "lasa_models_double.hpp"
#include "lasa_models_float.hpp"
#include "lasa_models_q16_16.hpp"

#include <vector>

namespace {

template <typename Table>
auto grid_over_regions() {
  using S = typename Table::Scalar;
  std::vector<roam::Vector<S, 2>> pts;
  const double x0 = double(Table::kRegionMin[0]), y0 = double(Table::kRegionMin[1]);
  const double dx = double(Table::kRegionMax[0]) - x0, dy = double(Table::kRegionMax[1]) - y0;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 40; ++i) pts.emplace_back(S(x0 + dx * (i + 0.5) / 40), S(y0 + dy * (j + 0.5) / 40));
  }
  return pts;
}

// Two ellipses on the demonstrated path: at the centers of the clusters a third and two
// thirds down the list (k-means centers lie on the demonstrations).
template <typename Table>
auto obstacles_on_path() {
  using S = typename Table::Scalar;
  const auto& m = Table::model;
  roam::ObstacleSet<S, 2, 2> set;
  for (int k : {m.cluster_count / 3, (2 * m.cluster_count) / 3}) {
    roam::Obstacle<S, 2> o;
    for (int i = 0; i < 2; ++i) {
      o.center[i] = S(double(m.position_mean[i]) + double(m.position_scale[i]) * double(m.centers[2 * k + i]));
    }
    o.semi_axes = roam::Vector<S, 2>(S(1.5), S(1.0));
    set.push_back(o);
  }
  return set;
}

template <typename Table>
void run_table(benchmark::State& state, bool with_obstacles) {
  using S = typename Table::Scalar;
  const auto pts = grid_over_regions<Table>();
  const auto obstacles = obstacles_on_path<Table>();
  const roam::RoamParams<S> params;
  std::size_t i = 0;
  for (auto _ : state) {
    if (with_obstacles) {
      auto r = roam::evaluate<2>(Table::model, obstacles.view(), params, pts[i]);
      benchmark::DoNotOptimize(r);
    } else {
      auto r = roam::evaluate_learned(Table::model, pts[i]);
      benchmark::DoNotOptimize(r);
    }
    if (++i == pts.size()) i = 0;
  }
  state.counters["clusters"] = Table::kClusters;
  state.counters["support_vectors"] = Table::kSupportVectors;
  state.counters["table_bytes"] = double(Table::kTableBytes);
}

// The generated namespaces as types, so that templates can take them.
#define ROAM_TABLE_TYPE(ns, shape, file)                                    \
  struct ns##_table {                                                        \
    using Scalar = ns::Scalar;                                               \
    static constexpr const auto& model = ns::model;                          \
    static constexpr const auto& kRegionMin = ns::kRegionMin;                \
    static constexpr const auto& kRegionMax = ns::kRegionMax;                \
    static constexpr int kClusters = ns::kClusters;                          \
    static constexpr int kSupportVectors = ns::kSupportVectors;              \
    static constexpr std::size_t kTableBytes = ns::kTableBytes;              \
  };
ROAM_LASA_MODELS_DOUBLE(ROAM_TABLE_TYPE)
ROAM_LASA_MODELS_FLOAT(ROAM_TABLE_TYPE)
ROAM_LASA_MODELS_Q16_16(ROAM_TABLE_TYPE)
#undef ROAM_TABLE_TYPE

}  // namespace

// BM_Table_<Shape>_<scalar>: the learned model alone; BM_TableObstacles_*: with two ellipses.
#define ROAM_TABLE_BENCH(ns, shape, file, tag)                                                         \
  static void BM_Table_##shape##_##tag(benchmark::State& s) { run_table<ns##_table>(s, false); }      \
  static void BM_TableObstacles_##shape##_##tag(benchmark::State& s) { run_table<ns##_table>(s, true); } \
  BENCHMARK(BM_Table_##shape##_##tag);                                                                 \
  BENCHMARK(BM_TableObstacles_##shape##_##tag);
#define ROAM_TABLE_BENCH_DOUBLE(ns, shape, file) ROAM_TABLE_BENCH(ns, shape, file, double)
#define ROAM_TABLE_BENCH_FLOAT(ns, shape, file) ROAM_TABLE_BENCH(ns, shape, file, float)
#define ROAM_TABLE_BENCH_Q16(ns, shape, file) ROAM_TABLE_BENCH(ns, shape, file, q16)
ROAM_LASA_MODELS_DOUBLE(ROAM_TABLE_BENCH_DOUBLE)
ROAM_LASA_MODELS_FLOAT(ROAM_TABLE_BENCH_FLOAT)
ROAM_LASA_MODELS_Q16_16(ROAM_TABLE_BENCH_Q16)
