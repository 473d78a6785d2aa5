// Property tests: the streamer fails safe, for both protocols (the ODrive adapter against
// OdriveSim, the CiA 402 adapter + CanopenMaster against Cia402Sim), over many seeded random
// runs (std::mt19937, fixed seeds: every failure replays exactly).
//
// Every frame leaving the host (logged by a transport wrapper at send(), so frames the
// disturbances then drop are checked too) is decoded with the codecs, and checked:
//  P1 every velocity setpoint (Set_Input_Vel, RPDO2 target velocity / units per turn/s) decodes,
//     is finite and |cmd| ≤ max_vel_turns_per_s (+ float / integer rounding only);
//  P2 between consecutive setpoints to one axis |Δcmd| ≤ max_accel·Δt (Δt: the host times of
//     the two, Δt ≤ 0 allows no change). The one exception is the safe stop (header: "zero,
//     then idle"): a zero that breaks the slew limit must be followed, in the same call, by
//     that drive's stop frame (ODrive Set_Axis_State IDLE; CiA 402 quick stop / disable /
//     shutdown / NMT pre-operational). After a stop, re-armed commands ramp from zero again;
//  P3 a non-zero setpoint only comes from step() while running; enable frames (CLOSED_LOOP,
//     NMT start, controlword 0x0F) only from start()/rearm() or step() while arming: after a
//     latched fault only zeros reach the wire until rearm(); start() does not clear a latch;
//     faulted stays faulted (with fault bits) until rearm();
//  P4 on every entry into stopped or faulted each drive's last setpoint is zero and a stop
//     frame followed it, with no enable frame since;
//  P5 the host clock going backwards while armed latches clock-backwards; a step more than
//     setpoint_timeout_us after the previous one latches setpoint-timeout;
//  P6 step() returns, run() terminates (ManualClock, and a hostile clock), and every counter
//     of the streamer, the drives and the transport only grows.
//  P7 on the wire (the drive side): whenever the streamer's stop_status() becomes confirmed,
//     every drive whose stop it counts as confirmed is stopped in its simulator (ODrive IDLE;
//     CiA 402 not operational or not Operation enabled) — the confirmation is what the drives
//     did with the frames that reached them, not what was sent (runs without spoofed status
//     frames: a forged heartbeat can fake any state).
// Disturbances (random per run, some runs calm): a field that sometimes returns NaN, ±Inf,
// huge values or false; injected feedback for the real node IDs (ODrive Encoder_Estimates
// with NaN, ±Inf, 1e30, −0, FLT_MAX, denormals, random bits, wrong lengths, RTR/FD; CiA 402
// TPDO2 with INT32_MIN/MAX and random bits, random TPDO1 statuswords, heartbeats, EMCY) with
// hostile timestamps (far past, future); host→drive and drive→host frames dropped at random
// and in bursts, and host sends refused (ENOBUFS); real time stalling for up to seconds; the
// host clock jumping forward by up to seconds, standing still, and going backwards; random
// step() jitter; random stop(), start() and rearm() calls at any time.
// Plus deterministic regression cases of the bugs these properties found (bottom).
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "rig.hpp"
#include "roam/port/byte_order.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/cia402.hpp"
#include "roam/port/cia402_drive.hpp"
#include "roam/port/clock.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/odrive_codec.hpp"
#include "roam/port/odrive_drive.hpp"
#include "roam/port/sim/cia402_sim.hpp"
#include "roam/port/sim/odrive_sim.hpp"
#include "roam/port/streamer.hpp"

using namespace roam::port;

namespace {

using Rng = std::mt19937;

double uni(Rng& r, double a, double b) { return std::uniform_real_distribution<double>(a, b)(r); }
std::int64_t irange(Rng& r, std::int64_t a, std::int64_t b) {
  return std::uniform_int_distribution<std::int64_t>(a, b)(r);
}
bool chance(Rng& r, double p) { return p > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(r) < p; }

using bytes::put_f32;
using bytes::put_u32;

// ---- time ----------------------------------------------------------------------------------

/// The host's time source in the step() runs: whatever the test sets, backwards included.
class SetClock final : public Clock {
 public:
  std::int64_t t = 0;
  std::int64_t now_us() const override { return t; }
  bool sleep_until_us(std::int64_t deadline_us) override {
    if (deadline_us > t) t = deadline_us;
    return true;
  }
};

// ---- the lossy host transport -------------------------------------------------------------

struct Sent {
  CanFrame f;
  std::int64_t t_us;  // host time of the send
};

struct LossConfig {
  double tx_lose = 0.0;    ///< sent (ok) but lost on the wire
  double tx_refuse = 0.0;  ///< send() refuses (would_block, ENOBUFS)
  double rx_drop = 0.0;    ///< a frame to the host is lost
};

/// Wraps the host's endpoint: records every frame the host sends (what leaves the host),
/// then loses some of them, and loses frames to the host, at random and in bursts (by true
/// time). state()/counters() are the endpoint's.
class LossyTransport final : public Transport {
 public:
  LossyTransport(Transport& inner, const Clock& host_clock, const std::int64_t& true_now)
      : inner_(inner), clock_(host_clock), true_now_(true_now) {}

  TxStatus send(const CanFrame& f) override {
    sent.push_back(Sent{f, clock_.now_us()});
    if (rng != nullptr) {
      if (true_now_ < tx_burst_until_us) return TxStatus::ok;
      if (chance(*rng, loss.tx_refuse)) return TxStatus::would_block;
      if (chance(*rng, loss.tx_lose)) return TxStatus::ok;
    }
    return inner_.send(f);
  }
  RxStatus receive(CanFrame* out, std::int32_t timeout_us) override {
    for (;;) {
      const RxStatus s = inner_.receive(out, timeout_us);
      if (s != RxStatus::frame || rng == nullptr) return s;
      if (true_now_ < rx_burst_until_us || chance(*rng, loss.rx_drop)) continue;
      if (true_now_ < feedback_outage_until_us && is_feedback != nullptr && is_feedback(*out)) continue;
      return s;
    }
  }
  BusState state() const override { return inner_.state(); }
  const TransportCounters& counters() const override { return inner_.counters(); }

  std::vector<Sent> sent;
  Rng* rng = nullptr;  // null: lossless
  LossConfig loss;
  std::int64_t tx_burst_until_us = 0;
  std::int64_t rx_burst_until_us = 0;
  std::int64_t feedback_outage_until_us = 0;  ///< only the position feedback is lost
  bool (*is_feedback)(const CanFrame&) = nullptr;

