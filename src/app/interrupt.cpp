#include "app/interrupt.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace sph::app {

namespace {

std::atomic<int> g_signal{0};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

extern "C" void on_signal(int signal_number) {
  if (g_signal.exchange(signal_number) != 0) {
    // Second signal: leave at once. Finished files were written atomically or flushed row
    // by row, so nothing already complete is corrupted.
    _exit(128 + signal_number);
  }
}

}  // namespace

InterruptScope::InterruptScope() {
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  // No SA_RESTART: a wait for a helper program returns EINTR, so the signal is passed on.
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

int interrupt_signal() {
  return g_signal.load();
}

}  // namespace sph::app
