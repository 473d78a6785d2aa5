// roam/port/linux/stop_signals.hpp — SIGINT, SIGTERM, SIGHUP and SIGQUIT as a stop flag for a
// cyclic loop (docs/can.md S9): the handler only sets an atomic flag; the loop sees it within one
// cycle and stops the drives (zero, then idle). SIGKILL cannot be caught: the drive-side
// watchdog covers it (S1). Linux only.
//
//   if (roam::port::install_stop_signals() != 0) ...  // once, before the loop: an error
//   streamer.run(clock, &roam::port::stop_flag(), 0);
//
// The handlers are installed without SA_RESTART, so a blocking sleep returns early (EINTR).
#ifndef ROAM_PORT_LINUX_STOP_SIGNALS_HPP_INCLUDED
#define ROAM_PORT_LINUX_STOP_SIGNALS_HPP_INCLUDED

#include <atomic>

namespace roam::port {

/// Installs the handler for SIGINT, SIGTERM, SIGHUP and SIGQUIT. 0 on success, else errno:
/// then a signal may end the process without the stop, so a caller must not start the loop.
int install_stop_signals();
/// The flag the handlers set (lock-free, so async-signal-safe).
std::atomic<bool>& stop_flag();
/// The last signal that set the flag (0: none).
int stop_signal();

}  // namespace roam::port

#endif  // ROAM_PORT_LINUX_STOP_SIGNALS_HPP_INCLUDED
