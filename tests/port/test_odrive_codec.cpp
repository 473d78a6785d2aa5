// The ODrive CAN Simple codec: the worked frames of docs/can.md §1.2 byte for byte, round
// trips, and every kind of malformed input rejected.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>

#include "roam/port/odrive_codec.hpp"

using namespace roam::port;

namespace {
void check_bytes(const CanFrame& f, std::uint32_t id, std::initializer_list<int> bytes) {
  CHECK(f.id == id);
  REQUIRE(f.len == bytes.size());
  CHECK(f.flags == 0);
  int i = 0;
  for (const int b : bytes) {
    CAPTURE(i);
    CHECK(int(f.data[i]) == b);
    ++i;
  }
}
CanFrame frame(std::uint32_t id, std::initializer_list<int> bytes) {
  CanFrame f;
  f.id = id;
  f.len = std::uint8_t(bytes.size());
  int i = 0;
  for (const int b : bytes) f.data[i++] = std::uint8_t(b);
  return f;
}
}  // namespace

TEST_CASE("ODrive IDs: node_id << 5 | cmd_id") {
  CHECK(odrive::make_id(3, odrive::kSetInputVel) == 0x06D);
  CHECK(odrive::make_id(0x3F, 0x1F) == 0x7FF);
  CHECK(odrive::make_id(0, odrive::kHeartbeat) == 0x001);
  for (int node = 0; node <= 0x3F; ++node) {
    for (int cmd = 0; cmd <= 0x1F; ++cmd) {
      const std::uint32_t id = odrive::make_id(std::uint8_t(node), std::uint8_t(cmd));
      REQUIRE(id <= kCanStandardIdMask);
      REQUIRE(odrive::node_of(id) == node);
      REQUIRE(odrive::command_of(id) == cmd);
    }
  }
}

TEST_CASE("worked frames of docs/can.md 1.2, node 3") {
  CanFrame f;
  SUBCASE("06D#0000C03F00000000 = Set_Input_Vel 1.5 turn/s") {
    REQUIRE(odrive::encode_set_input_vel(3, 1.5f, 0.f, &f));
    check_bytes(f, 0x06D, {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0x00, 0x00});
  }
  SUBCASE("067#08000000 = Set_Axis_State closed loop") {
    REQUIRE(odrive::encode_set_axis_state(3, odrive::kStateClosedLoop, &f));
    check_bytes(f, 0x067, {0x08, 0x00, 0x00, 0x00});
  }
  SUBCASE("06B#0200000002000000 = velocity control, vel-ramp input") {
    REQUIRE(odrive::encode_set_controller_mode(3, odrive::kControlVelocity, odrive::kInputVelRamp, &f));
    check_bytes(f, 0x06B, {0x02, 0, 0, 0, 0x02, 0, 0, 0});
  }
  SUBCASE("061#0000000008000000 = heartbeat, no error, closed loop") {
    odrive::Heartbeat hb;
    REQUIRE(odrive::decode_heartbeat(frame(0x061, {0, 0, 0, 0, 8, 0, 0, 0}), &hb) == odrive::Decode::ok);
    CHECK(hb.node_id == 3);
    CHECK(hb.axis_error == 0);
    CHECK(hb.axis_state == odrive::kStateClosedLoop);
    hb.axis_state = odrive::kStateClosedLoop;
    REQUIRE(odrive::encode_heartbeat(3, hb, &f));
    check_bytes(f, 0x061, {0, 0, 0, 0, 8, 0, 0, 0});
  }
  SUBCASE("069#000044410000C03F = estimates 12.25 turn, 1.5 turn/s") {
    odrive::EncoderEstimates e;
    REQUIRE(odrive::decode_encoder_estimates(frame(0x069, {0, 0, 0x44, 0x41, 0, 0, 0xC0, 0x3F}), &e) ==
            odrive::Decode::ok);
    CHECK(e.node_id == 3);
    CHECK(e.pos_turns == 12.25f);
    CHECK(e.vel_turns_per_s == 1.5f);
    REQUIRE(odrive::encode_encoder_estimates(3, 12.25f, 1.5f, &f));
    check_bytes(f, 0x069, {0, 0, 0x44, 0x41, 0, 0, 0xC0, 0x3F});
  }
}

TEST_CASE("the other commands: layout and lengths") {
  CanFrame f;
  REQUIRE(odrive::encode_set_limits(1, 2.0f, 10.0f, &f));  // 2.0f = 0x40000000, 10.0f = 0x41200000
  check_bytes(f, 0x02F, {0, 0, 0, 0x40, 0, 0, 0x20, 0x41});
  REQUIRE(odrive::encode_estop(1, &f));
  check_bytes(f, 0x022, {});
  REQUIRE(odrive::encode_clear_errors(1, &f));
  check_bytes(f, 0x038, {0});
  REQUIRE(odrive::encode_set_axis_state(0, odrive::kStateIdle, &f));
  check_bytes(f, 0x007, {1, 0, 0, 0});
  REQUIRE(odrive::encode_set_input_vel(0, -1.0f, 0.f, &f));  // -1.0f = 0xBF800000
  check_bytes(f, 0x00D, {0, 0, 0x80, 0xBF, 0, 0, 0, 0});
  odrive::Heartbeat hb;
  hb.axis_error = 0x800;
  hb.axis_state = odrive::kStateIdle;
  REQUIRE(odrive::encode_heartbeat(2, hb, &f));
  check_bytes(f, 0x041, {0x00, 0x08, 0, 0, 1, 0, 0, 0});  // WATCHDOG_TIMER_EXPIRED, IDLE
}

