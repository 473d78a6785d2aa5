// The arm workload of the firmware: a planar 3-link arm whose tool follows the learned model
// with its two obstacles (arm_workload.hpp, shared with the host check), one roam::arm_step per
// 1 kHz cycle. Rolled out from the model rollout's start to the attractor, then timed at 100
// configurations spread over that rollout — the whole cycle and, separately, its parts.
//
// Output lines (hex numbers are the scalar's raw bits; the host recomputes every one):
//   arm I q <q0> <q1> <q2> qdot <d0> <d1> <d2> status <s> goal <0|1>   every 25th cycle, the last
//   arm_rollout reached=0|1 steps=I min_clearance=<mm> final_distance=<mm>
//   arm_sample q <q0> <q1> <q2> qdot <d0> <d1> <d2> status <s> goal <0|1>   each timed cycle
//   bench arm|arm_fk|arm_field|arm_dls|arm_links evaluations=100 instructions_mean=… …
#include "arm_bench.hpp"

#include <cstdint>

#include "arm_workload.hpp"
#include "console.hpp"
#include "instruction_counter.hpp"
#include "scalar_text.hpp"
#include "stack_meter.hpp"

namespace arm_bench {
namespace {

using firmware::bits;
using firmware::thousandths;
using Q = arm_workload::Q<S>;
using V2 = arm_workload::V2<S>;

constexpr int kMaxSteps = 30000;  // 30 s of motion at the most
constexpr int kPrintEvery = 25;
constexpr int kSamples = 100;     // configurations the workload is timed at
constexpr int kKept = 256;        // rollout configurations kept to choose them from

arm_workload::Arm<S, 2> g_arm;
const roam::RoamParams<S>* g_roam = nullptr;
Q g_kept[kKept];
int g_kept_count = 0;

// Keeps the parts timed for their cost alone from being optimized away.
volatile std::uint32_t g_sink = 0;

/// Instructions (SysTick under -icount) and stack (painting) of one workload, over its
/// evaluations — main.cpp's bench() for any callable and result.
class Figures {
 public:
  template <typename Evaluate>
  auto measure(Evaluate&& evaluate) {
    stack_.paint();
    const std::uint32_t begin = board::InstructionCounter::now();
    const auto r = evaluate();
    const std::uint32_t end = board::InstructionCounter::now();
    const std::uint32_t used = stack_.used_bytes();
    const std::uint32_t ticks = board::InstructionCounter::ticks(begin, end);
    total_ticks_ += ticks;
    if (ticks > max_ticks_) max_ticks_ = ticks;
    if (used > max_stack_) max_stack_ = used;
    ++count_;
    return r;
  }
  void print(const char* name) const {
    using board::InstructionCounter;
    board::Line line;
    line.text("bench ").text(name).text(" evaluations=").integer(count_);
    line.text(" instructions_mean=").integer(
        std::int64_t(InstructionCounter::mean_instructions(total_ticks_, std::uint32_t(count_))));
    line.text(" instructions_max=").integer(std::int64_t(InstructionCounter::instructions(max_ticks_)));
    line.text(" stack_bytes_max=").integer(max_stack_).text("\n").write();
  }

