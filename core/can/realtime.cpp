#include "core/can/realtime.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstring>

namespace cdhm::can {

bool setRealtimePriority(int priority, std::string* why) {
  sched_param param{};
  param.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO),
                                    sched_get_priority_max(SCHED_FIFO));
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc != 0 && why)
    *why = std::string("SCHED_FIFO ") + std::to_string(param.sched_priority) + ": " +
           std::strerror(rc) + " (needs CAP_SYS_NICE or an RLIMIT_RTPRIO; see docs/reliability.md)";
  return rc == 0;
}

bool runsRealtime() {
  int policy = 0;
  sched_param param{};
  return pthread_getschedparam(pthread_self(), &policy, &param) == 0 && policy == SCHED_FIFO;
}

}  // namespace cdhm::can
