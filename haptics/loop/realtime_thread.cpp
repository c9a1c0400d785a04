#include "haptics/loop/realtime_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace telenano::haptics {

std::string request_fifo_scheduling(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  return err == 0 ? "SCHED_FIFO priority " + std::to_string(priority)
                  : std::string("SCHED_OTHER (SCHED_FIFO not permitted: ") + std::strerror(err) + ")";
}

}  // namespace telenano::haptics