 private:
  board::StackMeter stack_;
  std::uint64_t total_ticks_ = 0;
  std::uint32_t max_ticks_ = 0, max_stack_ = 0;
  int count_ = 0;
};

roam::ArmStep<S, 2, 3> cycle(const Q& q) { return arm_workload::step(g_arm, firmware_model::model, *g_roam, q); }

void print(board::Line& line, const Q& q, const roam::ArmStep<S, 2, 3>& r) {
  line.text(" q ").hex(bits(q[0])).text(" ").hex(bits(q[1])).text(" ").hex(bits(q[2]));
  line.text(" qdot ").hex(bits(r.qdot[0])).text(" ").hex(bits(r.qdot[1])).text(" ").hex(bits(r.qdot[2]));
  line.text(" status ").hex(r.status).text(" goal ").integer(r.goal).text("\n").write();
}

/// Keeps every stride-th configuration; when full, every other one and twice the stride, so
/// that the kept ones span the whole rollout however long it is.
void keep(int step, const Q& q) {
  static int stride = 4;  // a power of two
  if ((step & (stride - 1)) != 0) return;
  if (g_kept_count == kKept) {
    for (int i = 0; i < kKept / 2; ++i) g_kept[i] = g_kept[2 * i];
    g_kept_count = kKept / 2;
    stride *= 2;
    if ((step & (stride - 1)) != 0) return;
  }
  g_kept[g_kept_count++] = q;
}

/// From the inverse kinematics of `start` (from an elbow-up seed) until the tool is within one
/// model unit of the attractor; the joints follow the commanded velocities exactly
/// (q += dt · q̇), as drives in velocity mode would.
bool rollout(const V2& start) {
  Q q;
  roam::inverse_kinematics(g_arm.chain, arm_workload::to_arm(start), arm_workload::ik_seed<S>(), g_arm.config.dls, 200, &q);
  const S dt = arm_workload::period_s<S>();
  S closest = S(30000);
  bool goal = false;
  int step = 0;
  board::Line line;
  for (; step < kMaxSteps; ++step) {
    const roam::ArmStep<S, 2, 3> r = cycle(q);
    if (board::divide(std::uint32_t(step), kPrintEvery).remainder == 0 || r.goal || !r.ok()) {
      line.text("arm ").integer(step);
      print(line, q, r);
    }
    if (r.goal) {
      goal = true;
      break;
    }
    if (!r.ok()) break;  // a controller would command zero and latch the fault here
    if (r.clearance < closest) closest = r.clearance;
    keep(step, q);
    q += dt * r.qdot;
  }
  const S left = (roam::tool_position(g_arm.chain, q) - g_arm.config.attractor).norm();
  line.text("arm_rollout reached=").integer(goal).text(" steps=").integer(step);
  line.text(" min_clearance=").thousandths(thousandths(S(1000) * closest));
  line.text(" final_distance=").thousandths(thousandths(S(1000) * left)).text("\n").write();
  return goal && closest > S(0);
}

/// arm_step at kSamples configurations spread over the rollout, printed for the host; and its
/// parts on their own at the same configurations: FK, the field at the tool, DLS, the link check
/// now (its least clearance) and the look-ahead one (where the joint velocities lead: only
/// whether a link would touch, FK at the look-ahead configuration included).
void bench() {
  Figures whole, fk, field, dls, links, ahead;
  board::Line line;
  const int n = g_kept_count;
  for (int i = 0; i < kSamples && n > 0; ++i) {
    const Q q = g_kept[board::divide(std::uint32_t(i * n), kSamples).quotient];
    const roam::ArmStep<S, 2, 3> r = whole.measure([&] { return cycle(q); });
    line.text("arm_sample");
    print(line, q, r);
    const V2 tool = fk.measure([&] { return roam::tool_position(g_arm.chain, q); });
    const roam::Result<S, 2> v =
        field.measure([&] { return arm_workload::field(g_arm, firmware_model::model, *g_roam, tool); });
    Q qdot;
    const roam::DlsInfo<S> d =
        dls.measure([&] { return roam::joint_velocities(g_arm.chain, q, v.velocity, g_arm.config.dls, &qdot); });
    const S c = links.measure([&] { return roam::link_clearance(g_arm.chain, q, g_arm.obstacles.view()); });
    const Q q_ahead = q + qdot * g_arm.config.lookahead_s;
    const S c_ahead = ahead.measure([&] {
      return roam::link_clearance_or_bound(g_arm.chain, roam::chain_frames(g_arm.chain, q_ahead), g_arm.obstacles.view());
    });
    g_sink = g_sink ^ bits(tool[0]) ^ bits(v.velocity[1]) ^ bits(qdot[2]) ^ d.status ^ bits(c) ^ bits(c_ahead);
  }
  whole.print("arm");
  fk.print("arm_fk");
  field.print("arm_field");
  dls.print("arm_dls");
  links.print("arm_links");
  ahead.print("arm_links_ahead");
}

}  // namespace

bool run(const roam::Scene<S, 2, 2>& obstacles) {
  const auto& m = firmware_model::model;
  g_roam = &obstacles.roam;
  arm_workload::make_arm(obstacles.obstacles, arm_workload::physical(m, m.attractor), &g_arm);
  const bool reached = rollout(arm_workload::farthest_center(m));
  bench();
  return reached;
}

}  // namespace arm_bench
