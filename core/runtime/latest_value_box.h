#pragma once
// A single-writer / single-reader "newest value" box: a triple buffer. The writer never waits and
// never allocates; the reader gets the newest complete value or keeps its previous one. Values are
// copy-assigned, so preallocate them (sized Eigen vectors assign without allocating).

#include <array>
#include <atomic>
#include <cstdint>

namespace cdhm::runtime {

template <typename T>
class LatestValueBox {
 public:
  /// All three slots start as copies of `initial` (sizes fixed from here on).
  explicit LatestValueBox(const T& initial = T()) : m_slots{initial, initial, initial} {}

  /// Writer side: the slot to fill. @note real-time safe.
  T& writeSlot() { return m_slots[m_back]; }
  /// Writer side: publishes the filled slot. @note real-time safe, wait-free.
  void publish() {
    const std::uint8_t prev = m_middle.exchange(static_cast<std::uint8_t>(m_back | kFresh), std::memory_order_acq_rel);
    m_back = prev & kIndex;
  }

  /// Reader side: takes the newest published value if there is one; returns whether it changed.
  bool update() {
    if (!(m_middle.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint8_t prev = m_middle.exchange(m_front, std::memory_order_acq_rel);
    m_front = prev & kIndex;
    return true;
  }
  /// Reader side: the value taken by the last update().
  const T& read() const { return m_slots[m_front]; }

 private:
  static constexpr std::uint8_t kFresh = 0x4, kIndex = 0x3;
  std::array<T, 3> m_slots;
  std::uint8_t m_back = 0, m_front = 1;
  std::atomic<std::uint8_t> m_middle{2};
};

}  // namespace cdhm::runtime
