#include "core/can/can_log.h"

#include <pthread.h>
#include <sched.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "core/can/candump.h"

namespace cdhm::can {

CandumpLog::~CandumpLog() { close(); }

bool CandumpLog::open(const std::string& path, std::string& error) {
  close();
  m_file = std::fopen(path.c_str(), "w");
  if (!m_file) {
    error = path + ": cannot be written: " + std::strerror(errno);
    return false;
  }
  std::setvbuf(m_file, nullptr, _IOFBF, 1 << 16);
  m_lines = m_skipped = 0;
  m_failed = false;
  m_stop = m_flush = false;
  m_pending.clear();
  m_pending.reserve(1u << 20);
  m_writer = std::thread([this] { writerMain(); });
  // Made by the CAN I/O thread, it would inherit its SCHED_FIFO: back to the ordinary scheduler,
  // where waiting for the disk delays nothing that moves the arm. Set here, before open()
  // returns, so that no line is written at the real-time priority and the name is there to see.
  sched_param ordinary{};
  pthread_setschedparam(m_writer.native_handle(), SCHED_OTHER, &ordinary);
  pthread_setname_np(m_writer.native_handle(), "cdhm-can-log");
  return true;
}

void CandumpLog::writerMain() {
  std::string batch;
  batch.reserve(1u << 20);
  std::unique_lock lock(m_mutex);
  while (true) {
    // Every 100 ms, at a flush, or at the end.
    m_wake.wait_for(lock, std::chrono::milliseconds(100), [this] { return m_stop || m_flush; });
    const bool stop = m_stop, flush = m_flush;
    m_flush = false;
    batch.swap(m_pending);  // both keep their capacity
    lock.unlock();
    if (!batch.empty() && std::fwrite(batch.data(), 1, batch.size(), m_file) != batch.size()) m_failed = true;
    batch.clear();
    if ((flush || stop) && std::fflush(m_file) != 0) m_failed = true;
    if (std::ferror(m_file)) m_failed = true;
    lock.lock();
    if (stop && m_pending.empty()) return;
  }
}

std::int64_t CandumpLog::unixMicrosNow() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void CandumpLog::write(std::string_view interface_name, const Frame& frame) {
  write(interface_name, frame, unixMicrosNow());
}

void CandumpLog::write(std::string_view interface_name, const Frame& frame, std::int64_t unix_us) {
  if (!m_file) return;
  std::array<char, kMaxCandumpLineLength + 1> line{};
  const std::size_t n =
      formatCandumpLine(std::span<char>(line.data(), kMaxCandumpLineLength),
                        static_cast<std::uint64_t>(unix_us / 1000000),
                        static_cast<std::uint32_t>(unix_us % 1000000), interface_name, frame);
  if (n == 0) {
    ++m_skipped;
    return;
  }
  line[n] = '\n';
  {
    std::lock_guard lock(m_mutex);
    if (m_pending.size() + n + 1 > kMaxPendingBytes) {
      ++m_skipped;
      return;
    }
    m_pending.append(line.data(), n + 1);
  }
  ++m_lines;
}

void CandumpLog::flush() {
  if (!m_file) return;
  {
    std::lock_guard lock(m_mutex);
    m_flush = true;
  }
  m_wake.notify_one();
}

bool CandumpLog::failed() const { return m_failed.load(); }

void CandumpLog::close() {
  if (!m_file) return;
  {
    std::lock_guard lock(m_mutex);
    m_stop = true;
  }
  m_wake.notify_one();
  m_writer.join();
  if (std::fclose(m_file) != 0) m_failed = true;
  m_file = nullptr;
}

}  // namespace cdhm::can