TEST_CASE("round trips over random values") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> val(-1e6f, 1e6f);
  std::uniform_int_distribution<int> node(0, 0x3F);
  std::uniform_int_distribution<std::uint32_t> word;
  CanFrame f;
  for (int i = 0; i < 2000; ++i) {
    const auto n = std::uint8_t(node(rng));
    const float a = val(rng), b = val(rng);
    float ra = 0, rb = 0;
    REQUIRE(odrive::encode_set_input_vel(n, a, b, &f));
    REQUIRE(odrive::decode_set_input_vel(f, &ra, &rb) == odrive::Decode::ok);
    REQUIRE(ra == a);
    REQUIRE(rb == b);
    REQUIRE(odrive::node_of(f.id) == n);
    REQUIRE(odrive::encode_set_limits(n, a, b, &f));
    REQUIRE(odrive::decode_set_limits(f, &ra, &rb) == odrive::Decode::ok);
    REQUIRE((ra == a && rb == b));
    odrive::EncoderEstimates e;
    REQUIRE(odrive::encode_encoder_estimates(n, a, b, &f));
    REQUIRE(odrive::decode_encoder_estimates(f, &e) == odrive::Decode::ok);
    REQUIRE((e.pos_turns == a && e.vel_turns_per_s == b && e.node_id == n));
    const std::uint32_t s = word(rng);
    std::uint32_t rs = 0;
    REQUIRE(odrive::encode_set_axis_state(n, s, &f));
    REQUIRE(odrive::decode_set_axis_state(f, &rs) == odrive::Decode::ok);
    REQUIRE(rs == s);
    std::int32_t cm = 0, im = 0;
    REQUIRE(odrive::encode_set_controller_mode(n, std::int32_t(s), -std::int32_t(s & 0xFFFF), &f));
    REQUIRE(odrive::decode_set_controller_mode(f, &cm, &im) == odrive::Decode::ok);
    REQUIRE((cm == std::int32_t(s) && im == -std::int32_t(s & 0xFFFF)));
    odrive::Heartbeat hb, rhb;
    hb.axis_error = word(rng);
    hb.axis_state = std::uint8_t(s);
    hb.flags[0] = std::uint8_t(s >> 8);
    hb.flags[2] = std::uint8_t(s >> 16);
    REQUIRE(odrive::encode_heartbeat(n, hb, &f));
    REQUIRE(odrive::decode_heartbeat(f, &rhb) == odrive::Decode::ok);
    REQUIRE((rhb.axis_error == hb.axis_error && rhb.axis_state == hb.axis_state &&
             rhb.flags[0] == hb.flags[0] && rhb.flags[2] == hb.flags[2] && rhb.node_id == n));
  }
}

TEST_CASE("encoders refuse what must not reach the wire") {
  CanFrame f;
  f.id = 0x123;
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (const float b : bad) {
    CHECK_FALSE(odrive::encode_set_input_vel(3, b, 0.f, &f));
    CHECK_FALSE(odrive::encode_set_input_vel(3, 0.f, b, &f));
    CHECK_FALSE(odrive::encode_set_limits(3, b, 1.f, &f));
    CHECK_FALSE(odrive::encode_encoder_estimates(3, b, 1.f, &f));
  }
  CHECK(f.id == 0x123);  // untouched
  CHECK_FALSE(odrive::encode_set_input_vel(64, 1.f, 0.f, &f));
  CHECK_FALSE(odrive::encode_set_axis_state(200, 8, &f));
  CHECK_FALSE(odrive::encode_estop(64, &f));
}

TEST_CASE("decoders reject malformed frames") {
  CanFrame good;
  REQUIRE(odrive::encode_encoder_estimates(5, 1.f, 2.f, &good));
  odrive::EncoderEstimates e;
  odrive::Heartbeat hb;
  for (int len = 0; len <= 8; ++len) {
    CanFrame f = good;
    f.len = std::uint8_t(len);
    CAPTURE(len);
    CHECK((odrive::decode_encoder_estimates(f, &e) == odrive::Decode::ok) == (len == 8));
    f.id = odrive::make_id(5, odrive::kHeartbeat);
    CHECK((odrive::decode_heartbeat(f, &hb) == odrive::Decode::ok) == (len == 8));
    f.id = odrive::make_id(5, odrive::kSetAxisState);
    std::uint32_t s;
    CHECK((odrive::decode_set_axis_state(f, &s) == odrive::Decode::ok) == (len == 4));
  }
  CanFrame f = good;
  f.flags = kFlagRemote;
  CHECK(odrive::decode_encoder_estimates(f, &e) == odrive::Decode::bad_frame);
  f.flags = kFlagExtended;
  CHECK(odrive::decode_encoder_estimates(f, &e) == odrive::Decode::bad_frame);
  f.flags = kFlagFd;
  CHECK(odrive::decode_encoder_estimates(f, &e) == odrive::Decode::bad_frame);
  f.flags = 0;
  f.len = 12;
  CHECK(odrive::decode_encoder_estimates(f, &e) == odrive::Decode::bad_frame);
  CHECK(odrive::decode_heartbeat(good, &hb) == odrive::Decode::wrong_command);
  // NaN and Inf floats arriving from the bus
  f = good;
  f.data[0] = 0x00; f.data[1] = 0x00; f.data[2] = 0xC0; f.data[3] = 0x7F;  // NaN
  CHECK(odrive::decode_encoder_estimates(f, &e) == odrive::Decode::non_finite);
  f.data[2] = 0x80;  // +Inf
  CHECK(odrive::decode_encoder_estimates(f, &e) == odrive::Decode::non_finite);
  float v, t;
  f.id = odrive::make_id(5, odrive::kSetInputVel);
  CHECK(odrive::decode_set_input_vel(f, &v, &t) == odrive::Decode::non_finite);
  CHECK(e.pos_turns == 1.f);  // the last good value, untouched by the rejects
}
