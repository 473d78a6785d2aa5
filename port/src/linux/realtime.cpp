#include "roam/port/linux/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace roam::port {

namespace {
// Touch a stack region once so the loop does not page-fault into it (after mlockall).
void prefault_stack() {
  constexpr int kBytes = 64 * 1024;
  unsigned char buf[kBytes];
  std::memset(buf, 0, sizeof buf);
  asm volatile("" : : "r"(buf) : "memory");  // keep the writes
}
}  // namespace

RealtimeResult setup_realtime(const RealtimeRequest& request) {
  RealtimeResult r;
  if (request.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
      prefault_stack();
    } else {
      r.mlock_errno = errno;
    }
  }
  if (request.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = request.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) == 0) {
      r.sched_fifo = true;
    } else {
      r.sched_errno = errno;
    }
  }
  return r;
}

}  // namespace roam::port
