#pragma once
// A fixed ring of the last N events a single-threaded producer raised, numbered from 0, that any
// number of readers on the same thread take in order by keeping their own next number: the
// sensor-consistency monitor's warnings, the control cycle's transitions, the observer's events.
// No allocation; a reader that fell more than N behind skips ahead to the oldest kept.

#include <array>
#include <cstddef>
#include <cstdint>

namespace cdhm::model {

template <class T, std::size_t N>
class EventRing {
 public:
  /// The slot of the next event (overwriting the oldest); the count advances.
  T& push() {
    T& slot = m_items[m_count % N];
    ++m_count;
    return slot;
  }
  void push(const T& item) { push() = item; }
  /// The event numbered `next`, if there is one; advances `next`.
  bool take(std::uint64_t& next, T& out) const {
    if (next >= m_count) return false;
    if (m_count - next > N) next = m_count - N;
    out = m_items[next % N];
    ++next;
    return true;
  }
  std::uint64_t count() const { return m_count; }

 private:
  std::array<T, N> m_items{};
  std::uint64_t m_count = 0;
};

}  // namespace cdhm::model
