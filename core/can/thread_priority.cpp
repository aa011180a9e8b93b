#include "core/can/thread_priority.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>

namespace cdhm::can {

bool setRealtimePriority(int offset) {
  sched_param param{};
  const int max = sched_get_priority_max(SCHED_FIFO);
  param.sched_priority = std::clamp(std::max(1, max / 2) + offset, 1, max);
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
}

ScopedRealtimePriority::ScopedRealtimePriority(int offset) {
  sched_param old{};
  if (pthread_getschedparam(pthread_self(), &m_policy, &old) != 0) return;
  m_priority = old.sched_priority;
  m_active = setRealtimePriority(offset);
}

ScopedRealtimePriority::~ScopedRealtimePriority() {
  if (!m_active) return;
  sched_param old{};
  old.sched_priority = m_priority;
  pthread_setschedparam(pthread_self(), m_policy, &old);
}

}  // namespace cdhm::can
