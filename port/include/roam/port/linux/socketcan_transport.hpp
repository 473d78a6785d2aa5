// roam/port/linux/socketcan_transport.hpp — roam::port::Transport on a Linux SocketCAN raw
// socket (can0, vcan0, ...). Linux only.
//
//   roam::port::CanFilter filters[] = {{0x001, 0x7FF}, {0x009, 0x7FF}};   // only the IDs in use
//   roam::port::SocketCanOptions opt;
//   opt.filters = filters; opt.filter_count = 2;
//   roam::port::SocketCanTransport can;
//   if (const int err = can.open("vcan0", opt)) { /* errno value: strerror(err) */ }
//
// What open() sets up (docs/can.md S6, S11-S13, S15, S17):
//  - a non-blocking CAN_RAW socket bound to the interface; CAN_RAW_FILTER with the given
//    filters (none given: everything);
//  - CAN_RAW_ERR_FILTER for bus-off, controller problems (warning, passive, overflow),
//    restarts, TX timeouts, lost arbitration, protocol/transceiver and ACK errors: decoded into
//    state() and the counters, never returned as frames;
//  - SO_RXQ_OVFL: the kernel's drop count arrives with each frame (rx_overflow_drops);
//  - SO_TIMESTAMPNS: each frame's kernel reception time, converted to CLOCK_MONOTONIC µs
//    (CanFrame::timestamp_us), so feedback age is measured from arrival, not from reading;
//  - SO_SNDBUF: sized for sndbuf_frames frames in flight when given (the worst burst the
//    configuration can send in one cycle: arming, a stop of every drive; the kernel doubles
//    the value asked and charges each frame's whole buffer, its truesize: 768 bytes on
//    x86-64 Linux 6.1, so kSndbufBytesPerFrame = 1024 leaves a margin; open() fails
//    with ENOBUFS when the kernel grants less: raise net.core.wmem_max), else the smallest
//    (unless sndbuf_bytes says otherwise: 4608 bytes, 6 classic frames). A full queue makes
//    write() fail at once (EAGAIN/ENOBUFS), the frame is dropped and counted, never retried —
//    no ENOBUFS storm, and the backlog is at most one burst (S3, S12). On a real interface the
//    driver queue (txqueuelen, 10 by default for CAN) must hold the burst too;
//  - optionally CAN FD (fd_frames): reads accept both CAN_MTU and CANFD_MTU sizes.
// The class owns the socket (closed by close() or the destructor); no allocation after open().
#ifndef ROAM_PORT_LINUX_SOCKETCAN_TRANSPORT_HPP_INCLUDED
#define ROAM_PORT_LINUX_SOCKETCAN_TRANSPORT_HPP_INCLUDED

#include <cstdint>

#include "roam/port/can_frame.hpp"
#include "roam/port/transport.hpp"

namespace roam::port {

struct SocketCanOptions {
  const CanFilter* filters = nullptr;
  int filter_count = 0;          // 0: receive every ID
  bool fd_frames = false;
  bool receive_own = false;      // CAN_RAW_RECV_OWN_MSGS (TX confirmation)
  int rcvbuf_bytes = 0;          // 0: the kernel default
  int sndbuf_bytes = -1;         // -1: the minimum (fail fast); 0: the kernel default
  int sndbuf_frames = 0;         // > 0: room for this many frames in flight (overrides sndbuf_bytes)
};

/// What the kernel charges the send buffer per frame, with margin (see above).
inline constexpr int kSndbufBytesPerFrame = 1024;

class SocketCanTransport final : public Transport {
 public:
  SocketCanTransport() = default;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;
  ~SocketCanTransport();

  /// 0 on success, else the errno value of the step that failed (the socket is closed).
  int open(const char* iface, const SocketCanOptions& options);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  /// errno of the last failed send/receive (0: none yet).
  int last_errno() const { return last_errno_; }
  /// The send buffer the kernel granted (bytes, SO_SNDBUF as read back), and the frames in
  /// flight it holds (granted / kSndbufBytesPerFrame).
  int sndbuf_bytes() const { return sndbuf_granted_; }
  int sndbuf_frames() const { return sndbuf_granted_ / kSndbufBytesPerFrame; }

  TxStatus send(const CanFrame& frame) override;
  RxStatus receive(CanFrame* out, std::int32_t timeout_us) override;
  BusState state() const override { return state_; }
  const TransportCounters& counters() const override { return counters_; }

 private:
  int fd_ = -1;
  bool fd_frames_ = false;
  int last_errno_ = 0;
  int sndbuf_granted_ = 0;
  std::uint32_t kernel_drops_ = 0;  // the last SO_RXQ_OVFL value (cumulative, wraps)
  bool have_kernel_drops_ = false;
  BusState state_ = BusState::error_active;
  TransportCounters counters_;
};

/// Applies one Linux error frame (can_id with CAN_ERR_FLAG, 8 data bytes as in
/// <linux/can/error.h>) to a bus state and counters. Pure; used by SocketCanTransport.
void apply_error_frame(std::uint32_t can_id, const std::uint8_t* data, std::uint8_t len,
                       BusState* state, TransportCounters* counters);

}  // namespace roam::port

#endif  // ROAM_PORT_LINUX_SOCKETCAN_TRANSPORT_HPP_INCLUDED
