#pragma once
// A bounded single-producer / single-consumer ring of plain values: push() fails when full, pop()
// when empty; neither blocks nor allocates after construction. The hand-over between the CAN I/O
// thread and the control thread (core/runtime has its own for commands; core/can must not depend
// on core/runtime).

#include <atomic>
#include <cstddef>
#include <vector>

namespace cdhm::can {

template <typename T>
class SpscRing {
 public:
  explicit SpscRing(std::size_t capacity) : m_slots(capacity + 1) {}

  /// Producer side. @note real-time safe.
  bool push(const T& value) {
    const std::size_t head = m_head.load(std::memory_order_relaxed);
    const std::size_t next = head + 1 == m_slots.size() ? 0 : head + 1;
    if (next == m_tail.load(std::memory_order_acquire)) return false;
    m_slots[head] = value;
    m_head.store(next, std::memory_order_release);
    return true;
  }
  /// Consumer side. @note real-time safe.
  bool pop(T& out) {
    const std::size_t tail = m_tail.load(std::memory_order_relaxed);
    if (tail == m_head.load(std::memory_order_acquire)) return false;
    out = m_slots[tail];
    m_tail.store(tail + 1 == m_slots.size() ? 0 : tail + 1, std::memory_order_release);
    return true;
  }
  std::size_t capacity() const { return m_slots.size() - 1; }

 private:
  std::vector<T> m_slots;
  alignas(64) std::atomic<std::size_t> m_head{0};
  alignas(64) std::atomic<std::size_t> m_tail{0};
};

}  // namespace cdhm::can
