// roam on a Cortex-M: the control step of a 1 kHz loop — an exported learned model (the
// initial dynamics) with an exported obstacle scene avoided by ROAM — run along a rollout from
// the model's farthest region to its attractor, then timed, stack-measured and sampled on a
// grid for three workloads: one ellipse ROAM, the learned model alone, the learned model with
// the two obstacles. Then a planar 3-link arm whose tool follows that field (arm_bench.cpp).
// Prints over semihosting; exit status 0 when both rollouts reached the attractor without a
// fault or entering an obstacle.
//
// Output lines (the host test parses them; hex numbers are the scalar's raw bits):
//   roam-firmware board=… scalar=… clusters=K support_vectors=N table_bytes=B obstacles=M
//   step I x <x0> <x1> v <v0> <v1> status <s>        every 25th control step of the rollout
//   rollout reached=0|1 steps=I min_gamma=… final_distance=…
//   sample <case> x <x0> <x1> v <v0> <v1> status <s>  each grid point of each workload
//   bench <case> evaluations=N instructions_mean=… instructions_max=… stack_bytes_max=…
//   bench primitive name=<fn> calls=N instructions_mean=…   Q16.16's math, one line per function
//   (the arm's lines: arm_bench.cpp)
//   done status=<exit status> fixed_point_overflows=<count>
#include <cstdint>
#include <type_traits>

#include <roam/fixed_point.hpp>
#include <roam/roam.hpp>

#include "arm_bench.hpp"
#include "console.hpp"
#include "instruction_counter.hpp"
#include "scalar_text.hpp"
#include "stack_meter.hpp"

#include "firmware_ellipse.hpp"    // one ellipse, linear dynamics (roam export --scene)
#include "firmware_model.hpp"      // the learned model (roam export --model)
#include "firmware_obstacles.hpp"  // the obstacles on the learned path (roam export --scene)

