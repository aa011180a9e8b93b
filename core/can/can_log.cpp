#include "core/can/can_log.h"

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
  return true;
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
  std::fwrite(line.data(), 1, n + 1, m_file);
  ++m_lines;
}

void CandumpLog::flush() {
  if (m_file) std::fflush(m_file);
}

bool CandumpLog::failed() const { return m_file && std::ferror(m_file) != 0; }

void CandumpLog::close() {
  if (!m_file) return;
  std::fclose(m_file);
  m_file = nullptr;
}

}  // namespace cdhm::can
