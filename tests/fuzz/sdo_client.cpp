// fuzz target sdo_client — the expedited SDO client (sdo_client.hpp) driven by arbitrary
// replies. The bytes choose the timeout and then a sequence of operations: start() of a new
// write list (any node id, up to 10 writes — more than the capacity of 8 —, colliding
// index:sub pairs, invalid sizes) while idle or in the middle of another list; replies on
// 0x580+N to the outstanding write (ack, abort with any code), acks with the wrong sub, index
// or node, duplicated acks of the previous write, upload replies, any command specifier
// (segmented, toggle bits), wrong lengths, RTR/extended/FD flags; arbitrary frames; poll(),
// cancel(), a new timeout (0, negative, huge); time steps (small, large, jumps to INT64_MAX,
// times handed out backwards); transmit failures; build_cia402_startup() of any settings.
// Asserts (checked against the frame bytes, not against the codec):
//  * a write completes only on a classic 8-byte frame from 0x580+N with cs 0x60 echoing the
//    outstanding index:sub; then the next write of the list goes out, byte for byte, or the
//    list is done; an abort ends the list only if it echoes the outstanding index:sub, with
//    its code; anything else leaves the state and step as they were and counts exactly one of
//    stale / malformed; nothing is accepted while not busy;
//  * start(): an invalid node is tx_failed, an empty list done, otherwise busy with the first
//    write on the wire (tx_failed when the bus refuses it); SdoWriteList::add() refuses exactly
//    a full list or a size outside 1..4;
//  * never hangs: with monotonic time a request outstanding after poll() is younger than the
//    timeout; at the end, one poll past the timeout finishes every busy list (timed_out, code
//    0x05040000, an abort of that object sent to the server);
//  * busy ⇒ step within the list and index:sub those of that write; at most one request per
//    operation; `requests` counts the requests on the wire; every counter only grows;
//  * build_cia402_startup(): true exactly for valid node ids and a list large enough, then
//    33 writes (4 without PDO maps).
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "can_support.hpp"
#include "fuzz_support.hpp"
#include "roam/port/can_frame.hpp"
#include "roam/port/canopen_codec.hpp"
#include "roam/port/loopback_transport.hpp"
#include "roam/port/sdo_client.hpp"

