// No safety frame is lost, and sustained send refusal latches (issue 14 items 2 and 3).
//
// Every check is made at the transport's output: what the sniffer endpoint of the loopback
// bus received (what reached the wire), decoded with the codecs, never what send() was asked.
//  - a transport accepting only N frames per cycle (a wrapper around the host endpoint): on a
//    stop, and on a fault, every drive gets its zero and its disable, for both protocols,
//    1..3 drives and several N, and the drives confirm the stop (stop_status());
//  - every drive's zero goes out before any drive's disable;
//  - a transport refusing every send: tx-failure latches after tx_failure_limit refusals or
//    setpoint_timeout_us without an accepted frame, whichever first, and holds when sends
//    are accepted again; occasional refusals (congestion) do not latch;
//  - error-passive for longer than setpoint_timeout_us latches error-passive;
//  - a stop the drives never confirm ends as not_confirmed after stop_timeout_us, at once when
//    the interface is down; after a bus-off the recovered bus carries the resent stop;
//  - the burst constants roam stream sizes the socket's send buffer from
//    (OdriveDrive/Cia402Drive/CanopenMaster::kMaxBurstFrames) bound what one cycle sends:
//    arming, streaming, a stop, a fault, a re-arm.
#include <doctest/doctest.h>

#include <linux/can.h>
#include <linux/can/error.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rig.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/linux/socketcan_transport.hpp"
#include "roam/port/streamer.hpp"

using namespace roam::port;

namespace {

/// The host's transport: the loopback endpoint behind a budget of frames per cycle (refused
/// beyond it, as a full queue: would_block, counted in tx_dropped/tx_enobufs), optionally
/// refusing everything, optionally reporting a forced bus state.
class BudgetTransport final : public Transport {
 public:
  explicit BudgetTransport(Transport& inner) : inner_(inner) {}
  TxStatus send(const CanFrame& f) override {
    if (refuse_all || (budget >= 0 && used_ >= budget)) {
      ++refused_;
      return TxStatus::would_block;
    }
    ++used_;
    return inner_.send(f);
  }
  RxStatus receive(CanFrame* out, std::int32_t timeout_us) override { return inner_.receive(out, timeout_us); }
  BusState state() const override { return forced_state ? forced : inner_.state(); }
  const TransportCounters& counters() const override {
    merged_ = inner_.counters();
    merged_.tx_dropped += refused_;
    merged_.tx_enobufs += refused_;
    return merged_;
  }
  void new_cycle() { used_ = 0; }
  int used() const { return used_; }  ///< frames accepted this cycle

  int budget = -1;  ///< frames accepted per cycle; -1: no limit
  bool refuse_all = false;
  bool forced_state = false;
  BusState forced = BusState::error_active;

 private:
  Transport& inner_;
  int used_ = 0;
  std::uint64_t refused_ = 0;
  mutable TransportCounters merged_;
};

/// f(x) = -(x - a): moves every axis towards a far attractor (never reached here).
template <int K>
struct PullField {
  bool nan = false;
  bool operator()(const double* x, double* v) const {
    for (int k = 0; k < K; ++k) v[k] = nan ? std::nan("") : -(x[k] - 100.0);
    return true;
  }
};

template <int K>
StreamerConfig<K> stream_config() {
  StreamerConfig<K> c;
  c.period_us = 2000;
  for (int k = 0; k < K; ++k) {
    c.turns_per_unit[k] = 0.1;
    c.attractor[k] = 100.0;
  }
  c.max_vel_turns_per_s = 2.0;
  c.max_accel_turns_per_s2 = 50.0;
  c.goal_tolerance_units = 0.0;  // never stop at the goal
  return c;
}

// What reached the wire for one drive, from a log index on.
struct WireStop {
  bool zero = false;     // a zero setpoint
  bool disable = false;  // ODrive IDLE; CiA 402 quick stop / disable / shutdown / NMT pre-op
  bool nonzero = false;  // a non-zero setpoint
  std::int64_t first_zero = -1, first_disable = -1;
};

// ---- ODrive: K axes, nodes 0..K-1 ---------------------------------------------------------

template <int K>
struct OdriveRun {
  static constexpr const char* kName = "odrive";
  rig::Bench b;
  BudgetTransport host{b.bus.endpoint(0)};
  OdriveSim<K> sim;
  std::vector<std::unique_ptr<OdriveDrive>> owned;
  VelocityDrive* drives[K] = {};
  PullField<K> field;
  std::unique_ptr<Streamer<K, PullField<K>>> s;