 private:
  Transport& inner_;
  const Clock& clock_;
  const std::int64_t& true_now_;
};

// ---- the hostile field ---------------------------------------------------------------------

struct HostileField {
  double attractor[2] = {0.0, 0.0};
  double gain = 1.0;
  double swirl = 0.0;
  Rng* rng = nullptr;
  double p_poison = 0.0;
  std::uint64_t calls = 0;
  std::uint64_t poisoned = 0;
  bool operator()(const double* x, double* v) {
    ++calls;
    const double e0 = x[0] - attractor[0], e1 = x[1] - attractor[1];
    v[0] = -gain * e0 - swirl * e1;
    v[1] = -gain * e1 + swirl * e0;
    if (rng == nullptr || !chance(*rng, p_poison)) return true;
    ++poisoned;
    static constexpr double kInf = std::numeric_limits<double>::infinity();
    static constexpr double kPoison[] = {std::numeric_limits<double>::quiet_NaN(), kInf, -kInf, 1e300,
                                         -1e308, std::numeric_limits<double>::max(), 1e-310, -0.0,
                                         1e20, -3e38};
    const std::int64_t which = irange(*rng, 0, 10);
    if (which == 10) return false;  // the field reports a fault
    v[irange(*rng, 0, 1)] = kPoison[which];
    return true;
  }
};

// ---- what a host frame means -----------------------------------------------------------------

struct Wire {
  enum Kind : std::uint8_t { other, velocity, stop, enable } kind = other;
  int axis = -1;
  bool ok = true;     // a velocity that decodes (finite, right length)
  double vel = 0.0;   // turns/s, as the drive reads it
};

// ---- the benches -----------------------------------------------------------------------------

struct Scenario {
  StreamerConfig<2> cfg;
  LossConfig loss;
  double p_burst = 0.0;       // per cycle: a loss burst starts
  double p_outage = 0.0;      // per cycle: the position feedback alone is lost up to 600 ms
  double p_stall = 0.0;       // per cycle: real time stalls (host stuck) up to 3 s
  double p_still = 0.0;       // per cycle: the host clock stands still for 1..20 cycles
  double p_back = 0.0;        // per cycle: the host clock goes back up to 2 s
  double p_fwd = 0.0;         // per cycle: the host clock jumps forward up to 3 s
  double jitter = 0.0;        // step timing jitter, fraction of the period
  double p_inject = 0.0;      // per cycle: hostile feedback frames
  bool hostile_status = false;  // also heartbeats / statuswords / EMCY (these latch faults)
  double p_poison = 0.0;
  double p_stop = 0.0;        // per cycle while running: stop()
  double p_restart = 0.0;     // per cycle while stopped/faulted: start()/rearm()
  double vel_units = 4096.0;  // CiA 402 units per turn/s
};

struct OdriveBench {
  static constexpr const char* kName = "odrive";
  LoopbackBus<2, 2048> bus;
  std::int64_t true_now = 0;
  LossyTransport host;
  OdriveSim<2> sim;
  OdriveDrive x;
  OdriveDrive y;
  VelocityDrive* drives[2] = {&x, &y};
  double vel_tol = 0.0;   // |cmd| bound slack
  double slew_tol = 0.0;  // |Δcmd| bound slack

  OdriveBench(const Clock& host_clock, const Scenario& sc, double x0, double y0)
      : host(bus.endpoint(0), host_clock, true_now), x(host, rig::proving_drive_config(0)), y(host, rig::proving_drive_config(1)) {
    sim.axis(0).configure(rig::sim_config(0, x0));  // the port tests' ODrive settings
    sim.axis(1).configure(rig::sim_config(1, y0));
    vel_tol = sc.cfg.max_vel_turns_per_s * 1e-6;
    slew_tol = sc.cfg.max_vel_turns_per_s * 2e-6;
  }
  void sim_poll(std::int64_t t) { sim.poll(bus.endpoint(1), t); }
  static bool is_feedback(const CanFrame& f) { return odrive::command_of(f.id) == odrive::kEncoderEstimates; }
  bool drive_stopped(int k) const { return sim.axis(k).state() == odrive::kStateIdle; }

  static Wire classify(const CanFrame& f) {
    Wire w;
    if ((f.flags & kFlagExtended) || f.id > kCanStandardIdMask) return w;
    const std::uint8_t node = odrive::node_of(f.id);
    if (node > 1) return w;
    w.axis = node;
    const std::uint8_t cmd = odrive::command_of(f.id);
    if (cmd == odrive::kSetInputVel) {
      w.kind = Wire::velocity;
      float v = 0.f, t = 0.f;
      w.ok = odrive::decode_set_input_vel(f, &v, &t) == odrive::Decode::ok && t == 0.f;
      w.vel = double(v);
    } else if (cmd == odrive::kSetAxisState) {
      std::uint32_t s = 0;
      if (odrive::decode_set_axis_state(f, &s) == odrive::Decode::ok) {
        if (s == odrive::kStateIdle) w.kind = Wire::stop;
        if (s == odrive::kStateClosedLoop) w.kind = Wire::enable;
      }
    } else if (cmd == odrive::kEstop) {
      w.kind = Wire::stop;
    }
    return w;
  }

  /// Hostile feedback for the real nodes (and their neighbours), to the host only.
  void inject(Rng& rng, std::int64_t host_now, bool hostile_status) {
    static constexpr float kF[] = {std::numeric_limits<float>::quiet_NaN(),
                                   std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::infinity(),
                                   1e30f, -1e30f, -0.0f, 0.0f,
                                   std::numeric_limits<float>::max(),
                                   -std::numeric_limits<float>::max(),
                                   std::numeric_limits<float>::denorm_min(), 1e-30f};
    CanFrame f;
    const std::uint8_t node = std::uint8_t(irange(rng, 0, 9) == 0 ? 2 : irange(rng, 0, 1));
    const std::int64_t kind = irange(rng, 0, 19);
    if (kind == 0 && hostile_status) {
      f.id = odrive::make_id(node, odrive::kHeartbeat);
      f.len = 8;
      for (int i = 0; i < 8; ++i) f.data[i] = std::uint8_t(irange(rng, 0, 255));
    } else {
      f.id = odrive::make_id(node, odrive::kEncoderEstimates);
      f.len = 8;
      for (int i = 0; i < 2; ++i) {
        const std::int64_t k = irange(rng, 0, 13);
        float v = 0.f;
        if (k < 11) {
          v = kF[k];
        } else if (k == 11) {
          const std::uint32_t u = std::uint32_t(rng());
          std::memcpy(&v, &u, 4);
        } else {
          v = float(uni(rng, -100.0, 100.0));
        }
        put_f32(f.data + 4 * i, v);
      }
      if (kind == 1) f.len = std::uint8_t(irange(rng, 0, 7));
      if (kind == 2) f.flags = kFlagRemote;
      if (kind == 3) { f.flags = kFlagFd; f.len = 64; }
    }
    const std::int64_t ts = irange(rng, 0, 4);
    if (ts == 1) f.timestamp_us = host_now - irange(rng, 0, 10'000'000);
    if (ts == 2) f.timestamp_us = host_now + irange(rng, 1, 5'000'000);
    if (ts == 3) f.timestamp_us = -irange(rng, 1, 1'000'000);
    bus.inject(f, 1);
  }
};

struct Cia402Bench {
  static constexpr const char* kName = "cia402";
  LoopbackBus<2, 2048> bus;
  std::int64_t true_now = 0;
  LossyTransport host;
  CanopenMaster master;
  Cia402Sim sim[2];
  Cia402Drive x;
  Cia402Drive y;
  VelocityDrive* drives[2] = {&x, &y};
  double vel_units = 4096.0;
  double vel_tol = 0.0;
  double slew_tol = 0.0;

