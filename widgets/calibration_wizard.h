#pragma once
// Sensor calibration wizard (Arm → Calibrate sensors…), three pages in one dialog like the
// connection dialog: (1) where the (reference angle, ADC count) pairs come from: collected on a
// simulator of the console's arm file (the collector the console hands it: sim_collection's
// collectJointByJoint, off the GUI thread, with progress and cancel; offered only while the console
// runs the simulated arm) or read from a pairs
// CSV (core/calibration/pairs_csv); (2) every sensor's fit (core/calibration/sensor_fit): status,
// figures, rejected points and a residual plot; a poor fit is used only when its own "accept"
// box is ticked, a refused sensor blocks saving with its reason; (3) the calibration file
// (toCalibrationFile) written to a chosen path. The running session's sensor mappings cannot be
// changed at run time (session::Session keeps its model), so the wizard saves only and says how
// the arm file takes the file in. docs/calibration.md.

#include <QDialog>
#include <QFutureWatcher>
#include <QString>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "core/calibration/arm_calibration.h"
#include "core/calibration/collection.h"
#include "core/model/arm_model.h"
#include "widgets/bounded_spin_box.h"

class QCheckBox;
class QChart;
class QChartView;
class QFormLayout;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QScatterSeries;
class QStackedWidget;
class QTableWidget;
class QValueAxis;

namespace cdhm::widgets {

class CalibrationWizard : public QDialog {
  Q_OBJECT
 public:
  enum Page { kSourcePage = 0, kSensorsPage = 1, kSavePage = 2 };

  /// For the console's arm `arm`; `simulated`: the console runs the simulated arm (collection with
  /// `collect` is offered; none given: never). `wiring`: each sensor's board and channel, recorded
  /// in the file (calibration::wiringOf the arm file's `can` section; empty: not recorded).
  CalibrationWizard(const model::ArmModel& arm, bool simulated, calibration::Collector collect,
                    std::vector<calibration::SensorWiring> wiring = {}, QWidget* parent = nullptr);
  /// Cancels a running collection and waits for it (at most one joint's sweep, ≈ 1 s).
  ~CalibrationWizard() override;

  /// What the console runs on now (collection on the simulator only on the simulated arm).
  void setSimulatedAvailable(bool simulated);
  bool simulatedAvailable() const { return m_simulated; }
  /// The sweep of a collection (tests: a shorter one). Its `sensors` are ignored: every axis is
  /// swept, one joint at a time.
  void setCollectionOptions(const calibration::SimCollectionOptions& options);

  // Page 1: the pairs.
  /// The CSV path field (Browse… fills it).
  void setPairsPath(const QString& path);
  /// Reads and fits the pairs of the path field; on an error stays on page 1 with the message
  /// (file, line, reason) and no calibration. True when fitted (then on page 2).
  bool loadPairs();
  /// Starts the collection on the simulator (if available and none is running).
  void startCollection();
  /// Asks a running collection to stop; it stops within a control cycle of simulated time.
  void cancelCollection();
  bool collecting() const;
  /// The flag-poor threshold of the fit (residual RMS in degrees).
  void setMaxResidualDeg(double deg);

  // Page 2: the sensors.
  /// The fit shown, or nullptr before any (or after a failed load).
  const calibration::ArmCalibration* calibration() const {
    return m_calibration ? &*m_calibration : nullptr;
  }
  void selectSensor(int sensor);
  int selectedSensor() const;
  /// The list's text of a sensor ("joint 1 alpha — usable").
  QString sensorItemText(int sensor) const;
  /// Accepts (or not) the poor fit of `sensor` (the per-sensor box); ignored for other sensors.
  void setAcceptPoor(int sensor, bool accept);
  std::vector<int> acceptedPoor() const { return {m_accepted.begin(), m_accepted.end()}; }
  /// Why nothing can be saved now (refused sensors, poor ones not accepted); empty: it can.
  QString saveBlockedReason() const;
  /// What the arm file's "sensors": {"calibration_file": …} must say for the file being saved: the
  /// path relative to the arm file's directory where the file is in it, otherwise absolute.
  QString armFileReference() const;
  QScatterSeries* usedSeries() const { return m_used; }
  QScatterSeries* rejectedSeries() const { return m_rejected_series; }
  /// The figure labels of the selected sensor by name ("gain", "offset", "rms", "maxError",
  /// "resolution", "span", "points"), the flags/refusal text, the accept box.
  QString figureText(const QString& name) const;
  QString problemText() const;
  QCheckBox* acceptBox() const { return m_accept; }

