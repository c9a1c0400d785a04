// SCHED_FIFO for the calling thread when the system permits it (the haptic
// loop's thread, and the link's threads beside it: docs/network.md), a plain
// thread otherwise.
#pragma once

#include <string>

namespace telenano::haptics {

// E.g. "SCHED_FIFO priority 80" or "SCHED_OTHER (SCHED_FIFO not permitted: ...)".
std::string request_fifo_scheduling(int priority);

}  // namespace telenano::haptics
