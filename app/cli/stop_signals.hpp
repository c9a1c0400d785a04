// SIGINT and SIGTERM as a request to stop (docs/rig.md "Safety"): the
// handler only sets a flag; the command that drives hardware polls it,
// leaves its loop and unwinds normally, so every slave's destructor leaves
// its outputs safe (z retracted, the tip withdrawn). A second signal of the
// same kind ends the process at once.
#pragma once

#include <atomic>

namespace telenano::app {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& stop_on_signals();

}  // namespace telenano::app