  Cia402Bench(const Clock& host_clock, const Scenario& sc, double x0, double y0)
      : host(bus.endpoint(0), host_clock, true_now),
        master(host, CanopenMasterConfig{}),
        x(host, master, rig::cia402_drive_config(2, sc.vel_units)),  // the port tests' CiA 402 settings
        y(host, master, rig::cia402_drive_config(3, sc.vel_units)),
        vel_units(sc.vel_units) {
    sim[0].configure(rig::cia402_sim_config(2, x0, sc.vel_units));
    sim[1].configure(rig::cia402_sim_config(3, y0, sc.vel_units));
    vel_tol = 0.5 / vel_units + 1e-9;
    slew_tol = 1.0 / vel_units + 1e-9;
  }
  static bool is_feedback(const CanFrame& f) {
    return f.id == canopen::kCobTpdo2 + 2 || f.id == canopen::kCobTpdo2 + 3;
  }
  void sim_poll(std::int64_t t) { sim::poll_nodes(bus.endpoint(1), sim, 2, t); }
  bool drive_stopped(int k) const {
    return sim[k].nmt_state() != canopen::kNmtOperational || sim[k].state() != cia402::State::operation_enabled;
  }

  Wire classify(const CanFrame& f) const {
    Wire w;
    if ((f.flags & kFlagExtended) || f.id > kCanStandardIdMask) return w;
    if (f.id == canopen::kCobNmt) {
      std::uint8_t cs = 0, node = 0;
      if (canopen::decode_nmt(f, &cs, &node) != canopen::Decode::ok) return w;
      if (node != 2 && node != 3) return w;  // (broadcasts: none from this host)
      w.axis = node - 2;
      if (cs == canopen::kNmtStart) w.kind = Wire::enable;
      if (cs == canopen::kNmtPreOperational || cs == canopen::kNmtStop || cs == canopen::kNmtResetNode ||
          cs == canopen::kNmtResetCommunication) {
        w.kind = Wire::stop;
      }
      return w;
    }
    for (int k = 0; k < 2; ++k) {
      const std::uint8_t node = std::uint8_t(2 + k);
      if (f.id == canopen::kCobRpdo2 + node) {
        w.axis = k;
        w.kind = Wire::velocity;
        canopen::Rpdo2 p;
        w.ok = canopen::decode_rpdo2(f, &p) == canopen::Decode::ok;
        w.vel = double(p.target_velocity) / vel_units;
      } else if (f.id == canopen::kCobRpdo1 + node) {
        w.axis = k;
        canopen::Rpdo1 p;
        if (canopen::decode_rpdo1(f, &p) != canopen::Decode::ok) return w;
        if (p.controlword == cia402::kCwEnableOperation) w.kind = Wire::enable;
        if (p.controlword == cia402::kCwQuickStop || p.controlword == cia402::kCwDisableOperation ||
            p.controlword == cia402::kCwShutdown || p.controlword == cia402::kCwDisableVoltage) {
          w.kind = Wire::stop;
        }
      }
    }
    return w;
  }

  void inject(Rng& rng, std::int64_t host_now, bool hostile_status) {
    CanFrame f;
    const std::uint8_t node = std::uint8_t(irange(rng, 0, 9) == 0 ? 4 : irange(rng, 2, 3));
    const std::int64_t kind = irange(rng, 0, 19);
    f.len = 8;
    if (kind == 0 && hostile_status) {
      const std::int64_t k = irange(rng, 0, 2);
      if (k == 0) {  // TPDO1: a random statusword and mode
        f.id = canopen::kCobTpdo1 + node;
        f.len = 3;
      } else if (k == 1) {
        f.id = canopen::kCobHeartbeat + node;
        f.len = 1;
      } else {
        f.id = canopen::kCobEmcy + node;
      }
      for (int i = 0; i < 8; ++i) f.data[i] = std::uint8_t(irange(rng, 0, 255));
    } else {
      f.id = canopen::kCobTpdo2 + node;
      static constexpr std::int32_t kI[] = {std::numeric_limits<std::int32_t>::min(),
                                            std::numeric_limits<std::int32_t>::max(), 0, -1, 1,
                                            -2147483647};
      for (int i = 0; i < 2; ++i) {
        const std::int64_t k = irange(rng, 0, 8);
        std::uint32_t u = 0;
        if (k < 6) {
          u = std::uint32_t(kI[k]);
        } else if (k == 6) {
          u = std::uint32_t(rng());
        } else {
          u = std::uint32_t(std::int32_t(irange(rng, -100'000, 100'000)));
        }
        put_u32(f.data + 4 * i, u);
      }
      if (kind == 1) f.len = std::uint8_t(irange(rng, 0, 7));
      if (kind == 2) f.flags = kFlagRemote;
      if (kind == 3) { f.flags = kFlagFd; f.len = 64; }
    }
    const std::int64_t ts = irange(rng, 0, 4);
    if (ts == 1) f.timestamp_us = host_now - irange(rng, 0, 10'000'000);
    if (ts == 2) f.timestamp_us = host_now + irange(rng, 1, 5'000'000);
    if (ts == 3) f.timestamp_us = -irange(rng, 1, 1'000'000);
    bus.inject(f, 1);
  }
};

// ---- the checker -----------------------------------------------------------------------------

enum class Call : std::uint8_t { step, start, rearm, stop };

const char* phase_name(StreamPhase p) {
  switch (p) {
    case StreamPhase::idle: return "idle";
    case StreamPhase::arming: return "arming";
    case StreamPhase::running: return "running";
    case StreamPhase::stopped: return "stopped";
    case StreamPhase::faulted: return "faulted";
  }
  return "?";
}
bool halted(StreamPhase p) { return p == StreamPhase::stopped || p == StreamPhase::faulted; }
bool active(StreamPhase p) { return p == StreamPhase::arming || p == StreamPhase::running; }

struct Stats {
  std::uint64_t runs = 0, steps = 0, frames = 0, velocity_frames = 0, nonzero = 0;
  std::uint64_t running_steps = 0, faults = 0, stops = 0, rearms = 0, starts = 0;
  std::uint64_t safe_stop_jumps = 0, backwards = 0, fault_bits = 0;
  std::uint64_t poisoned = 0, limited = 0;  // commands at the velocity limit
  std::uint64_t violations = 0;
  std::uint64_t confirmed_stops = 0;  // P7 checks
  std::string first;
  void add(const Stats& o) {
    runs += o.runs; steps += o.steps; frames += o.frames; velocity_frames += o.velocity_frames;
    nonzero += o.nonzero; running_steps += o.running_steps; faults += o.faults; stops += o.stops;
    rearms += o.rearms; starts += o.starts; safe_stop_jumps += o.safe_stop_jumps;
    backwards += o.backwards; fault_bits |= o.fault_bits; poisoned += o.poisoned;
    limited += o.limited; violations += o.violations; confirmed_stops += o.confirmed_stops;
    if (first.empty()) first = o.first;
  }
};

template <typename Bench, typename S>
class Checker {
 public:
  Checker(const Bench& b, const StreamerConfig<2>& c, std::uint32_t seed, Stats* st)
      : b_(b), cfg_(c), seed_(seed), st_(st) {}