  /// current_limit_a > 0: arm() sends Set_Limits too (the largest arm burst).
  explicit OdriveRun(const StreamerConfig<K>& c = stream_config<K>(), float current_limit_a = 0.f) {
    for (int k = 0; k < K; ++k) {
      sim.axis(k).configure(rig::sim_config(std::uint8_t(k), 0.0));
      OdriveDriveConfig dc = rig::drive_config(std::uint8_t(k));
      if (current_limit_a > 0.f) {
        dc.current_limit_a = current_limit_a;
        dc.vel_limit_turns_per_s = 3.f;
      }
      owned.push_back(std::make_unique<OdriveDrive>(host, dc));
      drives[k] = owned.back().get();
    }
    s = std::make_unique<Streamer<K, PullField<K>>>(host, drives, field, c);
  }
  void sim_tick(std::int64_t dt) {
    b.clock.advance_us(dt);
    host.new_cycle();
    sim.poll(b.bus.endpoint(1), b.now());
  }
  WireStop wire(int k, std::size_t from) const {
    WireStop w;
    for (std::size_t i = from; i < b.log.size(); ++i) {
      const CanFrame& f = b.log[i];
      if (odrive::node_of(f.id) != k) continue;
      const std::uint8_t cmd = odrive::command_of(f.id);
      if (cmd == odrive::kSetInputVel) {
        const float v = rig::input_vel_of(f);
        if (v == 0.f) {
          w.zero = true;
          if (w.first_zero < 0) w.first_zero = std::int64_t(i);
        } else {
          w.nonzero = true;
        }
      } else if (cmd == odrive::kSetAxisState) {
        std::uint32_t st = 0;
        if (odrive::decode_set_axis_state(f, &st) == odrive::Decode::ok && st == odrive::kStateIdle) {
          w.disable = true;
          if (w.first_disable < 0) w.first_disable = std::int64_t(i);
        }
      }
    }
    return w;
  }
  bool drive_stopped(int k) const { return sim.axis(k).state() == odrive::kStateIdle; }
};

// ---- CiA 402: K drives, nodes 2..K+1 ------------------------------------------------------

template <int K>
struct Cia402Run {
  static constexpr const char* kName = "cia402";
  rig::Bench b;
  BudgetTransport host{b.bus.endpoint(0)};
  CanopenMaster master{host, CanopenMasterConfig{}};
  Cia402Sim sim[K];
  std::vector<std::unique_ptr<Cia402Drive>> owned;
  VelocityDrive* drives[K] = {};
  PullField<K> field;
  std::unique_ptr<Streamer<K, PullField<K>>> s;