namespace {

using S = firmware_model::Scalar;
using V = roam::Vector<S, 2>;
static_assert(firmware_model::kDimension == 2, "the firmware rolls out a planar model");
static_assert(std::is_same<firmware_obstacles::Scalar, S>::value && std::is_same<firmware_ellipse::Scalar, S>::value,
              "export the model and the scenes with the same --scalar");

constexpr S kDt = S(0.001);          // 1 kHz control loop
constexpr int kMaxSteps = 30000;     // 30 s of motion at the most
constexpr int kPrintEvery = 25;
constexpr int kGrid = 10;            // 10 × 10 points per workload

// ---- the scalar's raw bits and readable decimals ----------------------------------------
constexpr bool kFixed = std::is_same<S, roam::q16_16>::value;
static_assert(kFixed || std::is_same<S, float>::value, "the firmware is written for float or q16.16 tables");
constexpr const char* kScalarName = kFixed ? "q16.16" : "float";

using firmware::bits;
using firmware::thousandths;

// Loaded once at start-up: no heap, fixed capacity. One capacity for both scenes, so that the
// image holds one copy of each avoider (a second capacity is a second instance: 0.7 KiB of
// M4F text for ROAM alone).
roam::Scene<S, 2, 2> g_obstacles;
roam::Scene<S, 2, 2> g_ellipse;

/// The control step: learned velocity, then ROAM around the scene's obstacles.
roam::Result<S, 2> control_step(const V& x) {
  return roam::evaluate<2>(firmware_model::model, g_obstacles.obstacles.view(), g_obstacles.roam, x);
}

V physical(const S* normalized) {
  const auto& m = firmware_model::model;
  return V(m.position_mean[0] + m.position_scale[0] * normalized[0],
           m.position_mean[1] + m.position_scale[1] * normalized[1]);
}

S min_gamma(const V& x) {
  S g = S(30000);
  for (int i = 0; i < g_obstacles.obstacles.size(); ++i) {
    const S gi = roam::gamma_at(g_obstacles.obstacles[i], x);
    if (gi < g) g = gi;
  }
  return g;
}

void print_vectors(board::Line& line, const V& x, const V& v, std::uint32_t status) {
  line.text(" x ").hex(bits(x[0])).text(" ").hex(bits(x[1]));
  line.text(" v ").hex(bits(v[0])).text(" ").hex(bits(v[1]));
  line.text(" status ").hex(status).text("\n").write();
}

/// From the center of the region farthest from the attractor, at 1 kHz until within one unit.
bool rollout() {
  const auto& m = firmware_model::model;
  const V attractor = physical(m.attractor);
  int far = 0;
  S far_d = S(0);
  for (int k = 0; k < m.cluster_count; ++k) {
    const S d = (physical(m.centers + 2 * k) - attractor).norm();
    if (d > far_d) {
      far_d = d;
      far = k;
    }
  }
  V x = physical(m.centers + 2 * far);
  S closest = min_gamma(x);
  bool faulted = false;
  int step = 0;
  board::Line line;
  for (; step < kMaxSteps && (x - attractor).norm() > S(1); ++step) {
    const roam::Result<S, 2> r = control_step(x);
    if (board::divide(std::uint32_t(step), kPrintEvery).remainder == 0) {
      line.text("step ").integer(step);
      print_vectors(line, x, r.velocity, r.status);
    }
    if (!r.ok()) {  // a controller would command zero and stop here
      faulted = true;
      break;
    }
    x += kDt * r.velocity;  // the plant follows the command
    const S g = min_gamma(x);
    if (g < closest) closest = g;
  }
  const bool reached = !faulted && (x - attractor).norm() <= S(1) && closest > S(1);
  line.text("rollout reached=").integer(reached).text(" steps=").integer(step);
  line.text(" min_gamma=").thousandths(thousandths(closest));
  line.text(" final_distance=").thousandths(thousandths((x - attractor).norm())).text("\n").write();
  return reached;
}

/// Times, stack-measures and samples `evaluate` on a kGrid × kGrid grid of [lo, hi].
template <typename Evaluate>
void bench(const char* name, const V& lo, const V& hi, Evaluate evaluate) {
  board::StackMeter stack;
  std::uint64_t total_ticks = 0;
  std::uint32_t max_ticks = 0, max_stack = 0;
  board::Line line;
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      // Cell centers, in the scalar's own arithmetic (no double on the target).
      const V x(lo[0] + (hi[0] - lo[0]) * S(2 * i + 1) / S(2 * kGrid),
                lo[1] + (hi[1] - lo[1]) * S(2 * j + 1) / S(2 * kGrid));
      stack.paint();
      const std::uint32_t begin = board::InstructionCounter::now();
      const roam::Result<S, 2> r = evaluate(x);
      const std::uint32_t end = board::InstructionCounter::now();
      const std::uint32_t used = stack.used_bytes();
      const std::uint32_t ticks = board::InstructionCounter::ticks(begin, end);
      total_ticks += ticks;
      if (ticks > max_ticks) max_ticks = ticks;
      if (used > max_stack) max_stack = used;
      line.text("sample ").text(name);
      print_vectors(line, x, r.velocity, r.status);
    }
  }
  using board::InstructionCounter;
  line.text("bench ").text(name).text(" evaluations=").integer(kGrid * kGrid);
  line.text(" instructions_mean=").integer(std::int64_t(InstructionCounter::mean_instructions(total_ticks, kGrid * kGrid)));
  line.text(" instructions_max=").integer(std::int64_t(InstructionCounter::instructions(max_ticks)));
  line.text(" stack_bytes_max=").integer(max_stack).text("\n").write();
}

roam::Result<S, 2> learned_alone(const V& x) {
  const roam::LearnedSample<S, 2> l = roam::evaluate_learned(firmware_model::model, x);
  roam::Result<S, 2> r;
  r.velocity = l.velocity;
  r.status = l.status;
  return r;
}

// ---- the scalar's math primitives, one at a time ------------------------------------------
// Instructions per call of each building block of the evaluation, over kCalls spread inputs,
// less the cost of the same loop around an identity function. Inputs live in RAM, filled at
// run time, so that nothing folds to a constant. Each primitive is called through a function
// pointer, the identity too (the call's cost cancels): one loop in the image, not one per
// primitive.
constexpr int kCalls = 64;
S g_pa[kCalls], g_pb[kCalls];  // g_pa in [0.05, 50): sqrt, log; g_pb in [−1, 1): exp, sin, pow
volatile std::uint32_t g_primitive_sink = 0;
using Primitive = S (*)(S, S);

