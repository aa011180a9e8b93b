#pragma once
// A QCanBusDevice for tests of the failure paths virtualcan cannot produce (platform-notes):
// bus-off and other error frames, write errors (a full transmit queue), a device that never
// connects, one that refuses, one that drops its connection. Lives in whatever thread creates it,
// like a real one.

#include <QCanBusDevice>
#include <QCanBusFrame>
#include <QMutex>
#include <QMutexLocker>
#include <QVariant>
#include <atomic>
#include <vector>

namespace cdhm::test {

class FakeCanDevice : public QCanBusDevice {
 public:
  enum class Connect { kAtOnce, kNever, kRefuse };
  explicit FakeCanDevice(Connect mode = Connect::kAtOnce, QString refusal = "No such device")
      : m_mode(mode), m_refusal(std::move(refusal)) {}

  bool writeFrame(const QCanBusFrame& frame) override {
    if (state() != ConnectedState) return false;
    if (fail_writes.load()) {
      setError("No buffer space available", WriteError);
      return false;
    }
    {
      QMutexLocker lock(&m_mutex);
      m_written.push_back(frame);
    }
    emit framesWritten(1);
    return true;
  }
  QString interpretErrorFrame(const QCanBusFrame& frame) override {
    return (frame.error() & QCanBusFrame::BusOffError) ? QString("bus off")
                                                       : QString("controller problem");
  }

  // Device thread only (call through QtCanTransport::runInIoThread).
  void receive(const QCanBusFrame& frame) { enqueueReceivedFrames({frame}); }
  void busOff() {
    QCanBusFrame e(QCanBusFrame::ErrorFrame);
    e.setError(QCanBusFrame::BusOffError);
    enqueueReceivedFrames({e});
  }
  void errorPassive() {
    QCanBusFrame e(QCanBusFrame::ErrorFrame);
    e.setError(QCanBusFrame::ControllerError);
    enqueueReceivedFrames({e});
  }
  void dropConnection() { setState(UnconnectedState); }

  // Any thread.
  std::vector<QCanBusFrame> written() {
    QMutexLocker lock(&m_mutex);
    return m_written;
  }
  std::atomic<bool> fail_writes{false};

 protected:
  bool open() override {
    switch (m_mode) {
      case Connect::kAtOnce:
        setState(ConnectedState);
        return true;
      case Connect::kNever:
        return true;  // stays "connecting", like virtualcan without a server
      case Connect::kRefuse:
        setError(m_refusal, ConnectionError);
        return false;
    }
    return false;
  }
  void close() override { setState(UnconnectedState); }

 private:
  Connect m_mode;
  QString m_refusal;
  QMutex m_mutex;
  std::vector<QCanBusFrame> m_written;
};

}  // namespace cdhm::test
