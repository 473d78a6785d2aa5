// roam/port/transport.hpp — the CAN transport the port talks through (an interface; the
// Zephyr CAN API and libcanard's platform callbacks have the same shape).
//
//   roam::port::Transport& bus = ...;       // SocketCanTransport, LoopbackBus endpoint, an MCU driver
//   if (bus.send(frame) != roam::port::TxStatus::ok) { /* dropped and counted; never retried */ }
//   roam::port::CanFrame rx;
//   while (bus.receive(&rx, 0) == roam::port::RxStatus::frame) dispatch(rx);   // drain, don't block
//
// Contracts:
//  - send() never blocks and never retries: a frame the driver can't take now is dropped and
//    counted (tx_dropped; tx_enobufs for Linux's ENOBUFS). A stale velocity setpoint sent late
//    is worse than none (docs/can.md S3, S12).
//  - receive() waits at most `timeout_us` (0: poll) and returns only data/remote frames; error
//    frames are decoded by the transport into state() and the counters.
//  - state() is the controller's error state as last reported; bus_off_events counts entries
//    into bus-off, so a consumer notices a bus-off that has already recovered (act on the event).
//  - No allocation, no exceptions. One thread per transport.
#ifndef ROAM_PORT_TRANSPORT_HPP_INCLUDED
#define ROAM_PORT_TRANSPORT_HPP_INCLUDED

#include <cstdint>

#include "roam/port/can_frame.hpp"

namespace roam::port {

enum class TxStatus : std::uint8_t {
  ok,           ///< handed to the driver
  would_block,  ///< queue full: dropped, counted
  invalid,      ///< malformed frame: not sent, counted
  bus_off,      ///< the controller is bus-off or the interface is down: dropped, counted
  error,        ///< other driver error: dropped, counted
};

enum class RxStatus : std::uint8_t {
  frame,    ///< *out holds a frame
  timeout,  ///< nothing within the timeout
  error,    ///< the driver failed (counted); the caller may retry next cycle
};

/// An acceptance filter: a frame passes when (frame.id & mask) == (id & mask) and its
/// extended flag equals `extended` (Zephyr's can_filter, Linux's can_filter).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = kCanStandardIdMask;
  bool extended = false;
};

enum class BusState : std::uint8_t { error_active, error_warning, error_passive, bus_off, stopped };

/// Diagnostics as counters (docs/can.md S18); they only grow.
struct TransportCounters {
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_dropped = 0;   ///< every frame not sent, whatever the reason
  std::uint64_t tx_enobufs = 0;   ///< of which ENOBUFS/EAGAIN (queue full)
  std::uint64_t rx_frames = 0;
  std::uint64_t rx_overflow_drops = 0;  ///< frames the kernel/driver dropped (SO_RXQ_OVFL)
  std::uint64_t rx_malformed = 0;       ///< frames received that were not well formed
  std::uint64_t rx_errors = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t controller_warnings = 0;  ///< entries into error-warning
  std::uint64_t controller_passive = 0;   ///< entries into error-passive
  std::uint64_t controller_overflows = 0; ///< controller RX/TX buffer overflows
  std::uint64_t tx_timeouts = 0;          ///< TX-timeout error frames (a frame never went out)
  std::uint64_t restarts = 0;             ///< controller restarted after bus-off
};

class Transport {
 public:
  virtual TxStatus send(const CanFrame& frame) = 0;
  virtual RxStatus receive(CanFrame* out, std::int32_t timeout_us) = 0;
  virtual BusState state() const = 0;
  virtual const TransportCounters& counters() const = 0;

 protected:
  ~Transport() = default;  // not owned through this interface
};

inline const char* bus_state_name(BusState s) {
  switch (s) {
    case BusState::error_active: return "error-active";
    case BusState::error_warning: return "error-warning";
    case BusState::error_passive: return "error-passive";
    case BusState::bus_off: return "bus-off";
    case BusState::stopped: return "stopped";
  }
  return "?";
}

}  // namespace roam::port

#endif  // ROAM_PORT_TRANSPORT_HPP_INCLUDED
