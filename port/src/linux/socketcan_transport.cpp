#include "roam/port/linux/socketcan_transport.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace roam::port {

namespace {

constexpr int kMaxFilters = 64;

std::int64_t to_us(const timespec& t) {
  return std::int64_t(t.tv_sec) * 1'000'000 + std::int64_t(t.tv_nsec) / 1000;
}

// Kernel timestamps are CLOCK_REALTIME; the port measures ages on CLOCK_MONOTONIC.
std::int64_t realtime_to_monotonic_us(const timespec& stamp) {
  timespec mono{}, real{};
  clock_gettime(CLOCK_MONOTONIC, &mono);
  clock_gettime(CLOCK_REALTIME, &real);
  const std::int64_t age = to_us(real) - to_us(stamp);
  const std::int64_t now = to_us(mono);
  return age > 0 ? now - age : now;
}

void enter(BusState next, BusState* state, TransportCounters* c) {
  if (next == *state) return;
  if (next == BusState::bus_off) ++c->bus_off_events;
  if (next == BusState::error_warning) ++c->controller_warnings;
  if (next == BusState::error_passive) ++c->controller_passive;
  *state = next;
}

}  // namespace

void apply_error_frame(std::uint32_t can_id, const std::uint8_t* data, std::uint8_t len,
                       BusState* state, TransportCounters* c) {
  ++c->error_frames;
  const std::uint8_t ctrl = len > 1 ? data[1] : 0;
  if (can_id & CAN_ERR_RESTARTED) {
    ++c->restarts;
    *state = BusState::error_active;
  }
  if (can_id & CAN_ERR_TX_TIMEOUT) ++c->tx_timeouts;
  if (can_id & CAN_ERR_CRTL) {
    if (ctrl & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) ++c->controller_overflows;
    if (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      enter(BusState::error_passive, state, c);
    } else if (ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      enter(BusState::error_warning, state, c);
    }
#ifdef CAN_ERR_CRTL_ACTIVE
    if (ctrl & CAN_ERR_CRTL_ACTIVE) enter(BusState::error_active, state, c);
#endif
  }
  if (can_id & CAN_ERR_BUSOFF) enter(BusState::bus_off, state, c);
}

SocketCanTransport::~SocketCanTransport() { close(); }

void SocketCanTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int SocketCanTransport::open(const char* iface, const SocketCanOptions& opt) {
  close();
  if (iface == nullptr || std::strlen(iface) >= IFNAMSIZ || opt.filter_count < 0 ||
      opt.filter_count > kMaxFilters || (opt.filter_count > 0 && opt.filters == nullptr)) {
    return EINVAL;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return errno;
  const auto fail = [fd](int err) {
    ::close(fd);
    return err;
  };
  const int on = 1;
  if (opt.filter_count > 0) {
    can_filter filters[kMaxFilters];
    for (int i = 0; i < opt.filter_count; ++i) {
      const CanFilter& f = opt.filters[i];
      filters[i].can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
      // Match the EFF and RTR bits too: only data frames of the right kind pass.
      filters[i].can_mask = f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                   socklen_t(sizeof(can_filter) * std::size_t(opt.filter_count))) != 0) {
      return fail(errno);
    }
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL |
                                  CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF |
                                  CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    return fail(errno);
  }
  if (opt.fd_frames && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
    return fail(errno);
  }
  if (opt.receive_own &&
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) != 0) {
    return fail(errno);
  }
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) return fail(errno);
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) return fail(errno);
  if (opt.rcvbuf_bytes > 0 &&
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &opt.rcvbuf_bytes, sizeof opt.rcvbuf_bytes) != 0) {
    return fail(errno);
  }
  if (opt.sndbuf_frames < 0 || opt.sndbuf_frames > 1 << 16) return fail(EINVAL);
  const int needed = opt.sndbuf_frames * kSndbufBytesPerFrame;
  if (opt.sndbuf_frames > 0) {
    // The kernel doubles the value (its bookkeeping overhead) and caps it at wmem_max.
    const int ask = (needed + 1) / 2;
    if (setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &ask, sizeof ask) != 0) return fail(errno);
  } else if (opt.sndbuf_bytes != 0) {
    // The kernel rounds up to its minimum: a couple of frames in flight per socket.
    const int bytes = opt.sndbuf_bytes < 0 ? 0 : opt.sndbuf_bytes;
    if (setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes) != 0) return fail(errno);
  }
  int granted = 0;
  socklen_t granted_len = sizeof granted;
  if (getsockopt(fd, SOL_SOCKET, SO_SNDBUF, &granted, &granted_len) != 0) return fail(errno);
  if (granted < needed) return fail(ENOBUFS);  // cannot hold the burst: never silently
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface, IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) != 0) return fail(errno);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) return fail(errno);
  fd_ = fd;
  fd_frames_ = opt.fd_frames;
  sndbuf_granted_ = granted;
  state_ = BusState::error_active;
  have_kernel_drops_ = false;
  return 0;
}