  explicit Cia402Run(const StreamerConfig<K>& c = stream_config<K>()) {
    for (int k = 0; k < K; ++k) {
      sim[k].configure(rig::cia402_sim_config(std::uint8_t(2 + k), 0.0));
      owned.push_back(std::make_unique<Cia402Drive>(host, master, rig::cia402_drive_config(std::uint8_t(2 + k))));
      drives[k] = owned.back().get();
    }
    s = std::make_unique<Streamer<K, PullField<K>>>(host, drives, field, c);
    sim_tick(1000);  // boot-up messages
  }
  void sim_tick(std::int64_t dt) {
    b.clock.advance_us(dt);
    host.new_cycle();
    sim::poll_nodes(b.bus.endpoint(1), sim, K, b.now());
  }
  WireStop wire(int k, std::size_t from) const {
    WireStop w;
    const std::uint8_t node = std::uint8_t(2 + k);
    for (std::size_t i = from; i < b.log.size(); ++i) {
      const CanFrame& f = b.log[i];
      bool disable = false;
      if (f.id == canopen::kCobRpdo2 + node) {
        canopen::Rpdo2 p;
        if (canopen::decode_rpdo2(f, &p) != canopen::Decode::ok) continue;
        if (p.target_velocity == 0) {
          w.zero = true;
          if (w.first_zero < 0) w.first_zero = std::int64_t(i);
        } else {
          w.nonzero = true;
        }
      } else if (f.id == canopen::kCobRpdo1 + node) {
        canopen::Rpdo1 p;
        disable = canopen::decode_rpdo1(f, &p) == canopen::Decode::ok &&
                  (p.controlword == cia402::kCwQuickStop || p.controlword == cia402::kCwDisableOperation ||
                   p.controlword == cia402::kCwShutdown);
      } else if (f.id == canopen::kCobNmt) {
        std::uint8_t cs = 0, n = 0;
        disable = canopen::decode_nmt(f, &cs, &n) == canopen::Decode::ok && n == node &&
                  cs == canopen::kNmtPreOperational;
      }
      if (disable) {
        w.disable = true;
        if (w.first_disable < 0) w.first_disable = std::int64_t(i);
      }
    }
    return w;
  }
  bool drive_stopped(int k) const {
    return sim[k].nmt_state() != canopen::kNmtOperational ||
           sim[k].state() != cia402::State::operation_enabled;
  }
};

/// Arms and streams (no budget) until running for `run_cycles`.
template <class R>
void run_until_moving(R& r, int run_cycles = 100) {
  REQUIRE(r.s->start(r.b.now()));
  int running = 0;
  for (int i = 0; i < 2000 && running < run_cycles; ++i) {
    r.sim_tick(2000);
    r.s->step(r.b.now());
    r.b.sniff();
    if (r.s->phase() == StreamPhase::running) ++running;
  }
  REQUIRE(r.s->phase() == StreamPhase::running);
}

/// After a stop or fault, the steps go on with the budget until the stop settles (bounded).
template <class R>
void settle_with_budget(R& r, int max_cycles = 1000) {
  for (int i = 0; i < max_cycles; ++i) {
    r.sim_tick(2000);
    r.s->step(r.b.now());
    r.b.sniff();
    if (r.s->stop_status() != StopStatus::pending) break;
  }
}

template <class R>
void check_every_drive_stopped(R& r, std::size_t from, int drives, int budget) {
  for (int k = 0; k < drives; ++k) {
    CAPTURE(k);
    const WireStop w = r.wire(k, from);
    CHECK(w.zero);
    CHECK(w.disable);
    CHECK_FALSE(w.nonzero);
    CHECK(r.drive_stopped(k));
  }
  CHECK(r.s->stop_status() == StopStatus::confirmed);
  CHECK(r.s->stops_confirmed() == drives);
  (void)budget;
}

template <template <int> class Run, int K>
void budget_case(int budget, bool fault) {
  CAPTURE(Run<K>::kName);
  CAPTURE(K);
  CAPTURE(budget);
  CAPTURE(fault);
  Run<K> r;
  run_until_moving(r);
  r.host.budget = budget;
  r.sim_tick(2000);
  std::size_t from = r.b.log.size();
  if (fault) {
    r.field.nan = true;  // latches non-finite: the fault stop (zero, quick stop / idle)
    r.s->step(r.b.now());
    REQUIRE(r.s->phase() == StreamPhase::faulted);
  } else {
    r.s->step(r.b.now());  // its setpoints (as far as the budget goes)
    r.b.sniff();
    from = r.b.log.size();
    r.s->stop(r.b.now(), StopReason::stop_requested);  // as run() does after a step
  }
  r.b.sniff();
  settle_with_budget(r);
  check_every_drive_stopped(r, from, K, budget);
}

template <template <int> class Run>
void budget_cases(std::initializer_list<int> budgets) {
  for (int n : budgets) {
    for (bool fault : {false, true}) {
      budget_case<Run, 1>(n, fault);
      budget_case<Run, 2>(n, fault);
      budget_case<Run, 3>(n, fault);
    }
  }
}

}  // namespace

