// The loopback bus, the frame checks, the cycle statistics and the Linux error-frame decoder.
#include <doctest/doctest.h>

#include <linux/can/error.h>

#include <cstdint>
#include <random>
#include <vector>
#include <algorithm>

#include "roam/port/can_frame.hpp"
#include "roam/port/cycle_stats.hpp"
#include "roam/port/linux/socketcan_transport.hpp"
#include "roam/port/loopback_transport.hpp"

using namespace roam::port;

TEST_CASE("frame validity") {
  CanFrame f;
  f.id = 0x7FF;
  f.len = 8;
  CHECK(is_valid(f));
  f.id = 0x800;
  CHECK_FALSE(is_valid(f));
  f.flags = kFlagExtended;
  CHECK(is_valid(f));
  f.id = 0x20000000;
  CHECK_FALSE(is_valid(f));
  f = CanFrame{};
  f.len = 9;
  CHECK_FALSE(is_valid(f));
  f.flags = kFlagFd;
  CHECK_FALSE(is_valid(f));
  f.len = 12;
  CHECK(is_valid(f));
  f.len = 64;
  CHECK(is_valid(f));
  f.flags = kFlagFd | kFlagRemote;
  CHECK_FALSE(is_valid(f));
  f = CanFrame{};
  f.flags = kFlagBitRateSwitch;
  CHECK_FALSE(is_valid(f));
}

TEST_CASE("loopback: delivered to the others, not echoed; overflow and faults counted") {
  LoopbackBus<3, 4> bus;
  CanFrame f;
  f.id = 0x123;
  f.len = 2;
  f.data[0] = 0xAB;
  REQUIRE(bus.endpoint(0).send(f) == TxStatus::ok);
  CanFrame r;
  CHECK(bus.endpoint(0).receive(&r, 0) == RxStatus::timeout);
  for (int e = 1; e <= 2; ++e) {
    REQUIRE(bus.endpoint(e).receive(&r, 1000) == RxStatus::frame);
    CHECK(r.id == 0x123);
    CHECK(r.data[0] == 0xAB);
    CHECK(bus.endpoint(e).receive(&r, 0) == RxStatus::timeout);
  }
  for (int i = 0; i < 6; ++i) {
    f.data[0] = std::uint8_t(i);
    bus.endpoint(0).send(f);
  }
  CHECK(bus.endpoint(1).counters().rx_overflow_drops == 2);
  for (int i = 0; i < 4; ++i) {  // FIFO order, the first four kept
    REQUIRE(bus.endpoint(1).receive(&r, 0) == RxStatus::frame);
    CHECK(r.data[0] == i);
  }
  f.len = 9;
  CHECK(bus.endpoint(0).send(f) == TxStatus::invalid);
  f.len = 1;
  bus.endpoint(0).set_tx_blocked(true);
  CHECK(bus.endpoint(0).send(f) == TxStatus::would_block);
  CHECK(bus.endpoint(0).counters().tx_enobufs == 1);
  bus.endpoint(0).set_tx_blocked(false);
  bus.set_bus_off(0);
  CHECK(bus.endpoint(0).state() == BusState::bus_off);
  CHECK(bus.endpoint(0).send(f) == TxStatus::bus_off);
  CHECK(bus.endpoint(0).counters().bus_off_events == 1);
  CHECK(bus.endpoint(0).counters().tx_dropped == 3);
  bus.recover(0);
  CHECK(bus.endpoint(0).state() == BusState::error_active);
  CHECK(bus.endpoint(0).send(f) == TxStatus::ok);
}

TEST_CASE("cycle statistics against a sorted sample") {
  std::mt19937 rng(3);
  std::exponential_distribution<double> d(1.0 / 40.0);
  CycleStats s;
  std::vector<std::int64_t> v;
  for (int i = 0; i < 20000; ++i) {
    const auto x = std::int64_t(d(rng)) + (i % 1000 == 0 ? 3000 : 0);
    v.push_back(x);
    s.add(x);
  }
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (auto x : v) sum += double(x);
  CHECK(s.count() == v.size());
  CHECK(s.mean_us() == doctest::Approx(sum / double(v.size())));
  CHECK(s.max_us() == v.back());
  const std::int64_t p99 = v[std::size_t(0.99 * double(v.size())) - 1];
  CHECK(s.percentile_us(0.99) >= p99);
  CHECK(s.percentile_us(0.99) <= p99 + 1);
  const std::int64_t p50 = v[v.size() / 2 - 1];
  CHECK(std::abs(s.percentile_us(0.5) - p50) <= 1);
  CHECK(s.percentile_us(1.0) == v.back());
  CycleStats empty;
  CHECK(empty.percentile_us(0.99) == 0);
}

TEST_CASE("Linux error frames: bus-off, controller state, overflow, restart") {
  BusState st = BusState::error_active;
  TransportCounters c;
  std::uint8_t data[8] = {};
  data[1] = CAN_ERR_CRTL_RX_WARNING;
  apply_error_frame(CAN_ERR_CRTL, data, 8, &st, &c);
  CHECK(st == BusState::error_warning);
  CHECK(c.controller_warnings == 1);
  data[1] = CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_OVERFLOW;
  apply_error_frame(CAN_ERR_CRTL, data, 8, &st, &c);
  CHECK(st == BusState::error_passive);
  CHECK(c.controller_passive == 1);
  CHECK(c.controller_overflows == 1);
  data[1] = 0;
  apply_error_frame(CAN_ERR_BUSOFF, data, 8, &st, &c);
  apply_error_frame(CAN_ERR_BUSOFF, data, 8, &st, &c);  // the same state: one event
  CHECK(st == BusState::bus_off);
  CHECK(c.bus_off_events == 1);
  apply_error_frame(CAN_ERR_RESTARTED, data, 8, &st, &c);
  CHECK(st == BusState::error_active);
  CHECK(c.restarts == 1);
  apply_error_frame(CAN_ERR_ACK | CAN_ERR_LOSTARB, data, 0, &st, &c);
  CHECK(st == BusState::error_active);
  CHECK(c.error_frames == 6);
}
