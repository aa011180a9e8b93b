#pragma once
// Real-time priority for the threads of the CAN path where the process may have it (a robot console
// usually may; otherwise they stay on the default scheduler). The control thread (ControlLoop)
// takes SCHED_FIFO at half the maximum priority; the CAN I/O thread one above it, so that frames
// are moved as soon as they arrive. Plain POSIX.

namespace cdhm::can {

/// Priority offsets above the control thread's (half of SCHED_FIFO's maximum).
inline constexpr int kControlThreadPriority = 0;
inline constexpr int kIoThreadPriority = 1;

/// Puts the calling thread under SCHED_FIFO at half the maximum priority plus `offset`; false when
/// the process may not (nothing changes then).
bool setRealtimePriority(int offset);

/// Scoped: SCHED_FIFO for the calling thread while it lives (if allowed), the previous policy
/// after.
class ScopedRealtimePriority {
 public:
  explicit ScopedRealtimePriority(int offset);
  ~ScopedRealtimePriority();
  ScopedRealtimePriority(const ScopedRealtimePriority&) = delete;
  ScopedRealtimePriority& operator=(const ScopedRealtimePriority&) = delete;
  bool active() const { return m_active; }

 private:
  bool m_active = false;
  int m_policy = 0;
  int m_priority = 0;
};

}  // namespace cdhm::can
