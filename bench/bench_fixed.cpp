// ns per call of each scalar math primitive the evaluator is built from, Q16.16
// (roam/fixed_point.hpp) against float: BM_Fixed_<fn>/q16 and BM_Fixed_<fn>/float, over 1024
// inputs spread like the firmware's (examples/firmware/main.cpp, bench primitive): a in
// [0.05, 50) for division, sqrt, log, pow; b in [−1, 1) for exp, sin and as pow's exponent.
// BM_Fixed_rbf20: one RBF regression of 20 points in 2D (math::rbf_sum, a learned model's
// inner loop), x along the points.
#include <benchmark/benchmark.h>

#include <roam/fixed_point.hpp>
#include <roam/roam.hpp>

#include <cstddef>
#include <vector>

namespace {

constexpr int kInputs = 1024;

template <typename S>
struct Inputs {
  std::vector<S> a, b;
  Inputs() {
    for (int i = 0; i < kInputs; ++i) {
      a.push_back(S(0.05 + 49.95 * i / kInputs));
      b.push_back(S(-1.0 + 2.0 * ((i * 37) % kInputs) / kInputs));
    }
  }
};

template <typename S, typename F>
void run(benchmark::State& state, F f) {
  static const Inputs<S> in;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(in.a[i], in.b[i]));
    i = (i + 1) % kInputs;
  }
}

using roam::q16_16;
template <typename S>
using V = roam::Vector<S, 2>;

template <typename S>
struct Rbf {
  S points[40], coefficients[20];
  Rbf() {
    for (int i = 0; i < 20; ++i) {
      points[2 * i] = S(-1.0 + 0.1 * i);
      points[2 * i + 1] = S(0.05 * i);
      coefficients[i] = S(0.3 - 0.03 * i);
    }
  }
};
template <typename S>
const Rbf<S>& rbf() {
  static const Rbf<S> r;
  return r;
}

#define ROAM_BENCH_FIXED(name, expr)                                                        \
  void BM_Fixed_##name##_q16(benchmark::State& s) {                                         \
    using S = q16_16;                                                                        \
    run<S>(s, [](S a, S b) { (void)a; (void)b; return expr; });                              \
  }                                                                                          \
  void BM_Fixed_##name##_float(benchmark::State& s) {                                       \
    using S = float;                                                                         \
    run<S>(s, [](S a, S b) { (void)a; (void)b; return expr; });                              \
  }                                                                                          \
  BENCHMARK(BM_Fixed_##name##_q16)->Name("BM_Fixed_" #name "/q16");                         \
  BENCHMARK(BM_Fixed_##name##_float)->Name("BM_Fixed_" #name "/float");

ROAM_BENCH_FIXED(mul, a * b)
ROAM_BENCH_FIXED(div, b / a)
ROAM_BENCH_FIXED(sqrt, roam::math::sqrt(a))
ROAM_BENCH_FIXED(exp, roam::math::exp(b))
ROAM_BENCH_FIXED(log, roam::math::log(a))
ROAM_BENCH_FIXED(pow, roam::math::pow(a, b))
ROAM_BENCH_FIXED(sin, roam::math::sin(b))
ROAM_BENCH_FIXED(atan2, roam::math::atan2(b, a))
ROAM_BENCH_FIXED(norm2, roam::math::norm(V<S>(a, b)))
ROAM_BENCH_FIXED(rbf20, (roam::math::rbf_sum<S, 2>(S(0.1), S(1.5), V<S>(b, a * S(0.02)), rbf<S>().points,
                                                    rbf<S>().coefficients, 20)))
ROAM_BENCH_FIXED(unit2, roam::math::unit(V<S>(b, a * S(0.01)), roam::math::norm(V<S>(b, a * S(0.01))))[0])

}  // namespace
