#pragma once
// Waiting in Qt tests: processes events until a condition holds or a wall-clock timeout passes.
// The timeout only keeps a broken run from hanging; what a test asserts about time is counted in
// control cycles or simulated time.

#include <QElapsedTimer>
#include <QTest>
#include <functional>

namespace cdhm::test {

inline bool waitFor(const std::function<bool()>& done, double timeout_s) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > timeout_s * 1000) return false;
    QTest::qWait(10);
  }
  return true;
}

}  // namespace cdhm::test
