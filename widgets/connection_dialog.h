#pragma once
// Connection to a CAN arm (Arm → Connect to CAN arm…): the QtSerialBus plugin (socketcan for the
// real arm, virtualcan for cdhm-armsim), the interfaces the arm file's buses run on (the same
// syntax as `cdhm run --hardware` and `cdhm-console --can`), the connect timeout, and a CAN log
// file (every frame, candump format, as `--can-log`; empty: none). Connect asks for
// the switch (signal) once the fields are valid; Simulated arm asks to go back. It only asks: the
// console does the switch and tells the dialog what it runs on.

#include <QDialog>
#include <QStringList>

class QComboBox;
class QFormLayout;
class QLabel;
class QCheckBox;
class QLineEdit;
class QPushButton;

namespace cdhm::widgets {

class BoundedSpinBox;

class ConnectionDialog : public QDialog {
  Q_OBJECT
 public:
  /// `bus_names`: the arm file's buses (the interfaces they normally run on), in file order.
  /// `plugins`: the plugins to offer (the console's: Qt's CAN bus plugins, can::canPlugins()),
  /// socketcan and virtualcan first.
  ConnectionDialog(const QStringList& bus_names, const QStringList& plugins, QWidget* parent = nullptr);

  /// The interfaces a plugin starts with: the arm file's bus names, except on virtualcan (two
  /// channels in Qt 6.4) where the buses are squeezed onto can0,can1.
  static QString defaultInterfaces(const QString& plugin, const QStringList& bus_names);

  /// Fills the plugin and interfaces from "PLUGIN[:IFACES]" (a spec that did not connect).
  void setSpec(const QString& spec);
  QString plugin() const;
  /// Selects `plugin` (if offered) and puts its default interfaces in the field.
  void setPlugin(const QString& plugin);
  QString interfaces() const;
  void setInterfaces(const QString& interfaces);
  double connectTimeout() const;
  void setConnectTimeout(double seconds);
  /// The CAN log file asked for (trimmed; empty: none).
  QString canLog() const;
  void setCanLog(const QString& path);
  /// Whether to home the feed at connect if it has not been homed since power-on (it retracts to
  /// its stop). Off until the operator ticks it.
  bool homeFeed() const;
  void setHomeFeed(bool on);
  /// "PLUGIN:IFACES" from the fields (spaces around the commas dropped), or empty with the reason
  /// in `error` when they are not valid (no plugin, no interface, an empty or blank name).
  QString spec(QString* error = nullptr) const;

  QPushButton* button(const QString& object_name) const;
  QString statusText() const;
  QString armText() const;

 public slots:
  /// Connect: checks the fields; emits connectRequested, or says what is wrong.
  void requestConnect();
  /// The outcome of a connection attempt, shown under the fields.
  void showResult(bool connected, const QString& text);
  /// What the console runs on now: a CAN arm on `spec`, or (empty) the simulated arm.
  void setArm(const QString& spec);
  /// The console runs on no arm (a CAN arm did not connect at launch): Simulated arm is offered.
  void setNoArm();

 signals:
  void connectRequested(const QString& spec, double connect_timeout_s, const QString& can_log, bool home_feed);
  void simulatedArmRequested();

 protected:
  void changeEvent(QEvent* e) override;

 private:
  void retranslate();
  void showStatus(const QString& text, bool error);
  QStringList m_bus_names;
  QString m_spec;  // the CAN arm the console runs on, empty: the simulated arm (or no arm)
  bool m_no_arm = false;
  QFormLayout* m_form;
  QComboBox* m_plugin;
  QLineEdit* m_interfaces;
  BoundedSpinBox* m_timeout;
  QLineEdit* m_log;
  QCheckBox* m_home_feed;
  QLabel *m_hint, *m_arm, *m_status;
  QPushButton *m_connect, *m_simulated, *m_close;
};

}  // namespace cdhm::widgets