  // Page 3: the file.
  void setSavePath(const QString& path);
  /// Writes the calibration file to the path field. False (nothing written) while saving is
  /// blocked or when the file cannot be written, with the reason in the status line.
  bool save();

  int currentPage() const;
  void setPage(int page);
  QPushButton* button(const QString& object_name) const;
  /// The status line of the current page (errors, progress, "Wrote …").
  QString statusText() const;

 signals:
  /// A calibration file was written.
  void saved(const QString& path);

 protected:
  void changeEvent(QEvent* e) override;
  void reject() override;

 private:
  struct Collected;
  QWidget* buildSourcePage();
  QWidget* buildSensorsPage();
  QWidget* buildSavePage();
  void retranslate();
  void showStatus(QLabel* label, const QString& text, bool error);
  void fit(const calibration::ArmPoints& points, const QString& method, const QString& source);
  void collectionFinished();
  void showSensors();
  void showSensor(int sensor);
  void showFigures(const calibration::SensorFit& f);
  void showProblem(int sensor, const calibration::SensorFit& f);
  std::vector<bool> showRejected(const calibration::SensorFit& f, std::size_t count);
  void plotResiduals(int sensor, const calibration::SensorFit& f, const std::vector<calibration::CalibrationPoint>& points,
                     const std::vector<bool>& rejected);
  void updateButtons();
  QString sensorLabel(int sensor) const;
  QString statusWord(int sensor) const;
  QString summary() const;
  calibration::FitOptions fitOptions() const;

  model::ArmModel m_arm;
  bool m_simulated;
  calibration::Collector m_collect_on_sim;
  std::vector<calibration::SensorWiring> m_wiring;
  calibration::SimCollectionOptions m_collection_options;
  calibration::ArmPoints m_points;
  std::optional<calibration::ArmCalibration> m_calibration;
  std::set<int> m_accepted;
  QString m_method, m_source;
  QFutureWatcher<std::shared_ptr<Collected>> m_watcher;
  bool m_collecting = false;  // from the start until the finished signal is handled

  QStackedWidget* m_pages;
  QLabel* m_title;
  // Page 1
  QLabel *m_sim_text, *m_csv_text, *m_threshold_label, *m_source_status;
  QPushButton *m_collect, *m_cancel, *m_browse_pairs, *m_load;
  QLineEdit* m_pairs_path;
  QProgressBar* m_progress;
  BoundedSpinBox* m_max_residual;
  // Page 2
  QLabel *m_summary, *m_problem, *m_blocked, *m_rejected_label;
  QListWidget* m_list;
  QFormLayout* m_figures;
  std::vector<QLabel*> m_figure_values;
  QCheckBox *m_accept, *m_whole_range;
  QChart* m_chart;
  QChartView* m_chart_view;
  QScatterSeries *m_used, *m_rejected_series;
  QValueAxis *m_axis_x, *m_axis_y;
  QTableWidget* m_rejected;
  // Page 3
  QLabel *m_save_summary, *m_use_text, *m_path_label, *m_save_status;
  QLineEdit* m_save_path;
  QPushButton *m_browse_save, *m_save;
  // All pages
  QPushButton *m_back, *m_next, *m_close;
};

}  // namespace cdhm::widgets