TEST_CASE("a transport taking N frames per cycle: every drive's stop reaches the wire (ODrive)") {
  budget_cases<OdriveRun>({1, 2, 3, 5});
}

TEST_CASE("a transport taking N frames per cycle: every drive's stop reaches the wire (CiA 402)") {
  budget_cases<Cia402Run>({1, 2, 3, 5});
}

/// Every drive's zero reached the wire before any drive's disable, since log index `from`.
template <typename R>
void check_zeros_before_disables(const R& r, std::size_t from, int drives) {
  std::int64_t last_zero = -1, first_disable = INT64_MAX;
  for (int k = 0; k < drives; ++k) {
    const WireStop w = r.wire(k, from);
    REQUIRE(w.zero);
    REQUIRE(w.disable);
    last_zero = std::max(last_zero, w.first_zero);
    first_disable = std::min(first_disable, w.first_disable);
  }
  CHECK(last_zero < first_disable);
}

TEST_CASE("a stop sends every drive's zero before any drive's disable (both protocols)") {
  {  // a requested stop
    OdriveRun<3> r;
    run_until_moving(r);
    const std::size_t from = r.b.log.size();
    r.s->stop(r.b.now(), StopReason::stop_requested);
    r.b.sniff();
    check_zeros_before_disables(r, from, 3);
  }
  {  // a fault (a non-finite field value)
    Cia402Run<3> r;
    run_until_moving(r);
    const std::size_t from = r.b.log.size();
    r.sim_tick(2000);
    r.field.nan = true;
    r.s->step(r.b.now());
    r.b.sniff();
    check_zeros_before_disables(r, from, 3);
  }
}

TEST_CASE("sends refused for 1 s: tx-failure latches within the refusal limit and holds") {
  StreamerConfig<2> c = stream_config<2>();
  c.tx_failure_limit = 64;  // 2 axes: 32 cycles = 64 ms, before the 100 ms setpoint timeout
  OdriveRun<2> r(c);
  run_until_moving(r);
  r.host.refuse_all = true;
  const std::int64_t t_refuse = r.b.now();
  std::int64_t t_latch = -1;
  for (int i = 0; i < 500; ++i) {  // 1 s
    r.sim_tick(2000);
    r.s->step(r.b.now());
    r.b.sniff();
    if (t_latch < 0 && (r.s->faults() & kDriveFaultTx)) t_latch = r.b.now();
  }
  REQUIRE(t_latch > 0);
  // 32 cycles of 2 refused setpoints, seen at the start of the next step.
  CHECK(t_latch - t_refuse >= 31 * 2000);
  CHECK(t_latch - t_refuse <= 34 * 2000);
  CHECK(r.s->phase() == StreamPhase::faulted);
  char names[128];
  CHECK(std::string(drive_fault_names(r.s->faults(), names, int(sizeof names))).find("tx-failure") !=
        std::string::npos);
  // The link comes back: the latch holds, nothing but the stop reaches the wire.
  r.host.refuse_all = false;
  const std::size_t back = r.b.log.size();
  for (int i = 0; i < 200; ++i) {
    r.sim_tick(2000);
    r.s->step(r.b.now());
    r.b.sniff();
  }
  CHECK(r.s->phase() == StreamPhase::faulted);
  CHECK((r.s->faults() & kDriveFaultTx) != 0);
  CHECK_FALSE(r.s->start(r.b.now()));
  for (int k = 0; k < 2; ++k) CHECK_FALSE(r.wire(k, back).nonzero);
  // The stop could not go out, but the drives' own watchdogs idled them: their heartbeats say
  // IDLE after the stop began, which confirms it.
  CHECK(r.s->stop_status() == StopStatus::confirmed);
  for (int k = 0; k < 2; ++k) CHECK(r.drive_stopped(k));
}