[[gnu::noinline]] std::uint32_t primitive_ticks(Primitive f) {
  const std::uint32_t begin = board::InstructionCounter::now();
  for (int i = 0; i < kCalls; ++i) g_primitive_sink = bits(f(g_pa[i], g_pb[i]));
  const std::uint32_t end = board::InstructionCounter::now();
  return board::InstructionCounter::ticks(begin, end);
}

[[gnu::noinline]] void bench_primitive(const char* name, std::uint32_t loop_ticks, Primitive f) {
  const std::uint32_t ticks = primitive_ticks(f);
  const std::uint32_t net = ticks > loop_ticks ? ticks - loop_ticks : 0;
  board::Line line;
  line.text("bench primitive name=").text(name).text(" calls=").integer(kCalls);
  line.text(" instructions_mean=").integer(std::int64_t(board::InstructionCounter::mean_instructions(net, kCalls)));
  line.text("\n").write();
}

void bench_primitives() {
  for (int i = 0; i < kCalls; ++i) {
    g_pa[i] = S(0.05) + S(i) * S(0.78);
    g_pb[i] = S(i) * S(1.0 / 32) - S(1);
  }
  const std::uint32_t loop = primitive_ticks([](S a, S) { return a; });
  bench_primitive("mul", loop, [](S a, S b) { return a * b; });
  bench_primitive("div", loop, [](S a, S b) { return b / a; });
  bench_primitive("sqrt", loop, [](S a, S) { return roam::math::sqrt(a); });
  bench_primitive("exp", loop, [](S, S b) { return roam::math::exp(b); });
  bench_primitive("log", loop, [](S a, S) { return roam::math::log(a); });
  bench_primitive("pow", loop, [](S a, S b) { return roam::math::pow(a, b); });
  bench_primitive("sin", loop, [](S, S b) { return roam::math::sin(b); });
  bench_primitive("atan2", loop, [](S a, S b) { return roam::math::atan2(b, a); });
  bench_primitive("norm2", loop, [](S a, S b) { return roam::math::norm(V(a, b)); });
  bench_primitive("unit2", loop, [](S a, S b) {
    const V v(b, a * S(0.01));
    return roam::math::unit(v, roam::math::norm(v))[0];
  });
}

}  // namespace

int firmware_main() {
  board::InstructionCounter::start();
  roam::reset_fixed_point_overflows();
  if (!roam::load_scene(firmware_obstacles::scene, &g_obstacles) || !roam::load_scene(firmware_ellipse::scene, &g_ellipse) ||
      !roam::model_is_valid(firmware_model::model)) {
    board::Line().text("roam-firmware: the exported tables do not load\n").write();
    return 2;
  }
  board::Line line;
  line.text("roam-firmware board=").text(ROAM_FIRMWARE_BOARD).text(" scalar=").text(kScalarName);
  line.text(" clusters=").integer(firmware_model::kClusters).text(" support_vectors=").integer(firmware_model::kSupportVectors);
  line.text(" table_bytes=").integer(std::int64_t(firmware_model::kTableBytes));
  line.text(" obstacles=").integer(g_obstacles.obstacles.size()).text("\n").write();

  const bool reached = rollout();

  // One ellipse: a box three semi-axes around it, free space and obstacle alike.
  const auto& e = g_ellipse.obstacles[0];
  const S reach = S(3) * (e.semi_axes[0] > e.semi_axes[1] ? e.semi_axes[0] : e.semi_axes[1]);
  bench("ellipse", e.center - V(reach, reach), e.center + V(reach, reach),
        [](const V& x) { return roam::evaluate(g_ellipse, x); });
  const V lo(firmware_model::kRegionMin[0], firmware_model::kRegionMin[1]);
  const V hi(firmware_model::kRegionMax[0], firmware_model::kRegionMax[1]);
  bench("learned", lo, hi, learned_alone);
  bench("learned_obstacles", lo, hi, control_step);

  const bool arm_reached = arm_bench::run(g_obstacles);
  if constexpr (kFixed) bench_primitives();  // float's: a few FPU instructions each (not worth the M4F's text)

  const int status = reached && arm_reached ? 0 : 1;
  line.text("done status=").integer(status).text(" fixed_point_overflows=").integer(roam::fixed_point_overflows());
  line.text("\n").write();
  return status;
}
