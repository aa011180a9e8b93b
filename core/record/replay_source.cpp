#include "core/record/replay_source.h"

#include <algorithm>
#include <cmath>

#include "core/io/json_reader.h"
#include "core/record/recording_loader.h"

namespace cdhm::record {
namespace {
constexpr int kTickMs = 33;  // the panels' refresh rate while playing (≈ 30 Hz)
constexpr std::size_t kMaxSamplesPerTick = 100;  // sampled() per tick at most (4× at 1 kHz: 133)
}  // namespace

ReplaySource::ReplaySource(const model::ArmModel& arm, QObject* parent)
    : QObject(parent), m_arm(arm), m_snapshot(arm), m_scratch(arm) {
  m_timer.setInterval(kTickMs);
  connect(&m_timer, &QTimer::timeout, this, &ReplaySource::tick);
}

const std::vector<double>& ReplaySource::speeds() {
  static const std::vector<double> v = {0.25, 0.5, 1.0, 2.0, 4.0};
  return v;
}

bool ReplaySource::open(const QString& dir, std::string& error) {
  Recording rec;
  try {
    rec = loadRecording(dir.toStdString(), m_arm);
  } catch (const io::InputError& e) {
    error = e.what();
    return false;
  }
  if (rec.rows.empty()) {
    error = dir.toStdString() + "/telemetry.csv: no cycle recorded";
    return false;
  }
  pause();
  m_rec = std::move(rec);
  m_row = 0;
  seek(0.0);
  return true;
}

void ReplaySource::close() {
  pause();
  m_rec = {};
  m_row = 0;
}

double ReplaySource::duration() const {
  return isOpen() ? m_rec.rows.back().t_s - m_rec.rows.front().t_s : 0.0;
}

double ReplaySource::position() const {
  return isOpen() ? m_rec.rows[m_row].t_s - m_rec.rows.front().t_s : 0.0;
}

void ReplaySource::show(std::size_t row) {
  m_row = row;
  snapshotOf(m_rec.rows[row], m_snapshot);
  emit snapshotUpdated(m_snapshot);
  emit positionChanged(position());
}

void ReplaySource::seek(double t_s) {
  if (!isOpen()) return;
  const double t = m_rec.rows.front().t_s + std::clamp(t_s, 0.0, duration());
  // The last cycle at or before t (rows are in time order).
  const auto it = std::upper_bound(m_rec.rows.begin(), m_rec.rows.end(), t,
                                   [](double v, const RecordedCycle& r) { return v < r.t_s; });
  const std::size_t row =
      it == m_rec.rows.begin() ? 0 : static_cast<std::size_t>(it - m_rec.rows.begin()) - 1;
  // The history before it, decimated to what a chart can use, ending at the row itself.
  emit restarted();
  const double from = m_rec.rows[row].t_s - kHistoryS;
  std::size_t first = row;
  while (first > 0 && m_rec.rows[first - 1].t_s >= from) --first;
  const std::size_t count = row - first + 1;
  const std::size_t stride = (count + kMaxHistorySamples - 1) / kMaxHistorySamples;
  for (std::size_t k = first + (count - 1) % stride; k <= row; k += stride) {
    snapshotOf(m_rec.rows[k], m_scratch);
    emit sampled(m_scratch);
  }
  show(row);
  if (playing()) {
    m_play_from_s = position();
    m_clock.restart();
  }
}

void ReplaySource::play() {
  if (!isOpen() || playing()) return;
  if (m_row + 1 >= m_rec.rows.size()) seek(0.0);  // at the end: from the start again
  m_play_from_s = position();
  m_clock.start();
  m_timer.start();
  emit playingChanged(true);
}

void ReplaySource::pause() {
  if (!playing()) return;
  m_timer.stop();
  emit playingChanged(false);
}

void ReplaySource::setSpeed(double factor) {
  if (!std::isfinite(factor)) return;
  // From here on at the new speed (the time played so far is kept).
  if (playing()) {
    m_play_from_s = position();
    m_clock.restart();
  }
  m_speed = std::clamp(factor, 0.25, 4.0);
}

void ReplaySource::tick() {
  if (!isOpen()) return;
  // Where the playback should be now, and every cycle on the way there.
  const double target =
      m_rec.rows.front().t_s + m_play_from_s + m_clock.elapsed() / 1000.0 * m_speed;
  std::size_t last = m_row;
  while (last + 1 < m_rec.rows.size() && m_rec.rows[last + 1].t_s <= target) ++last;
  if (last != m_row) {
    const std::size_t count = last - m_row;
    const std::size_t stride = (count + kMaxSamplesPerTick - 1) / kMaxSamplesPerTick;
    for (std::size_t k = m_row + 1 + (count - 1) % stride; k <= last; k += stride) {
      snapshotOf(m_rec.rows[k], m_scratch);
      emit sampled(m_scratch);
    }
    show(last);
  }
  if (last + 1 >= m_rec.rows.size()) pause();  // the end
}

}  // namespace cdhm::record
