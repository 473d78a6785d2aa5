// roam/port/loopback_transport.hpp — an in-process CAN bus for unit tests: fixed-capacity
// queues, no threads, no sockets, no allocation.
//
//   roam::port::LoopbackBus<2, 256> bus;      // 2 endpoints, 256 frames queued per endpoint
//   roam::port::Transport& host = bus.endpoint(0);
//   roam::port::Transport& drives = bus.endpoint(1);
//   host.send(frame);                          // every *other* endpoint receives it, as on CAN
//   bus.set_bus_off(0);                        // fault injection: endpoint 0 goes bus-off
//
// Contracts: a frame sent by one endpoint is queued at every other endpoint (not echoed to the
// sender); a full queue drops the frame and counts rx_overflow_drops at the receiver (as the
// kernel's SO_RXQ_OVFL). receive() never waits (the timeout is ignored: there is nobody else
// to produce frames while a single-threaded test waits). Not thread-safe.
#ifndef ROAM_PORT_LOOPBACK_TRANSPORT_HPP_INCLUDED
#define ROAM_PORT_LOOPBACK_TRANSPORT_HPP_INCLUDED

#include <cstddef>
#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

template <int kEndpoints, int kQueueDepth>
class LoopbackBus {
  static_assert(kEndpoints >= 2, "a bus needs at least two endpoints");
  static_assert(kQueueDepth >= 1, "queue depth must be positive");

 public:
  class Endpoint final : public Transport {
   public:
    TxStatus send(const CanFrame& frame) override {
      if (!is_valid(frame)) {
        ++counters_.tx_dropped;
        return TxStatus::invalid;
      }
      if (state_ == BusState::bus_off || state_ == BusState::stopped) {
        ++counters_.tx_dropped;
        return TxStatus::bus_off;
      }
      if (tx_blocked_) {
        ++counters_.tx_dropped;
        ++counters_.tx_enobufs;
        return TxStatus::would_block;
      }
      ++counters_.tx_frames;
      bus_->deliver(index_, frame);
      return TxStatus::ok;
    }
    RxStatus receive(CanFrame* out, std::int32_t /*timeout_us*/) override {
      if (count_ == 0) return RxStatus::timeout;
      *out = queue_[head_];
      head_ = (head_ + 1) % kQueueDepth;
      --count_;
      ++counters_.rx_frames;
      return RxStatus::frame;
    }
    BusState state() const override { return state_; }
    const TransportCounters& counters() const override { return counters_; }

    int pending() const { return count_; }
    /// Fault injection: the next sends fail as with a full queue (ENOBUFS).
    void set_tx_blocked(bool blocked) { tx_blocked_ = blocked; }

   private:
    friend class LoopbackBus;
    void push(const CanFrame& frame) {
      if (count_ == kQueueDepth) {
        ++counters_.rx_overflow_drops;
        return;
      }
      queue_[(head_ + count_) % kQueueDepth] = frame;
      ++count_;
    }

    LoopbackBus* bus_ = nullptr;
    int index_ = 0;
    CanFrame queue_[kQueueDepth];
    int head_ = 0;
    int count_ = 0;
    BusState state_ = BusState::error_active;
    bool tx_blocked_ = false;
    TransportCounters counters_;
  };

  LoopbackBus() {
    for (int i = 0; i < kEndpoints; ++i) {
      endpoints_[i].bus_ = this;
      endpoints_[i].index_ = i;
    }
  }
  LoopbackBus(const LoopbackBus&) = delete;
  LoopbackBus& operator=(const LoopbackBus&) = delete;

  Endpoint& endpoint(int i) { return endpoints_[i]; }

  /// Fault injection: endpoint `i` goes bus-off (counted as an event) / recovers (from bus-off
  /// or from set_down()).
  void set_bus_off(int i) {
    Endpoint& e = endpoints_[i];
    if (e.state_ != BusState::bus_off) ++e.counters_.bus_off_events;
    e.state_ = BusState::bus_off;
  }
  void recover(int i) {
    Endpoint& e = endpoints_[i];
    if (e.state_ == BusState::bus_off) ++e.counters_.restarts;
    e.state_ = BusState::error_active;
  }
  /// Fault injection: endpoint `i`'s interface goes down (`ip link set … down`): sends fail,
  /// state stopped, until recover(i).
  void set_down(int i) { endpoints_[i].state_ = BusState::stopped; }
  /// Puts a frame on the bus as if a third party had sent it (malformed ones included: this is
  /// how tests feed garbage to a receiver).
  void inject(const CanFrame& frame, int except_endpoint = -1) { deliver(except_endpoint, frame); }

 private:
  void deliver(int from, const CanFrame& frame) {
    for (int i = 0; i < kEndpoints; ++i) {
      if (i != from) endpoints_[i].push(frame);
    }
  }

  Endpoint endpoints_[kEndpoints];
};

}  // namespace roam::port

#endif  // ROAM_PORT_LOOPBACK_TRANSPORT_HPP_INCLUDED
