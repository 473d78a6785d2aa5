// roam/port/sim/drain.hpp — the receive loop of the simulated drives: take what is waiting on
// the drive side of the bus, hand every frame to every simulated node, then let each node
// advance and send what is due. At most kMaxFramesPerPoll frames per call, so a flood cannot
// stall the simulation. No heap.
//
//   roam::port::sim::poll_nodes(transport, nodes, count, now_us);  // Node: on_frame(f, now, tx), step(now, tx)
#ifndef ROAM_PORT_SIM_DRAIN_HPP_INCLUDED
#define ROAM_PORT_SIM_DRAIN_HPP_INCLUDED

#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/transport.hpp"

namespace roam::port::sim {

inline constexpr int kMaxFramesPerPoll = 4096;

/// Receives without waiting until the queue is empty (or kMaxFramesPerPoll frames):
/// on_frame(frame) for each. Returns the number of frames.
template <class OnFrame>
int drain(Transport& transport, OnFrame&& on_frame) {
  CanFrame f;
  int n = 0;
  for (; n < kMaxFramesPerPoll; ++n) {
    if (transport.receive(&f, 0) != RxStatus::frame) break;
    on_frame(f);
  }
  return n;
}

/// One simulation tick of `count` nodes sharing a transport: every frame to every node, then
/// each node's step.
template <class Node>
void poll_nodes(Transport& transport, Node* nodes, int count, std::int64_t now_us) {
  drain(transport, [&](const CanFrame& f) {
    for (int i = 0; i < count; ++i) nodes[i].on_frame(f, now_us, transport);
  });
  for (int i = 0; i < count; ++i) nodes[i].step(now_us, transport);
}

}  // namespace roam::port::sim

#endif  // ROAM_PORT_SIM_DRAIN_HPP_INCLUDED