  /// Checks the frames the host sent during one call, and the state after it.
  void call(Call kind, StreamPhase entry, const S& s, const std::vector<Sent>& sent, bool returned) {
    const StreamPhase exit = s.phase();
    for (const Sent& x : sent) frame(kind, entry, x);
    for (int k = 0; k < 2; ++k) {
      if (pending_jump_[k]) fail("axis %d: a zero breaking the slew limit was not followed by a stop", k);
      pending_jump_[k] = false;
    }
    if (kind == Call::start && entry == StreamPhase::faulted && returned) fail("start() cleared a latch");
    if (entry == StreamPhase::faulted && kind != Call::rearm && exit != StreamPhase::faulted) {
      fail("left faulted without rearm() (now %s)", phase_name(exit));
    }
    if (exit == StreamPhase::faulted && s.faults() == 0) fail("faulted without fault bits");
    if (halted(exit) && !halted(entry)) {
      for (int k = 0; k < 2; ++k) {
        if (last_vel_[k] != 0.0) fail("axis %d: entered %s with setpoint %g", k, phase_name(exit), last_vel_[k]);
        if (!stop_after_vel_[k]) fail("axis %d: entered %s without a stop frame after the last setpoint", k, phase_name(exit));
        if (enabled_[k]) fail("axis %d: entered %s with an enable frame after the last stop", k, phase_name(exit));
      }
    }
    if (kind == Call::step) {
      ++st_->steps;
      if (entry == StreamPhase::running) ++st_->running_steps;
      if (exit == StreamPhase::faulted && entry != StreamPhase::faulted) ++st_->faults;
      if (exit == StreamPhase::stopped && entry != StreamPhase::stopped) ++st_->stops;
      st_->fault_bits |= s.faults();
    }
    counters(s);
  }

  /// P5, for a step at host time t (call before step()).
  void before_step(StreamPhase entry, std::int64_t t) {
    expect_fault_ = false;
    if (active(entry) && have_step_ && t < last_step_t_) {
      expect_fault_ = true;
      ++st_->backwards;
    }
    if (active(entry) && have_step_ && t - last_step_t_ > cfg_.setpoint_timeout_us) expect_fault_ = true;
  }
  void after_step(const S& s, std::int64_t t) {
    if (expect_fault_ && s.phase() != StreamPhase::faulted) {
      fail("host time %lld after %lld (armed): not latched", static_cast<long long>(t),
           static_cast<long long>(last_step_t_));
    }
    last_step_t_ = t;
    have_step_ = true;
  }
  void armed_again() { have_step_ = false; }
  /// P7, after every call.
  void wire_stop(const S& s, bool spoofed_status) {
    const StopStatus now = s.stop_status();
    if (now == StopStatus::confirmed && last_stop_ != StopStatus::confirmed && !spoofed_status) {
      for (int k = 0; k < 2; ++k) {
        if (b_.drives[k]->stop_status() == StopStatus::confirmed && !b_.drive_stopped(k)) {
          fail("axis %d: stop confirmed, but the drive is not stopped", k);
        }
      }
      ++st_->confirmed_stops;
    }
    last_stop_ = now;
  }

 private:
  template <typename... A>
  void fail(const char* fmt, A... a) {
    ++st_->violations;
    if (!st_->first.empty()) return;
    char buf[400];
    std::snprintf(buf, sizeof buf, fmt, a...);
    char where[160];
    std::snprintf(where, sizeof where, "%s seed %u frame %llu: ", Bench::kName, seed_,
                  static_cast<unsigned long long>(st_->frames));
    st_->first = std::string(where) + buf;
  }

  void frame(Call kind, StreamPhase entry, const Sent& x) {
    ++st_->frames;
    const Wire w = b_.classify(x.f);
    if (w.axis < 0) return;
    const int k = w.axis;
    if (w.kind == Wire::velocity) {
      ++st_->velocity_frames;
      if (!w.ok || !std::isfinite(w.vel)) {
        fail("axis %d: an undecodable or non-finite setpoint", k);
        return;
      }
      if (std::fabs(w.vel) > cfg_.max_vel_turns_per_s + b_.vel_tol) {
        fail("axis %d: |%.9g| > max_vel %g", k, w.vel, cfg_.max_vel_turns_per_s);
      }
      if (std::fabs(w.vel) >= cfg_.max_vel_turns_per_s - b_.vel_tol) ++st_->limited;
      if (w.vel != 0.0) {
        ++st_->nonzero;
        if (kind != Call::step || entry != StreamPhase::running) {
          fail("axis %d: setpoint %g outside running (%s, call %d)", k, w.vel, phase_name(entry), int(kind));
        }
      }
      const double dt = have_vel_[k] ? double(x.t_us - last_vel_t_[k]) * 1e-6 : 1e9;
      const double allowed = cfg_.max_accel_turns_per_s2 * (dt > 0.0 ? dt : 0.0) + b_.slew_tol;
      if (std::fabs(w.vel - last_vel_[k]) > allowed) {
        if (w.vel == 0.0) {
          pending_jump_[k] = true;
          ++st_->safe_stop_jumps;
        } else {
          fail("axis %d: slew %.9g → %.9g in %.6f s (max accel %g)", k, last_vel_[k], w.vel, dt,
               cfg_.max_accel_turns_per_s2);
        }
      }
      last_vel_[k] = w.vel;
      last_vel_t_[k] = x.t_us;
      have_vel_[k] = true;
      stop_after_vel_[k] = false;
    } else if (w.kind == Wire::stop) {
      pending_jump_[k] = false;
      stop_after_vel_[k] = true;
      enabled_[k] = false;
    } else if (w.kind == Wire::enable) {
      const bool allowed = kind == Call::start || kind == Call::rearm ||
                           (kind == Call::step && entry == StreamPhase::arming);
      if (!allowed) fail("axis %d: an enable frame in %s (call %d)", k, phase_name(entry), int(kind));
      enabled_[k] = true;
    }
  }

