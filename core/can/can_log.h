#pragma once
// The CAN log: every frame sent and received, one line each, in the exact candump format of
// protocol.md (`(1436509052.249713) can0 185#2700A0860100`), which can-utils' canplayer replays.
// Buffered; one thread writes it (the CAN I/O thread). Plain C++.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "core/can/frame.h"

namespace cdhm::can {

class CandumpLog {
 public:
  CandumpLog() = default;
  ~CandumpLog();
  CandumpLog(const CandumpLog&) = delete;
  CandumpLog& operator=(const CandumpLog&) = delete;

  /// Creates (truncates) `path`. False with the reason when it cannot be written.
  bool open(const std::string& path, std::string& error);
  bool isOpen() const { return m_file != nullptr; }
  /// One line, stamped with the wall clock now (Unix time, µs). Unwritable frames are skipped and
  /// counted in skipped(). No allocation.
  void write(std::string_view interface_name, const Frame& frame);
  /// One line with a given stamp (µs since the Unix epoch).
  void write(std::string_view interface_name, const Frame& frame, std::int64_t unix_us);
  void flush();
  void close();
  /// Whether a write or flush to the file has failed (a full disk, a lost file system).
  bool failed() const;

  std::uint64_t lines() const { return m_lines; }
  std::uint64_t skipped() const { return m_skipped; }

  /// Wall clock now, µs since the Unix epoch.
  static std::int64_t unixMicrosNow();

 private:
  std::FILE* m_file = nullptr;
  std::uint64_t m_lines = 0, m_skipped = 0;
};

}  // namespace cdhm::can
