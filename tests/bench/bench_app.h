#pragma once
// The one QApplication of cdhm-bench (QT_QPA_PLATFORM defaults to offscreen), made on first use
// by the benchmarks that need Qt's event loop or widgets.

#include <QApplication>

namespace cdhm::bench {

QApplication& app();

}  // namespace cdhm::bench
