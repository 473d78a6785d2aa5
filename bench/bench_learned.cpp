// ns per evaluation of learned LASA models (learned at start-up from the dataset, demos 1–4,
// subsample 2), in double and float, alone and with two extra obstacles, over a grid that
// covers the demonstrations. The dataset is found at $ROAM_LASA_DIR or ../shared/datasets/lasa.
#include <benchmark/benchmark.h>

#include "roam_host/demonstrations.hpp"
#include "roam_host/learner.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

std::string lasa_dir() {
  if (const char* env = std::getenv("ROAM_LASA_DIR")) return env;
  return std::string(ROAM_SOURCE_DIR) + "/../shared/datasets/lasa";
}

// The model's tables in another scalar type, kept alive with the view that points into them.
template <typename S>
struct Tables {
  std::vector<S> mean, scale, attractor, centers, local_attractor, sv, coef, bias, gamma;
  std::vector<std::int32_t> parent;
  std::vector<std::uint32_t> sv_begin;
  roam::LearnedModel<S, 2> model;

  explicit Tables(const roam_host::ModelData& m) {
    auto cast = [](const std::vector<double>& v) { return std::vector<S>(v.begin(), v.end()); };
    mean = cast(m.position_mean);
    scale = cast(m.position_scale);
    attractor = cast(m.attractor);
    centers = cast(m.centers);
    local_attractor = cast(m.local_attractor);
    sv = cast(m.support_vectors);
    coef = cast(m.sv_coefficients);
    bias = cast(m.svr_bias);
    gamma = cast(m.svr_gamma);
    parent = m.parent;
    sv_begin = m.sv_begin;
    model.cluster_count = m.cluster_count;
    model.position_mean = mean.data();
    model.position_scale = scale.data();
    model.attractor = attractor.data();
    model.centers = centers.data();
    model.parent = parent.data();
    model.local_attractor = local_attractor.data();
    model.region_radius = S(m.region_radius);
    model.shell_width = S(m.shell_width);
    model.gamma_power = S(m.gamma_power);
    model.max_deviation = S(m.max_deviation);
    model.min_speed = S(m.min_speed);
    model.max_speed = S(m.max_speed);
    model.fade_radius = S(m.fade_radius);
    model.sv_begin = sv_begin.data();
    model.support_vectors = sv.data();
    model.sv_coefficients = coef.data();
    model.svr_bias = bias.data();
    model.svr_gamma = gamma.data();
  }
};

struct Shape {
  roam_host::ModelData model;
  std::vector<roam::Vector<double, 2>> grid;
};

const Shape& shape(const std::string& name) {
  static std::map<std::string, Shape> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const auto demos = roam_host::load_lasa(lasa_dir() + "/" + name + ".mat", {1, 2, 3, 4}, 2);
  Shape s;
  s.model = roam_host::learn_model(demos, roam_host::LearnOptions{});
  roam::Vector<double, 2> lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& d : demos.demos) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      const roam::Vector<double, 2> p(d.position[2 * i], d.position[2 * i + 1]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 40; ++i) {
      s.grid.emplace_back(lo[0] + (hi[0] - lo[0]) * (i + 0.5) / 40, lo[1] + (hi[1] - lo[1]) * (j + 0.5) / 40);
    }
  }
  return cache.emplace(name, std::move(s)).first->second;
}

// Two obstacles placed on the demonstrations' path (a third and two thirds of the way).
template <typename S>
roam::ObstacleSet<S, 2, 2> obstacles_on_path(const std::string& name) {
  const auto demos = roam_host::load_lasa(lasa_dir() + "/" + name + ".mat", {1}, 2);
  const auto& d = demos.demos[0];
  roam::ObstacleSet<S, 2, 2> set;
  for (double frac : {0.33, 0.66}) {
    const std::size_t i = std::size_t(frac * double(d.size()));
    roam::Obstacle<S, 2> o;
    o.center = roam::Vector<S, 2>(S(d.position[2 * i] + 2.0), S(d.position[2 * i + 1]));
    o.semi_axes = roam::Vector<S, 2>(S(1.5), S(1.0));
    set.push_back(o);
  }
  return set;
}

template <typename S>
void run_learned(benchmark::State& state, const std::string& name, bool with_obstacles) {
  const Shape& s = shape(name);
  const Tables<S> t(s.model);
  std::vector<roam::Vector<S, 2>> pts;
  for (const auto& p : s.grid) pts.push_back(p.cast<S>());
  const auto obstacles = obstacles_on_path<S>(name);
  const roam::RoamParams<S> params;
  std::size_t i = 0;
  for (auto _ : state) {
    if (with_obstacles) {
      auto r = roam::evaluate<2>(t.model, obstacles.view(), params, pts[i]);
      benchmark::DoNotOptimize(r);
    } else {
      auto r = roam::evaluate_learned(t.model, pts[i]);
      benchmark::DoNotOptimize(r);
    }
    if (++i == pts.size()) i = 0;
  }
  state.counters["clusters"] = s.model.cluster_count;
  state.counters["support_vectors"] = double(s.model.support_vector_count());
}

}  // namespace

#define ROAM_LEARNED_BENCH(SHAPE)                                                           \
  static void BM_Learned_##SHAPE##_double(benchmark::State& s) { run_learned<double>(s, #SHAPE, false); } \
  static void BM_Learned_##SHAPE##_float(benchmark::State& s) { run_learned<float>(s, #SHAPE, false); }   \
  BENCHMARK(BM_Learned_##SHAPE##_double);                                                   \
  BENCHMARK(BM_Learned_##SHAPE##_float);

ROAM_LEARNED_BENCH(Angle)
ROAM_LEARNED_BENCH(Sine)
ROAM_LEARNED_BENCH(Snake)
ROAM_LEARNED_BENCH(heee)
ROAM_LEARNED_BENCH(Multi_Models_1)

static void BM_LearnedObstacles_Angle_double(benchmark::State& s) { run_learned<double>(s, "Angle", true); }
static void BM_LearnedObstacles_Angle_float(benchmark::State& s) { run_learned<float>(s, "Angle", true); }
BENCHMARK(BM_LearnedObstacles_Angle_double);
BENCHMARK(BM_LearnedObstacles_Angle_float);