TEST_CASE("sends refused: tx-failure after setpoint_timeout_us without an accepted frame") {
  StreamerConfig<2> c = stream_config<2>();
  c.tx_failure_limit = 1'000'000;  // the time criterion alone
  OdriveRun<2> r(c);
  run_until_moving(r);
  r.host.refuse_all = true;
  const std::int64_t t_refuse = r.b.now();
  std::int64_t t_latch = -1;
  for (int i = 0; i < 200 && t_latch < 0; ++i) {
    r.sim_tick(2000);
    r.s->step(r.b.now());
    if (r.s->faults() & kDriveFaultTx) t_latch = r.b.now();
  }
  REQUIRE(t_latch > 0);
  CHECK(t_latch - t_refuse > c.setpoint_timeout_us);
  CHECK(t_latch - t_refuse <= c.setpoint_timeout_us + 2 * c.period_us);
}

TEST_CASE("sends refused: tx-failure after tx_failure_limit refusals in a row (CiA 402)") {
  StreamerConfig<2> c = stream_config<2>();
  c.tx_failure_limit = 10;
  c.setpoint_timeout_us = 10'000'000;  // the count alone
  Cia402Run<2> r(c);
  run_until_moving(r);
  r.host.refuse_all = true;
  int cycles = 0;
  for (; cycles < 100 && !(r.s->faults() & kDriveFaultTx); ++cycles) {
    r.sim_tick(2000);
    r.s->step(r.b.now());
  }
  // 3 refused frames per cycle (SYNC, two RPDO2): the 4th cycle's step sees 10 (9 after 3).
  CHECK(cycles >= 4);
  CHECK(cycles <= 5);
}

TEST_CASE("congestion (one frame per cycle refused) drops setpoints without latching") {
  OdriveRun<2> r;
  run_until_moving(r);
  const std::uint64_t dropped0 = r.host.counters().tx_dropped;
  for (int i = 0; i < 500; ++i) {
    r.host.budget = i % 2 ? 1 : 2;  // every other cycle, one of the two setpoints is refused
    r.sim_tick(2000);
    r.s->step(r.b.now());
  }
  CHECK(r.s->phase() == StreamPhase::running);
  CHECK(r.s->faults() == 0);
  CHECK(r.host.counters().tx_dropped - dropped0 == 250);
}

