#include "vfreg/robot/safety/stop_signals.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot {
namespace {

std::atomic<int> g_signal{0};
std::atomic<rt::FaultLatch*> g_latch{nullptr};

void on_signal(int sig) {
  int expected = 0;
  if (g_signal.compare_exchange_strong(expected, sig)) return;
  ::signal(sig, SIG_DFL);  // the second one: the default action, now
  ::raise(sig);
}

[[noreturn]] void on_terminate() {
  if (rt::FaultLatch* l = g_latch.load()) {
    l->trip(rt::FaultReason::exception, rt::monotonic_ns());
    std::fputs("vfreg-robot: an exception ended a thread; FAULT (exception), devices to the safe "
               "state\n", stderr);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the loops send it
  }
  std::abort();
}

}  // namespace

void install_stop_signals() {
  struct sigaction a {};
  a.sa_handler = on_signal;
  sigemptyset(&a.sa_mask);
  a.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) ::sigaction(sig, &a, nullptr);
  ::signal(SIGPIPE, SIG_IGN);  // a closed stdout pipe is an error to write, not a way out
}

int stop_signal() {
  return g_signal.load();
}

void install_terminate_handler(rt::FaultLatch* latch) {
  g_latch.store(latch);
  std::set_terminate(on_terminate);
}

}  // namespace vfreg::robot