namespace {

using namespace roam::port;
namespace co = roam::port::canopen;
using roam_fuzz::ByteReader;
using roam_fuzz::hex;

constexpr int kCapacity = 8;

enum class Op : std::uint8_t { start, reply, frame, poll, time, cancel, timeout, tx, startup, count };
const char* op_name(Op op) {
  static const char* names[] = {"start", "reply", "frame", "poll", "time", "cancel", "set_timeout", "tx", "startup"};
  return names[int(op)];
}

std::int64_t any_timeout(ByteReader& in) {
  const std::uint8_t t = in.byte();
  switch (t % 6u) {
    case 0: return 100'000;
    case 1: return std::int64_t(in.raw<std::uint16_t>()) * 10;
    case 2: return in.raw<std::int64_t>();  // negative and huge included
    case 3: return 0;
    case 4: return std::numeric_limits<std::int64_t>::max();
    default: return 1'000;
  }
}

/// The request frame the client must send for a write (expedited download, size indicated).
CanFrame download_of(std::uint8_t node, const SdoWrite& w) {
  CanFrame f = roam_fuzz::data_frame(co::kCobSdoRx + node, 8);
  f.data[0] = std::uint8_t(0x23 | ((4 - w.size) << 2));
  roam_fuzz::put_u16(f.data + 1, w.index);
  f.data[3] = w.sub;
  const std::uint32_t v = w.size >= 4 ? w.value : w.value & ((1u << (8 * w.size)) - 1u);
  roam_fuzz::put_u32(f.data + 4, v);
  return f;
}

void check_startup_builder(ByteReader& in) {
  Cia402Startup s;
  const std::uint8_t b = in.byte();
  s.node_id = (b & 1u) ? in.byte() : 2;
  s.master_node_id = (b & 2u) ? in.byte() : 1;
  s.master_heartbeat_timeout_ms = (b & 4u) ? in.raw<std::uint16_t>() : 0;
  s.producer_heartbeat_ms = in.raw<std::uint16_t>();
  s.mode = std::int8_t(in.byte());
  s.abort_connection_option = in.raw<std::int16_t>();
  s.rpdo_timeout_ms = in.raw<std::uint16_t>();
  s.map_pdos = b & 8u;
  const bool nodes = co::valid_node(s.node_id) && co::valid_node(s.master_node_id);
  const int writes = s.map_pdos ? kCia402StartupWrites : 4;
  SdoWriteList<40> big;
  SdoWriteList<kCapacity> small;
  const bool ok_big = build_cia402_startup(s, &big);
  const bool ok_small = build_cia402_startup(s, &small);
  ROAM_FUZZ_CHECK(ok_big == nodes, "build_cia402_startup: wrong result for a large list");
  ROAM_FUZZ_CHECK(ok_small == (nodes && writes <= kCapacity), "build_cia402_startup: wrong result for a small list");
  if (ok_big) {
    ROAM_FUZZ_CHECK(big.size() == writes, "build_cia402_startup: " + std::to_string(big.size()) + " writes");
    for (int i = 0; i < big.size(); ++i) {
      ROAM_FUZZ_CHECK(big[i].size >= 1 && big[i].size <= 4, "start-up write with an invalid size");
    }
    const SdoWrite& last = big[big.size() - 1];
    ROAM_FUZZ_CHECK(last.index == 0x6007 && last.value == std::uint16_t(s.abort_connection_option), "last start-up write");
  }
}

void run(ByteReader& in) {
  LoopbackBus<2, 16> bus;
  auto& sniffer = bus.endpoint(1);
  std::int64_t timeout = any_timeout(in);
  SdoClient<kCapacity> client(bus.endpoint(0), timeout);
  roam_fuzz::FuzzTime time(1'000'000);
  roam_fuzz::TxFaults tx_faults;
  // What the harness knows: the node of the last start(), its list, when the outstanding write went out.
  std::uint8_t node = 0;
  std::vector<SdoWrite> list;
  std::int64_t sent_time = 0;

  int ops = 0;
  while (!in.empty() && ops++ < 300) {
    const Op op = Op(in.byte() % std::uint8_t(Op::count));
    const std::int64_t now = time.now();
    const SdoResult before = client.result();
    const SdoCounters counters = client.counters();
    const bool tx_ok = tx_faults.works();
    bool returned = false;
    CanFrame f;
    bool frame_op = false;
    SdoWriteList<kCapacity> new_list;
    std::vector<SdoWrite> new_items;
    std::uint8_t new_node = 0;

    switch (op) {
      case Op::start: {
        const std::uint8_t b = in.byte();
        new_node = (b & 0x80u) ? in.byte() : std::uint8_t(1 + in.byte() % co::kMaxNodeId);
        const int count = in.byte() % 11;
        for (int i = 0; i < count; ++i) {
          const std::uint8_t k = in.byte();
          SdoWrite w;
          static const std::uint16_t indices[] = {0x6060, 0x1017, 0x1400, 0x1600};
          w.index = (k & 1u) ? in.raw<std::uint16_t>() : indices[(k >> 1) & 3u];
          w.sub = (k & 8u) ? in.byte() : std::uint8_t((k >> 4) & 1u);
          w.value = in.raw<std::uint32_t>();
          w.size = (k & 0x20u) ? std::uint8_t(in.byte() % 6) : std::uint8_t(1 + ((k >> 6) & 3u));
          const bool want = new_list.size() < kCapacity && w.size >= 1 && w.size <= 4;
          const bool added = new_list.add(w.index, w.sub, w.value, w.size);
          ROAM_FUZZ_CHECK(added == want, "SdoWriteList::add: accepted " + std::to_string(added) +
                                             " with size " + std::to_string(w.size));
          if (added) new_items.push_back(w);
        }
        ROAM_FUZZ_CHECK(new_list.size() == int(new_items.size()), "SdoWriteList size");
        returned = client.start(new_node, new_list, now);
        node = new_node;
        list = new_items;
        break;
      }
      case Op::reply: {
        // Replies built around the write the harness knows is outstanding (or was last).
        const SdoWrite w = list.empty() ? SdoWrite{} : list[std::size_t(before.step) < list.size() ? std::size_t(before.step) : 0];
        const std::uint8_t b = in.byte();
        f = roam_fuzz::data_frame(co::kCobSdoTx + node, 8);
        std::uint8_t cs = 0x60;
        std::uint16_t index = w.index;
        std::uint8_t sub = w.sub;
        switch (b % 12u) {
          case 0: case 1: case 2: break;                                    // the ack
          case 3: cs = 0x80; roam_fuzz::put_u32(f.data + 4, in.raw<std::uint32_t>()); break;  // abort
          case 4: sub = std::uint8_t(sub + 1 + in.byte() % 255); break;      // wrong sub
          case 5: index = std::uint16_t(index ^ (1u + in.raw<std::uint16_t>() % 0xFFFFu)); break;  // wrong index
          case 6: f.id = co::kCobSdoTx + std::uint8_t(node + 1 + in.byte() % 127); break;  // another node
          case 7: cs = std::uint8_t(0x43 | (in.byte() & 0x0C)); f.data[4] = in.byte(); break;  // upload reply
          case 8: cs = in.byte(); for (int i = 4; i < 8; ++i) f.data[i] = in.byte(); break;  // any cs
          case 9: {  // the ack of the previous write (a duplicate or late reply)
            const SdoWrite& p = list.empty() || before.step == 0 ? w : list[std::size_t(before.step - 1)];
            index = p.index;
            sub = p.sub;
            break;
          }
          case 10: f.len = std::uint8_t(in.byte()); break;  // ack with any length
          default: f.flags = in.byte(); break;             // ack with any flags
        }
        f.data[0] = cs;
        roam_fuzz::put_u16(f.data + 1, index);
        f.data[3] = sub;
        frame_op = true;
        break;
      }
      case Op::frame:
        f = roam_fuzz::any_frame(in, now);
        frame_op = true;
        break;
      case Op::poll:
        client.poll(now);
        break;
      case Op::time:
        time.op(in);
        break;
      case Op::cancel:
        client.cancel();
        break;
      case Op::timeout:
        timeout = any_timeout(in);
        client.set_timeout_us(timeout);
        break;
      case Op::tx:
        tx_faults.apply(in.byte(), bus);
        break;
      case Op::startup:
        check_startup_builder(in);
        break;
      case Op::count:
        break;
    }
    if (frame_op) returned = client.on_frame(f, now);

    const SdoResult& r = client.result();
    const SdoCounters& c = client.counters();
    const std::vector<CanFrame> tx = roam_fuzz::capture(sniffer);
    const auto ctx = [&] { return std::string("op ") + std::to_string(ops) + " " + op_name(op) + " (" +
                            sdo_status_name(before.status) + " step " + std::to_string(before.step) + " -> " +
                            sdo_status_name(r.status) + " step " + std::to_string(r.step) + ")" +
                            (frame_op ? " frame " + hex(f) : std::string()); };

#ifdef ROAM_FUZZ_TRACE
    // Triage: build with -DROAM_FUZZ_TRACE to see every operation and what it sent.
    std::fprintf(stderr, "%s\n", ctx().c_str());
    for (const CanFrame& g : tx) std::fprintf(stderr, "  tx %s\n", hex(g).c_str());
#endif
    ROAM_FUZZ_MONOTONE(counters, c, requests);
    ROAM_FUZZ_MONOTONE(counters, c, acks);
    ROAM_FUZZ_MONOTONE(counters, c, aborts);
    ROAM_FUZZ_MONOTONE(counters, c, timeouts);
    ROAM_FUZZ_MONOTONE(counters, c, stale_replies);
    ROAM_FUZZ_MONOTONE(counters, c, malformed);
    ROAM_FUZZ_MONOTONE(counters, c, tx_failures);
    int downloads = 0;
    for (const CanFrame& g : tx) {
      ROAM_FUZZ_CHECK(is_valid(g) && is_classic_standard_data(g) && g.id == co::kCobSdoRx + node && g.len == 8,
                      ctx() + ": sent " + hex(g));
      if (g.data[0] != 0x80) ++downloads;
    }
    ROAM_FUZZ_CHECK(tx.size() <= 1, ctx() + ": more than one frame in one operation");
    ROAM_FUZZ_CHECK(c.requests - counters.requests == std::uint64_t(downloads), ctx() + ": requests miscounted");
    if (downloads == 1) sent_time = now;

    if (op == Op::start) {
      if (!co::valid_node(node)) {
        ROAM_FUZZ_CHECK(!returned && r.status == SdoStatus::tx_failed && tx.empty(), ctx() + ": invalid node started");
      } else if (list.empty()) {
        ROAM_FUZZ_CHECK(returned && r.status == SdoStatus::done && tx.empty(), ctx() + ": empty list not done");
      } else if (tx_ok) {
        ROAM_FUZZ_CHECK(returned && r.status == SdoStatus::busy && r.step == 0 && tx.size() == 1 &&
                            roam_fuzz::same_frame(tx[0], download_of(node, list[0])),
                        ctx() + ": the first write is not on the wire");
      } else {
        ROAM_FUZZ_CHECK(!returned && r.status == SdoStatus::tx_failed && tx.empty(), ctx() + ": unsent first write not tx_failed");
      }
    } else if (frame_op) {
      const bool ours = node != 0 && !(f.flags & kFlagExtended) && f.id == co::kCobSdoTx + node;
      ROAM_FUZZ_CHECK(returned == ours, ctx() + ": on_frame returned " + std::to_string(returned));
      const bool well_formed = is_classic_standard_data(f) && f.len == 8;
      const bool echoes = well_formed && roam_fuzz::get_u16(f.data + 1) == before.index && f.data[3] == before.sub;
      const bool ack = ours && before.status == SdoStatus::busy && echoes && f.data[0] == 0x60;
      const bool abort = ours && before.status == SdoStatus::busy && echoes && f.data[0] == 0x80;
      const std::uint64_t counted = (c.acks - counters.acks) + (c.aborts - counters.aborts) +
                                    (c.stale_replies - counters.stale_replies) + (c.malformed - counters.malformed);
      ROAM_FUZZ_CHECK(counted == (ours ? 1u : 0u), ctx() + ": a reply not counted exactly once");
      if (ack) {
        ROAM_FUZZ_CHECK(c.acks == counters.acks + 1, ctx() + ": a matching ack not counted");
        const int next = before.step + 1;
        if (next >= int(list.size())) {
          ROAM_FUZZ_CHECK(r.status == SdoStatus::done && tx.empty(), ctx() + ": the last ack does not finish the list");
        } else if (tx_ok) {
          ROAM_FUZZ_CHECK(r.status == SdoStatus::busy && r.step == next && tx.size() == 1 &&
                              roam_fuzz::same_frame(tx[0], download_of(node, list[std::size_t(next)])),
                          ctx() + ": the next write is not on the wire");
        } else {
          ROAM_FUZZ_CHECK(r.status == SdoStatus::tx_failed && r.step == next, ctx() + ": unsent write not tx_failed");
        }
      } else if (abort) {
        ROAM_FUZZ_CHECK(r.status == SdoStatus::aborted && r.code == roam_fuzz::get_u32(f.data + 4) && tx.empty() &&
                            c.aborts == counters.aborts + 1 && r.step == before.step,
                        ctx() + ": a matching abort does not end the list with its code");
      } else {
        ROAM_FUZZ_CHECK(r.status == before.status && r.step == before.step && r.code == before.code && tx.empty(),
                        ctx() + ": a reply that does not match the request changed the client");
        ROAM_FUZZ_CHECK(c.acks == counters.acks && c.aborts == counters.aborts, ctx() + ": a non-matching reply counted as ack/abort");
      }
    } else if (op == Op::poll) {
      // The client's own rule is `now - sent > timeout`; time going backwards only postpones it.
      const bool expired = before.status == SdoStatus::busy && now - sent_time > timeout;
      if (expired) {
        ROAM_FUZZ_CHECK(r.status == SdoStatus::timed_out && r.code == co::kSdoAbortTimeout && c.timeouts == counters.timeouts + 1,
                        ctx() + ": an expired request did not time out");
        if (tx_ok) {
          ROAM_FUZZ_CHECK(tx.size() == 1 && tx[0].data[0] == 0x80 && roam_fuzz::get_u16(tx[0].data + 1) == before.index &&
                              tx[0].data[3] == before.sub && roam_fuzz::get_u32(tx[0].data + 4) == co::kSdoAbortTimeout,
                          ctx() + ": no abort sent to the server on the time-out");
        }
      } else {
        ROAM_FUZZ_CHECK(r.status == before.status && tx.empty(), ctx() + ": poll changed a request that had not expired");
      }
    } else if (op == Op::cancel) {
      ROAM_FUZZ_CHECK(r.status == (before.status == SdoStatus::busy ? SdoStatus::idle : before.status) && tx.empty(),
                      ctx() + ": cancel");
    } else {
      ROAM_FUZZ_CHECK(r.status == before.status && r.step == before.step && tx.empty(), ctx() + ": changed by an unrelated op");
    }

    if (r.status == SdoStatus::busy) {
      ROAM_FUZZ_CHECK(r.step >= 0 && r.step < int(list.size()) && r.index == list[std::size_t(r.step)].index &&
                          r.sub == list[std::size_t(r.step)].sub,
                      ctx() + ": busy on a write that is not in the list");
      if (op == Op::poll && time.monotonic()) {
        ROAM_FUZZ_CHECK(now - sent_time <= timeout, ctx() + ": outstanding past its timeout");
      }
    }
    if (r.status == SdoStatus::done && before.status != SdoStatus::done) {
      ROAM_FUZZ_CHECK((op == Op::start && list.empty()) || (frame_op && c.acks == counters.acks + 1),
                      ctx() + ": done without the last ack");
    }
  }

  // Never hangs: past the timeout every busy list ends.
  if (client.busy() && timeout >= 0 && sent_time <= std::numeric_limits<std::int64_t>::max() - timeout - 1) {
    const std::int64_t late = sent_time + timeout + 1;
    const std::int64_t t = late > time.now() ? late : time.now();
    client.poll(t);
    ROAM_FUZZ_CHECK(!client.busy() && client.result().status == SdoStatus::timed_out, "a request outlived its timeout");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  run(in);
  return 0;
}
