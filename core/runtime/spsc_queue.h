#pragma once
// A bounded single-producer / single-consumer queue (lock-free ring). push() fails when full, so a
// producer can never block the consumer's thread; nothing allocates after construction.

#include <atomic>
#include <cstddef>
#include <vector>

namespace cdhm::runtime {

template <typename T>
class SpscQueue {
 public:
  explicit SpscQueue(std::size_t capacity) : m_buffer(capacity + 1) {}

  /// Producer side. Returns false (and drops nothing already queued) when the queue is full.
  bool push(const T& value) {
    const std::size_t head = m_head.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) % m_buffer.size();
    if (next == m_tail.load(std::memory_order_acquire)) return false;
    m_buffer[head] = value;
    m_head.store(next, std::memory_order_release);
    return true;
  }
  /// Consumer side. @note real-time safe (T's copy must not allocate).
  bool pop(T& out) {
    const std::size_t tail = m_tail.load(std::memory_order_relaxed);
    if (tail == m_head.load(std::memory_order_acquire)) return false;
    out = m_buffer[tail];
    m_tail.store((tail + 1) % m_buffer.size(), std::memory_order_release);
    return true;
  }
  std::size_t capacity() const { return m_buffer.size() - 1; }

 private:
  std::vector<T> m_buffer;
  std::atomic<std::size_t> m_head{0}, m_tail{0};
};

}  // namespace cdhm::runtime