TxStatus SocketCanTransport::send(const CanFrame& frame) {
  if (fd_ < 0) {
    ++counters_.tx_dropped;
    return TxStatus::error;
  }
  const bool fd_frame = (frame.flags & kFlagFd) != 0;
  if (!is_valid(frame) || (fd_frame && !fd_frames_)) {
    ++counters_.tx_dropped;
    return TxStatus::invalid;
  }
  if (state_ == BusState::bus_off) {
    // Nothing queued while bus-off: it would go out, stale, when the bus comes back (S3).
    ++counters_.tx_dropped;
    return TxStatus::bus_off;
  }
  canfd_frame out{};
  out.can_id = frame.id;
  if (frame.flags & kFlagExtended) out.can_id |= CAN_EFF_FLAG;
  if (frame.flags & kFlagRemote) out.can_id |= CAN_RTR_FLAG;
  out.len = frame.len;
  if (fd_frame && (frame.flags & kFlagBitRateSwitch)) out.flags |= CANFD_BRS;
  std::memcpy(out.data, frame.data, frame.len);
  const std::size_t size = fd_frame ? CANFD_MTU : CAN_MTU;
  const ssize_t n = ::write(fd_, &out, size);
  if (n == ssize_t(size)) {
    ++counters_.tx_frames;
    return TxStatus::ok;
  }
  ++counters_.tx_dropped;
  last_errno_ = n < 0 ? errno : EIO;
  if (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK || last_errno_ == ENOBUFS) {
    ++counters_.tx_enobufs;
    return TxStatus::would_block;
  }
  if (last_errno_ == ENETDOWN || last_errno_ == ENXIO || last_errno_ == ENODEV) {
    state_ = BusState::stopped;
    return TxStatus::bus_off;
  }
  return TxStatus::error;
}

RxStatus SocketCanTransport::receive(CanFrame* out, std::int32_t timeout_us) {
  if (fd_ < 0) return RxStatus::error;
  bool waited = timeout_us <= 0;
  for (;;) {
    canfd_frame in{};
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        last_errno_ = errno;
        ++counters_.rx_errors;
        if (errno == ENETDOWN) state_ = BusState::stopped;
        return RxStatus::error;
      }
      if (waited) return RxStatus::timeout;
      pollfd p{fd_, POLLIN, 0};
      const timespec ts{timeout_us / 1'000'000, long(timeout_us % 1'000'000) * 1000};
      const int r = ppoll(&p, 1, &ts, nullptr);
      waited = true;
      if (r < 0 && errno != EINTR) {
        last_errno_ = errno;
        ++counters_.rx_errors;
        return RxStatus::error;
      }
      if (r <= 0) return RxStatus::timeout;
      continue;
    }
    std::int64_t stamp_us = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMPNS) {
        timespec t;
        std::memcpy(&t, CMSG_DATA(c), sizeof t);
        stamp_us = realtime_to_monotonic_us(t);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        if (have_kernel_drops_) counters_.rx_overflow_drops += std::uint32_t(drops - kernel_drops_);
        else counters_.rx_overflow_drops += drops;
        kernel_drops_ = drops;
        have_kernel_drops_ = true;
      }
    }
    const bool classic = n == ssize_t(CAN_MTU);
    if (!classic && !(n == ssize_t(CANFD_MTU) && fd_frames_)) {
      ++counters_.rx_malformed;
      continue;
    }
    if (in.can_id & CAN_ERR_FLAG) {
      apply_error_frame(in.can_id & CAN_ERR_MASK, in.data, in.len > 8 ? 8 : in.len, &state_,
                        &counters_);
      continue;
    }
    CanFrame f;
    f.flags = 0;
    if (in.can_id & CAN_EFF_FLAG) {
      f.flags |= kFlagExtended;
      f.id = in.can_id & CAN_EFF_MASK;
    } else {
      f.id = in.can_id & CAN_SFF_MASK;
    }
    if (classic && (in.can_id & CAN_RTR_FLAG)) f.flags |= kFlagRemote;
    if (!classic) {
      f.flags |= kFlagFd;
      if (in.flags & CANFD_BRS) f.flags |= kFlagBitRateSwitch;
    }
    f.len = in.len;
    if ((classic && f.len > kCanClassicMaxLen) || (!classic && !is_fd_length(f.len))) {
      ++counters_.rx_malformed;
      continue;
    }
    std::memcpy(f.data, in.data, f.len);
    f.timestamp_us = stamp_us;
    ++counters_.rx_frames;
    // A frame arriving means the controller is talking again (vcan never sends RESTARTED).
    if (state_ == BusState::stopped) state_ = BusState::error_active;
    *out = f;
    return RxStatus::frame;
  }
}

}  // namespace roam::port
