#pragma once
// The ways out that arrive from outside the process's own logic. SIGINT and SIGTERM ask for a
// stop: the first sets a flag the scenario polls, so the process leaves through its safe stop
// (exit 0, "signal"); a second one while that runs restores the default action, so a stop that
// hangs can still be broken. An exception that reaches std::terminate in any thread trips the
// fault latch (the loops then render the safe state: zero master force, the slave held), gives
// them a few cycles to send it, and aborts.

#include "vfreg/robot/rt/fault.hpp"

namespace vfreg::robot {

void install_stop_signals();
int stop_signal();  // the signal that asked for a stop; 0: none (async-signal-safe to read)
// The latch std::terminate trips before the process aborts (null: none).
void install_terminate_handler(rt::FaultLatch* latch);

}  // namespace vfreg::robot
