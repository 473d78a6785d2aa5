#include "roam/port/linux/stop_signals.hpp"

#include <signal.h>

#include <cerrno>

namespace roam::port {

namespace {
std::atomic<bool> g_stop{false};
volatile sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop.store(true, std::memory_order_relaxed);
}
}  // namespace

static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag must be signal-safe");

int install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: sleeps return early
  // SIGHUP (the terminal or ssh session closed) and SIGQUIT (Ctrl-\) would otherwise end the
  // process without the stop: the drives would keep their last command until their watchdog.
  const int signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
  for (int sig : signals) {
    if (sigaction(sig, &sa, nullptr) != 0) return errno;
  }
  return 0;
}

std::atomic<bool>& stop_flag() { return g_stop; }
int stop_signal() { return int(g_signal); }

}  // namespace roam::port