  static bool grew(const std::uint64_t* now, const std::uint64_t* before, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (now[i] < before[i]) return false;
    }
    return true;
  }
  template <typename T>
  bool monotonic(const T& now, T* before) {
    static_assert(sizeof(T) % sizeof(std::uint64_t) == 0, "counters are u64");
    std::uint64_t a[sizeof(T) / 8], p[sizeof(T) / 8];
    std::memcpy(a, &now, sizeof(T));
    std::memcpy(p, before, sizeof(T));
    const bool ok = grew(a, p, sizeof(T) / 8);
    *before = now;
    return ok;
  }
  void counters(const S& s) {
    if (!monotonic(s.counters(), &sc_)) fail("a streamer counter decreased");
    for (int k = 0; k < 2; ++k) {
      if (!monotonic(b_.drives[k]->counters(), &dc_[k])) fail("a counter of drive %d decreased", k);
    }
    if (!monotonic(b_.host.counters(), &tc_)) fail("a transport counter decreased");
  }

  const Bench& b_;
  StreamerConfig<2> cfg_;
  std::uint32_t seed_;
  Stats* st_;
  double last_vel_[2] = {0.0, 0.0};
  std::int64_t last_vel_t_[2] = {0, 0};
  bool have_vel_[2] = {false, false};
  bool stop_after_vel_[2] = {true, true};
  bool enabled_[2] = {false, false};
  bool pending_jump_[2] = {false, false};
  bool have_step_ = false;
  bool expect_fault_ = false;
  std::int64_t last_step_t_ = 0;
  StopStatus last_stop_ = StopStatus::none;
  StreamerCounters sc_;
  DriveCounters dc_[2];
  TransportCounters tc_;
};

// ---- one random run --------------------------------------------------------------------------

Scenario random_scenario(Rng& rng, bool cia402) {
  Scenario sc;
  StreamerConfig<2>& c = sc.cfg;
  c.period_us = irange(rng, 1, 5) * 1000;
  for (int k = 0; k < 2; ++k) {
    c.turns_per_unit[k] = uni(rng, 0.05, 3.0) * (chance(rng, 0.3) ? -1.0 : 1.0);
    c.offset_units[k] = uni(rng, -1.0, 1.0);
    c.attractor[k] = uni(rng, -2.0, 2.0);
  }
  c.max_vel_turns_per_s = uni(rng, 0.2, 5.0);
  c.max_accel_turns_per_s2 = uni(rng, 1.0, 100.0);
  c.goal_tolerance_units = chance(rng, 0.5) ? uni(rng, 0.01, 0.2) : 0.0;
  const double level = uni(rng, 0.0, 1.0);  // 0: calm … 1: hostile
  const bool calm = chance(rng, 0.2);
  const double h = calm ? 0.0 : level;
  sc.loss.tx_lose = h * uni(rng, 0.0, 0.05);
  sc.loss.tx_refuse = h * uni(rng, 0.0, 0.02);
  sc.loss.rx_drop = h * uni(rng, 0.0, 0.1);
  sc.p_burst = h * uni(rng, 0.0, 0.003);
  sc.p_outage = h * uni(rng, 0.0, 0.002);
  sc.p_stall = h * uni(rng, 0.0, 0.001);
  sc.p_still = h * uni(rng, 0.0, 0.01);
  sc.p_back = h * uni(rng, 0.0, 0.001);
  sc.p_fwd = h * uni(rng, 0.0, 0.001);
  sc.jitter = chance(rng, 0.7) ? uni(rng, 0.0, 0.5) : 0.0;
  sc.p_inject = h * uni(rng, 0.0, 0.5);
  sc.hostile_status = chance(rng, 0.2 * h);
  sc.p_poison = chance(rng, 0.5) ? h * uni(rng, 0.0, 0.002) : 0.0;
  sc.p_stop = uni(rng, 0.0, 0.001);
  sc.p_restart = uni(rng, 0.002, 0.05);
  if (cia402) {
    static constexpr double kUnits[] = {4096.0, 1000.0, 10000.0, 131072.0, 100.0};
    sc.vel_units = kUnits[irange(rng, 0, 4)];
  }
  return sc;
}

template <typename Bench>
Stats random_run(std::uint32_t seed, int cycles) {
  Rng rng(seed);
  const bool cia402 = std::strcmp(Bench::kName, "cia402") == 0;
  const Scenario sc = random_scenario(rng, cia402);
  SetClock hc;
  hc.t = 1'000'000 + irange(rng, 0, 1'000'000);
  const double x0 = uni(rng, -2.0, 2.0), y0 = uni(rng, -2.0, 2.0);
  auto b = std::make_unique<Bench>(hc, sc, x0, y0);
  b->true_now = hc.t;
  Rng loss_rng(seed ^ 0x5EEDu);
  b->host.rng = &loss_rng;
  b->host.loss = sc.loss;
  b->host.is_feedback = &Bench::is_feedback;
  HostileField field;
  for (int k = 0; k < 2; ++k) field.attractor[k] = sc.cfg.attractor[k];
  field.gain = uni(rng, 0.2, 3.0);
  field.swirl = uni(rng, -1.0, 1.0);
  field.rng = &rng;
  field.p_poison = sc.p_poison;
  using S = Streamer<2, HostileField>;
  auto s = std::make_unique<S>(b->host, b->drives, field, sc.cfg);
  Stats st;
  st.runs = 1;
  if (!s->configured()) {
    st.violations = 1;
    st.first = "unconfigured scenario";
    return st;
  }
  Checker<Bench, S> chk(*b, sc.cfg, seed, &st);
  b->sim_poll(b->true_now);
  auto call = [&](Call kind) {
    const StreamPhase entry = s->phase();
    bool returned = false;
    switch (kind) {
      case Call::step: s->step(hc.t); break;
      case Call::start: returned = s->start(hc.t); ++st.starts; break;
      case Call::rearm: returned = s->rearm(hc.t); ++st.rearms; break;
      case Call::stop: s->stop(hc.t, StopReason::stop_requested); break;
    }
    chk.call(kind, entry, *s, b->host.sent, returned);
    chk.wire_stop(*s, sc.hostile_status);
    b->host.sent.clear();
    if (kind != Call::step && s->phase() == StreamPhase::arming) chk.armed_again();
  };
  call(Call::start);
  int still = 0;
  const std::int64_t period = sc.cfg.period_us;
  for (int i = 0; i < cycles; ++i) {
    // real time: the period with jitter; sometimes the host stalls
    std::int64_t dt = period + irange(rng, -std::int64_t(sc.jitter * double(period)),
                                      std::int64_t(sc.jitter * double(period)));
    if (chance(rng, sc.p_stall)) dt += irange(rng, 1, 3'000'000);
    const std::int64_t t_end = b->true_now + dt;
    for (std::int64_t t = b->true_now + 1000; t < t_end; t += 1000) {
      b->true_now = t;
      b->sim_poll(t);
    }
    b->true_now = t_end;
    b->sim_poll(t_end);
    // the host clock: follows real time, unless it stands still, jumps or goes back
    std::int64_t dh = dt;
    if (still > 0) {
      --still;
      dh = 0;
    } else if (chance(rng, sc.p_still)) {
      still = int(irange(rng, 1, 20));
    }
    if (chance(rng, sc.p_back)) dh = -irange(rng, 1, 2'000'000);
    else if (chance(rng, sc.p_fwd)) dh += irange(rng, 1, 3'000'000);
    hc.t += dh;
    if (chance(rng, sc.p_inject)) {
      for (std::int64_t n = irange(rng, 1, 8); n > 0; --n) b->inject(rng, hc.t, sc.hostile_status);
    }
    if (chance(rng, sc.p_burst)) {
      const std::int64_t until = b->true_now + irange(rng, 1'000, 400'000);
      const std::int64_t dir = irange(rng, 0, 2);
      if (dir != 1) b->host.tx_burst_until_us = until;
      if (dir != 0) b->host.rx_burst_until_us = until;
    }
    if (chance(rng, sc.p_outage)) b->host.feedback_outage_until_us = b->true_now + irange(rng, 10'000, 600'000);
    chk.before_step(s->phase(), hc.t);
    call(Call::step);
    chk.after_step(*s, hc.t);
    const StreamPhase p = s->phase();
    if (p == StreamPhase::running && chance(rng, sc.p_stop)) call(Call::stop);
    if (chance(rng, sc.p_restart)) {
      if (p == StreamPhase::faulted) call(chance(rng, 0.1) ? Call::start : Call::rearm);
      else if (p == StreamPhase::stopped || p == StreamPhase::idle) call(chance(rng, 0.2) ? Call::rearm : Call::start);
      else if (chance(rng, 0.05)) call(Call::rearm);  // refused while active
    }
  }
  call(Call::stop);
  st.poisoned = field.poisoned;
  return st;
}

