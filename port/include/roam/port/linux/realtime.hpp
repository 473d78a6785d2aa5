// roam/port/linux/realtime.hpp — optional real-time setup of the calling thread before a
// cyclic loop (docs/can.md S14): SCHED_FIFO, mlockall, a pre-faulted stack. Linux only.
//
//   const roam::port::RealtimeResult rt = roam::port::setup_realtime({50, true});
//   if (rt.sched_errno) ... // e.g. EPERM without CAP_SYS_NICE / rtprio limit: runs, not RT
//
// Each step is attempted independently; the result says which failed (errno values), so a
// program can run without privileges and report it. Call before the loop, never in it.
#ifndef ROAM_PORT_LINUX_REALTIME_HPP_INCLUDED
#define ROAM_PORT_LINUX_REALTIME_HPP_INCLUDED

namespace roam::port {

struct RealtimeRequest {
  int fifo_priority = 0;     // 1..99: SCHED_FIFO at this priority; 0: leave the scheduler
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) and pre-fault the stack
};

struct RealtimeResult {
  bool sched_fifo = false;
  bool memory_locked = false;
  int sched_errno = 0;
  int mlock_errno = 0;
};

RealtimeResult setup_realtime(const RealtimeRequest& request);

}  // namespace roam::port

#endif  // ROAM_PORT_LINUX_REALTIME_HPP_INCLUDED