TEST_CASE("error-passive longer than setpoint_timeout_us latches error-passive; shorter does not") {
  OdriveRun<2> r;
  run_until_moving(r);
  r.host.forced_state = true;
  r.host.forced = BusState::error_passive;
  for (int i = 0; i < 40; ++i) {  // 80 ms
    r.sim_tick(2000);
    r.s->step(r.b.now());
  }
  CHECK(r.s->phase() == StreamPhase::running);
  r.host.forced = BusState::error_active;
  r.sim_tick(2000);
  r.s->step(r.b.now());
  r.host.forced = BusState::error_passive;
  const std::int64_t t0 = r.b.now() + 2000;
  std::int64_t t_latch = -1;
  for (int i = 0; i < 100 && t_latch < 0; ++i) {
    r.sim_tick(2000);
    r.s->step(r.b.now());
    if (r.s->faults() & kDriveFaultErrorPassive) t_latch = r.b.now();
  }
  REQUIRE(t_latch > 0);
  CHECK(t_latch - t0 > 100'000);
  CHECK(t_latch - t0 <= 104'000);
  CHECK(r.s->phase() == StreamPhase::faulted);
  char names[128];
  CHECK(std::string(drive_fault_names(r.s->faults(), names, int(sizeof names))) == "error-passive");
}

TEST_CASE("a stop no drive confirms ends not_confirmed after stop_timeout_us (await_stop())") {
  OdriveRun<2> r;
  run_until_moving(r);
  for (int k = 0; k < 2; ++k) r.sim.axis(k).set_heartbeats(false);
  std::atomic<bool> stop{true};
  r.s->run(r.b.clock, &stop, 0);
  const std::int64_t t0 = r.b.now();
  CHECK(r.s->stop_status() == StopStatus::pending);
  CHECK(r.s->await_stop(r.b.clock) == StopStatus::not_confirmed);
  CHECK(r.s->stop_status() == StopStatus::not_confirmed);
  CHECK(r.s->stops_confirmed() == 0);
  const std::int64_t waited = r.b.now() - t0;
  const std::int64_t timeout = stream_config<2>().stop_timeout_us;
  CHECK(waited >= timeout);
  CHECK(waited <= timeout + 2 * 2000);
  char text[32];
  std::snprintf(text, sizeof text, "%s", stop_status_name(r.s->stop_status()));
  CHECK(std::string(text) == "NOT confirmed");
}

TEST_CASE("interface down: await_stop() ends at once, not_confirmed; after a bus-off it waits and the resent stop gets through") {
  struct SimClock final : Clock {
    OdriveRun<2>* r = nullptr;
    std::int64_t recover_at_us = -1;  // the bus recovers (bus-off) at this time
    std::int64_t now_us() const override { return r->b.now(); }
    bool sleep_until_us(std::int64_t t) override {
      if (t > r->b.now()) r->sim_tick(t - r->b.now());
      if (recover_at_us >= 0 && r->b.now() >= recover_at_us) r->b.bus.recover(0);
      r->b.sniff();
      return true;
    }
  };
  SUBCASE("interface down (ip link set ... down): nothing can reach a drive, no wait") {
    OdriveRun<2> r;
    run_until_moving(r);
    SimClock clock;
    clock.r = &r;
    r.b.bus.set_down(0);
    std::atomic<bool> stop{true};
    r.s->run(clock, &stop, 0);
    const std::int64_t t0 = r.b.now();
    CHECK(r.s->await_stop(clock) == StopStatus::not_confirmed);
    CHECK(r.b.now() - t0 <= 2 * 2000);  // one settle step, not stop_timeout_us
    CHECK(r.s->stops_confirmed() == 0);
  }
  SUBCASE("bus-off, recovered 100 ms later: the stop goes out again and is confirmed") {
    OdriveRun<2> r;
    run_until_moving(r);
    SimClock clock;
    clock.r = &r;
    const std::size_t from = r.b.log.size();
    r.b.bus.set_bus_off(0);
    clock.recover_at_us = r.b.now() + 100'000;
    std::atomic<bool> stop{true};
    r.s->run(clock, &stop, 0);
    CHECK(r.s->await_stop(clock) == StopStatus::confirmed);
    CHECK(r.s->stops_confirmed() == 2);
    for (int k = 0; k < 2; ++k) {
      const WireStop w = r.wire(k, from);
      CHECK(w.zero);
      CHECK(w.disable);
      CHECK_FALSE(w.nonzero);
      CHECK(r.drive_stopped(k));
    }
  }
}

TEST_CASE("CiA 402: a stop during the first SDO configuration (never started) is confirmed at once") {
  Cia402Run<2> r;
  REQUIRE(r.s->start(r.b.now()));
  for (int i = 0; i < 3; ++i) {  // a few writes acknowledged, far from all of them
    r.sim_tick(2000);
    r.s->step(r.b.now());
    r.b.sniff();
  }
  for (int k = 0; k < 2; ++k) {
    REQUIRE(r.owned[std::size_t(k)]->feedback(r.b.now()).state == DriveState::arming);
    REQUIRE_FALSE(r.owned[std::size_t(k)]->nmt_started());
  }
  r.s->stop(r.b.now(), StopReason::stop_requested);
  // The drives stayed pre-operational (no PDO acted on) and produce no heartbeat yet: nothing
  // could confirm later, and nothing is left to confirm.
  CHECK(r.s->stop_status() == StopStatus::confirmed);
  CHECK(r.s->await_stop(r.b.clock) == StopStatus::confirmed);
  CHECK(r.s->stops_confirmed() == 2);
  for (int k = 0; k < 2; ++k) CHECK(r.sim[k].nmt_state() != canopen::kNmtOperational);
}

TEST_CASE("run() then await_stop(): a clean stop is confirmed by every drive's heartbeat") {
  OdriveRun<2> r;
  run_until_moving(r);
  struct SimClock final : Clock {
    OdriveRun<2>* r = nullptr;
    std::int64_t now_us() const override { return r->b.now(); }
    bool sleep_until_us(std::int64_t t) override {
      if (t > r->b.now()) r->sim_tick(t - r->b.now());
      r->b.sniff();
      return true;
    }
  } clock;
  clock.r = &r;
  std::atomic<bool> stop{true};
  r.s->run(clock, &stop, 0);
  CHECK(r.s->await_stop(clock) == StopStatus::confirmed);
  CHECK(r.s->stops_confirmed() == 2);
  for (int k = 0; k < 2; ++k) CHECK(r.drive_stopped(k));
}

TEST_CASE("Linux error frames: TX timeout counted") {
  BusState st = BusState::error_active;
  TransportCounters c;
  std::uint8_t data[8] = {};
  apply_error_frame(CAN_ERR_TX_TIMEOUT, data, 8, &st, &c);
  CHECK(c.tx_timeouts == 1);
  data[1] = CAN_ERR_CRTL_TX_OVERFLOW;
  apply_error_frame(CAN_ERR_CRTL, data, 8, &st, &c);
  CHECK(c.controller_overflows == 1);
  CHECK(st == BusState::error_active);
}

namespace {
/// Frames the host sent in each cycle (between two sim ticks), through start() with its first
/// step() (as run() does), streaming, a stop in the cycle of a step, its settling, a re-arm
/// and a fault; the largest.
template <class R>
int max_frames_per_cycle(R& r) {
  int worst = 0;
  const auto cycle = [&](bool start, bool stop) {
    r.sim_tick(2000);
    if (start) REQUIRE(r.s->start(r.b.now()));
    r.s->step(r.b.now());
    if (stop) r.s->stop(r.b.now(), StopReason::stop_requested);
    r.b.sniff();
    worst = std::max(worst, r.host.used());
  };
  for (int round = 0; round < 2; ++round) {
    cycle(true, false);
    for (int i = 0; i < 2000 && r.s->phase() != StreamPhase::running; ++i) cycle(false, false);
    REQUIRE(r.s->phase() == StreamPhase::running);
    for (int i = 0; i < 50; ++i) cycle(false, false);
    if (round == 0) {
      cycle(false, true);
    } else {
      r.field.nan = true;  // the fault stop
      cycle(false, false);
      REQUIRE(r.s->phase() == StreamPhase::faulted);
    }
    for (int i = 0; i < 500 && r.s->stop_status() == StopStatus::pending; ++i) cycle(false, false);
    REQUIRE(r.s->stop_status() == StopStatus::confirmed);
    for (int i = 0; i < 20; ++i) cycle(false, false);
  }
  return worst;
}
}  // namespace

TEST_CASE("the burst constants bound what one cycle sends (send-buffer sizing, both protocols)") {
  {
    OdriveRun<3> r(stream_config<3>(), 10.f);
    const int worst = max_frames_per_cycle(r);
    MESSAGE("odrive, 3 axes: at most " << worst << " frames in a cycle");
    CHECK(worst <= 3 * OdriveDrive::kMaxBurstFrames);
    CHECK(worst > 3 * (OdriveDrive::kMaxBurstFrames - 1));  // not slack: arming is the burst
  }
  {
    Cia402Run<3> r;
    const int worst = max_frames_per_cycle(r);
    MESSAGE("cia402, 3 drives: at most " << worst << " frames in a cycle");
    CHECK(worst <= 3 * Cia402Drive::kMaxBurstFrames + CanopenMaster::kMaxBurstFrames);
    CHECK(worst > 3 * (Cia402Drive::kMaxBurstFrames - 1) + CanopenMaster::kMaxBurstFrames);
  }
}