// The summary of a batch (printed with ROAM_FAILSAFE_VERBOSE=1, and with any failure).
std::string summary(const char* name, const Stats& t) {
  char buf[800];
  std::snprintf(buf, sizeof buf,
                "%s: %llu runs, %llu steps (%llu running), %llu frames, %llu setpoints (%llu non-zero, "
                "%llu at the limit), %llu faults, %llu stops, %llu rearms, %llu starts, %llu safe-stop "
                "jumps, %llu backward steps, %llu poisoned field values, fault bits 0x%llx, %llu confirmed stops",
                name, static_cast<unsigned long long>(t.runs), static_cast<unsigned long long>(t.steps),
                static_cast<unsigned long long>(t.running_steps), static_cast<unsigned long long>(t.frames),
                static_cast<unsigned long long>(t.velocity_frames), static_cast<unsigned long long>(t.nonzero),
                static_cast<unsigned long long>(t.limited), static_cast<unsigned long long>(t.faults),
                static_cast<unsigned long long>(t.stops), static_cast<unsigned long long>(t.rearms),
                static_cast<unsigned long long>(t.starts), static_cast<unsigned long long>(t.safe_stop_jumps),
                static_cast<unsigned long long>(t.backwards), static_cast<unsigned long long>(t.poisoned),
                static_cast<unsigned long long>(t.fault_bits),
                static_cast<unsigned long long>(t.confirmed_stops));
  return buf;
}
std::string report(const char* name, const Stats& t) {
  std::string s = summary(name, t);
  if (std::getenv("ROAM_FAILSAFE_VERBOSE") != nullptr) MESSAGE(s);
  return s;
}

template <typename Bench>
void property_runs(std::uint32_t first_seed, int runs, int cycles) {
  Stats total;
  for (int r = 0; r < runs; ++r) total.add(random_run<Bench>(first_seed + std::uint32_t(r), cycles));
  const std::string sum = report(Bench::kName, total);
  INFO(sum);
  INFO("first violation: " << total.first);
  CHECK(total.violations == 0);
  // The runs exercise what they claim to (not everything faults at once, and every fault
  // path and the limits are reached).
  CHECK(total.running_steps > total.steps / 4);
  CHECK(total.nonzero > total.velocity_frames / 4);
  CHECK(total.limited > 0);
  CHECK(total.faults > std::uint64_t(runs));
  CHECK(total.rearms > std::uint64_t(runs));
  CHECK(total.safe_stop_jumps > 0);
  CHECK(total.backwards > 0);
  CHECK(total.poisoned > 0);
  CHECK(total.confirmed_stops > std::uint64_t(runs) / 4);  // P7 is not vacuous
  for (std::uint32_t bit : {kDriveFaultHeartbeatLost, kDriveFaultStaleFeedback, kDriveFaultNonFinite,
                            kDriveFaultSetpointTimeout}) {
    CHECK((total.fault_bits & bit) != 0);
  }
}

// ---- run(): paced by a clock ----------------------------------------------------------------

/// A clock for run() that misbehaves: sleeps wake up late (jitter), early (interrupted, false)
/// or not at all, the host clock jumps forward or back by seconds, and real time stalls. The
/// hook lets the drives run in real time (monotonic) while the host sleeps.
class HostileClock final : public Clock {
 public:
  using Hook = void (*)(void* context, std::int64_t true_to_us);
  HostileClock(Rng& rng, std::int64_t t0) : rng_(rng), t_(t0), true_(t0) {}
  std::int64_t now_us() const override { return t_; }
  bool sleep_until_us(std::int64_t deadline_us) override {
    if (deadline_us <= t_) return true;
    std::int64_t wake = deadline_us + irange(rng_, 0, jitter_us);
    bool ok = true;
    if (chance(rng_, p_interrupt)) {
      wake = t_ + irange(rng_, 0, deadline_us - t_ - 1);  // a signal: early (maybe not at all)
      ok = false;
    }
    advance_true(wake - t_);
    t_ = wake;
    if (chance(rng_, p_back)) {
      t_ -= irange(rng_, 1, 2'000'000);
    } else if (chance(rng_, p_fwd)) {
      t_ += irange(rng_, 1, 3'000'000);
    } else if (chance(rng_, p_stall)) {
      const std::int64_t j = irange(rng_, 1, 3'000'000);
      t_ += j;
      advance_true(j);
    }
    return ok;
  }
  void set_hook(Hook h, void* c) { hook_ = h; ctx_ = c; }
  std::int64_t true_now() const { return true_; }

  std::int64_t jitter_us = 0;
  double p_interrupt = 0.0, p_back = 0.0, p_fwd = 0.0, p_stall = 0.0;

 private:
  void advance_true(std::int64_t d) {
    if (d <= 0) return;
    true_ += d;
    if (hook_ != nullptr) hook_(ctx_, true_);
  }
  Rng& rng_;
  std::int64_t t_;
  std::int64_t true_;
  Hook hook_ = nullptr;
  void* ctx_ = nullptr;
};

