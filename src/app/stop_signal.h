// Ctrl-C and SIGTERM for long commands (render, bench): the first asks the work to stop
// after what is in flight, which the command then saves; a second exits at once (130).
#pragma once

#include <atomic>

namespace ot::app {

// Installs the handlers for SIGINT and SIGTERM and returns the flag they set.
const std::atomic<bool>& install_stop_handlers();

}  // namespace ot::app