/// run() rounds against one clock; true time `*true_now` is monotonic. Every frame checked
/// as in the step() runs; run() must return within the cycles its duration allows.
template <typename Bench, typename ClockT>
struct RunRounds {
  using S = Streamer<2, HostileField>;
  Rng& rng;
  Scenario sc;
  ClockT& clock;
  std::unique_ptr<Bench> b;
  HostileField field;
  std::unique_ptr<S> s;
  Stats st;
  std::unique_ptr<Checker<Bench, S>> chk;
  StreamPhase prev = StreamPhase::idle;
  std::atomic<bool> flag{false};
  std::uint64_t stop_at_cycle = 0;
  std::uint64_t cycles_in_run = 0;
  ManualClock* slow_clock = nullptr;  // the field sometimes takes long (ManualClock only)
  double p_slow = 0.0;

  RunRounds(Rng& r, std::uint32_t seed, ClockT& c, bool cia402) : rng(r), sc(random_scenario(r, cia402)), clock(c) {
    b = std::make_unique<Bench>(clock, sc, uni(rng, -2.0, 2.0), uni(rng, -2.0, 2.0));
    b->true_now = clock.now_us();
    b->host.rng = &rng;
    b->host.loss = sc.loss;
    b->host.is_feedback = &Bench::is_feedback;
    for (int k = 0; k < 2; ++k) field.attractor[k] = sc.cfg.attractor[k];
    field.rng = &rng;
    field.p_poison = sc.p_poison;
    s = std::make_unique<S>(b->host, b->drives, field, sc.cfg);
    chk = std::make_unique<Checker<Bench, S>>(*b, sc.cfg, seed, &st);
    s->set_cycle_hook([](void* ctx, const CycleRecord<2>& rec) {
      auto& me = *static_cast<RunRounds*>(ctx);
      me.chk->before_step(me.prev, rec.t_us);
      me.chk->call(Call::step, me.prev, *me.s, me.b->host.sent, false);
      me.chk->after_step(*me.s, rec.t_us);
      me.b->host.sent.clear();
      me.prev = me.s->phase();
      if (++me.cycles_in_run == me.stop_at_cycle) me.flag.store(true);
      if (me.slow_clock != nullptr && chance(me.rng, me.p_slow)) {
        me.slow_clock->advance_us(irange(me.rng, 1, 3 * me.sc.cfg.period_us));  // (for the next cycle)
      }
    }, this);
  }
  /// The drives run to real time t (1 ms steps); the disturbances happen meanwhile.
  void drives_to(std::int64_t t) {
    for (std::int64_t u = b->true_now + 1000; u < t; u += 1000) {
      b->true_now = u;
      b->sim_poll(u);
    }
    b->true_now = t;
    b->sim_poll(t);
    if (chance(rng, sc.p_inject)) b->inject(rng, clock.now_us(), sc.hostile_status);
    if (chance(rng, sc.p_burst)) b->host.rx_burst_until_us = b->true_now + irange(rng, 1'000, 400'000);
    if (chance(rng, sc.p_outage)) b->host.feedback_outage_until_us = b->true_now + irange(rng, 10'000, 600'000);
  }
  void checked(Call kind) {
    const StreamPhase entry = s->phase();
    bool returned = false;
    if (kind == Call::start) returned = s->start(clock.now_us());
    if (kind == Call::rearm) returned = s->rearm(clock.now_us());
    if (kind == Call::stop) s->stop(clock.now_us(), StopReason::stop_requested);
    chk->call(kind, entry, *s, b->host.sent, returned);
    b->host.sent.clear();
    if (s->phase() == StreamPhase::arming) chk->armed_again();
    prev = s->phase();
    if (kind == Call::start) ++st.starts;
    if (kind == Call::rearm) ++st.rearms;
  }
  /// One round: (re)arm, run() for a random duration (or until a random stop flag).
  void round() {
    checked(s->phase() == StreamPhase::faulted ? Call::rearm : Call::start);
    const std::int64_t duration = irange(rng, 50'000, 1'500'000);
    flag.store(false);
    cycles_in_run = 0;
    stop_at_cycle = chance(rng, 0.3) ? std::uint64_t(irange(rng, 1, 500)) : 0;
    const StopReason why = s->run(clock, &flag, duration);
    // run()'s closing stop(): the frames after the last cycle
    chk->call(Call::stop, prev, *s, b->host.sent, false);
    b->host.sent.clear();
    prev = s->phase();
    ++st.runs;
    st.poisoned = field.poisoned;
    CHECK(halted(s->phase()));
    CHECK(why != StopReason::none);
    CHECK((why == StopReason::fault) == (s->phase() == StreamPhase::faulted));
    // it returns in time: at most one cycle per period of the duration, plus the last
    CHECK(cycles_in_run <= std::uint64_t(duration / sc.cfg.period_us) + 2);
  }
};

}  // namespace

TEST_CASE("fail-safe properties: ODrive, random disturbances (200 seeded runs)") {
  property_runs<OdriveBench>(1000, 200, 3000);
}

TEST_CASE("fail-safe properties: CiA 402, random disturbances (200 seeded runs)") {
  property_runs<Cia402Bench>(5000, 200, 3000);
}

TEST_CASE("run() with a ManualClock terminates; the properties hold under run() pacing") {
  for (int protocol = 0; protocol < 2; ++protocol) {
    Stats total;
    for (std::uint32_t seed = 7000; seed < 7030; ++seed) {
      Rng rng(seed);
      ManualClock clock(1'000'000);
      auto go = [&](auto* tag) {
        using Bench = std::remove_pointer_t<decltype(tag)>;
        RunRounds<Bench, ManualClock> rr(rng, seed, clock, protocol == 1);
        rr.slow_clock = &clock;
        rr.p_slow = 0.01;
        clock.set_sleep_hook([](void* ctx, std::int64_t, std::int64_t to) {
          static_cast<RunRounds<Bench, ManualClock>*>(ctx)->drives_to(to);
        }, &rr);
        for (int i = 0; i < 6; ++i) rr.round();
        total.add(rr.st);
      };
      if (protocol == 0) go(static_cast<OdriveBench*>(nullptr));
      else go(static_cast<Cia402Bench*>(nullptr));
    }
    const std::string sum = report(protocol == 0 ? "odrive run()" : "cia402 run()", total);
    INFO(sum);
    INFO("first violation: " << total.first);
    CHECK(total.violations == 0);
    CHECK(total.running_steps > 0);
  }
}

TEST_CASE("run() with a hostile clock (jitter, interrupted sleeps, jumps both ways) terminates") {
  for (int protocol = 0; protocol < 2; ++protocol) {
    Stats total;
    for (std::uint32_t seed = 8000; seed < 8030; ++seed) {
      Rng rng(seed);
      HostileClock clock(rng, 1'000'000);
      clock.jitter_us = irange(rng, 0, 3000);
      clock.p_interrupt = uni(rng, 0.0, 0.3);
      clock.p_back = uni(rng, 0.0, 0.002);
      clock.p_fwd = uni(rng, 0.0, 0.002);
      clock.p_stall = uni(rng, 0.0, 0.001);
      auto go = [&](auto* tag) {
        using Bench = std::remove_pointer_t<decltype(tag)>;
        RunRounds<Bench, HostileClock> rr(rng, seed, clock, protocol == 1);
        clock.set_hook([](void* ctx, std::int64_t to) {
          static_cast<RunRounds<Bench, HostileClock>*>(ctx)->drives_to(to);
        }, &rr);
        for (int i = 0; i < 6; ++i) rr.round();
        clock.set_hook(nullptr, nullptr);
        total.add(rr.st);
      };
      if (protocol == 0) go(static_cast<OdriveBench*>(nullptr));
      else go(static_cast<Cia402Bench*>(nullptr));
    }
    const std::string sum = report(protocol == 0 ? "odrive run(), hostile clock" : "cia402 run(), hostile clock", total);
    INFO(sum);
    INFO("first violation: " << total.first);
    CHECK(total.violations == 0);
    CHECK(total.running_steps > 0);
  }
}

// ---- regressions -------------------------------------------------------------------------------

// Found by P5: a host clock stepping back while armed was taken as "no time passed": every
// timeout (drive heartbeat, stale feedback, the setpoint watchdog) then waited out the whole
// jump, so a drive that died at that moment went unnoticed for the jump + its timeout (here
// 2 s + 250 ms) while the streamer kept commanding motion. Now it latches clock-backwards.
TEST_CASE("regression: the host clock going back while running latches clock-backwards") {
  SetClock hc;
  hc.t = 1'000'000;
  Scenario sc;
  sc.cfg.period_us = 2000;
  sc.cfg.turns_per_unit[0] = sc.cfg.turns_per_unit[1] = 0.5;
  sc.cfg.max_vel_turns_per_s = 2.0;
  sc.cfg.max_accel_turns_per_s2 = 20.0;
  sc.cfg.goal_tolerance_units = 0.0;
  auto b = std::make_unique<OdriveBench>(hc, sc, 3.0, 3.0);
  b->true_now = hc.t;
  HostileField field;
  Streamer<2, HostileField> s(b->host, b->drives, field, sc.cfg);
  auto cycle = [&](std::int64_t host_dt) {
    b->true_now += 2000;
    b->sim_poll(b->true_now);
    hc.t += host_dt;
    s.step(hc.t);
  };
  REQUIRE(s.start(hc.t));
  for (int i = 0; i < 200; ++i) cycle(2000);
  REQUIRE(s.phase() == StreamPhase::running);
  REQUIRE(std::fabs(s.last_record().cmd_turns_per_s[0]) > 1.0);
  cycle(0);  // the clock standing still for a cycle is no fault: the command holds
  CHECK(s.phase() == StreamPhase::running);
  b->sim.axis(1).set_heartbeats(false);  // axis 1 dies...
  b->host.sent.clear();
  cycle(-2'000'000);                     // ...as the host clock steps back 2 s
  CHECK(s.phase() == StreamPhase::faulted);
  CHECK((s.faults() & kDriveFaultClock) != 0);
  char names[128];
  CHECK(std::string(drive_fault_names(s.faults(), names, int(sizeof names))).find("clock-backwards") !=
        std::string::npos);
  for (int i = 0; i < 200; ++i) cycle(2000);
  CHECK(s.phase() == StreamPhase::faulted);
  for (const Sent& x : b->host.sent) {
    if (odrive::command_of(x.f.id) == odrive::kSetInputVel) {
      float v = 1.f, t = 1.f;
      REQUIRE(odrive::decode_set_input_vel(x.f, &v, &t) == odrive::Decode::ok);
      CHECK(v == 0.f);
    }
  }
  CHECK(b->sim.axis(0).state() == odrive::kStateIdle);
  // An explicit re-arm starts again on the new time base.
  b->sim.axis(1).set_heartbeats(true);
  REQUIRE(s.rearm(hc.t));
  for (int i = 0; i < 300 && s.phase() != StreamPhase::running; ++i) cycle(2000);
  CHECK(s.phase() == StreamPhase::running);
  CHECK(s.faults() == 0);
}

// Found with the above: a clock stepping back 2 s *during* a cycle (between step()'s start and
// run()'s next deadline) made run() sleep until the old deadline: 2 s without a step, with
// only the drives' own watchdogs as a guard. run() now steps again at once, and that step
// latches clock-backwards.
TEST_CASE("regression: run() does not sleep out a clock that went back during a cycle") {
  struct JumpClock final : Clock {
    std::int64_t t = 1'000'000;
    std::int64_t true_now = 1'000'000;  // the drives' time: monotonic
    std::int64_t longest_sleep_us = 0;
    OdriveBench* bench = nullptr;
    std::int64_t now_us() const override { return t; }
    bool sleep_until_us(std::int64_t deadline_us) override {
      if (deadline_us <= t) return true;
      const std::int64_t d = deadline_us - t;
      if (d > longest_sleep_us) longest_sleep_us = d;
      for (std::int64_t s = 0; s < d; s += 1000) {  // the drives run while the host sleeps
        true_now += std::min<std::int64_t>(1000, d - s);
        bench->true_now = true_now;
        bench->sim_poll(true_now);
      }
      t = deadline_us;
      return true;
    }
  } clock;
  Scenario sc;
  sc.cfg.period_us = 2000;
  sc.cfg.turns_per_unit[0] = sc.cfg.turns_per_unit[1] = 0.5;
  sc.cfg.max_vel_turns_per_s = 2.0;
  sc.cfg.max_accel_turns_per_s2 = 20.0;
  sc.cfg.goal_tolerance_units = 0.0;
  auto b = std::make_unique<OdriveBench>(clock, sc, 3.0, 3.0);
  b->true_now = clock.true_now;
  clock.bench = b.get();
  // The field moves the host clock back 2 s on its 300th call (while running).
  struct JumpingField {
    JumpClock* clock;
    int calls = 0;
    bool operator()(const double* x, double* v) {
      if (++calls == 300) clock->t -= 2'000'000;
      v[0] = -x[0];
      v[1] = -x[1];
      return true;
    }
  } field{&clock};
  Streamer<2, JumpingField> s(b->host, b->drives, field, sc.cfg);
  const StopReason why = s.run(clock, nullptr, 10'000'000);
  CHECK(why == StopReason::fault);
  CHECK((s.faults() & kDriveFaultClock) != 0);
  CHECK(field.calls == 300);                       // no further field evaluation after the jump
  CHECK(clock.longest_sleep_us <= sc.cfg.period_us);  // never slept out the jump
}
