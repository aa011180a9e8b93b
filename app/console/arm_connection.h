#pragma once
// Which arm the console's session runs on: the embedded simulated arm, or a CAN arm (CanArm on
// QtSerialBus) given as `PLUGIN[:IFACES]` like `cdhm run --hardware` (`cdhm-console --can`, Arm →
// Connect to CAN arm…). Switching stops the session cleanly (a CAN arm's drives are disabled, its
// nodes left pre-operational and its interfaces closed), builds the other arm and connects it from
// the startup state: nothing of the old arm's state, targets or motion carries over. A CAN arm that
// does not connect leaves the console back on the simulated arm, with the reason; one that does
// not connect at launch (`cdhm-console --can`), or from there, leaves it on no arm (Disconnected,
// nothing runs) until a connect succeeds or the operator picks the simulated arm.

#include <QObject>
#include <QString>
#include <QStringList>
#include <optional>
#include <string>

#include "core/can/can_arm_factory.h"
#include "core/session/session.h"

namespace cdhm::console {

/// A CAN arm to connect (core/can/can_arm_factory.h).
using CanTarget = can::CanArmTarget;

/// can::parseCanArmTarget at the model's control rate.
bool parseCanTarget(const model::ArmModel& model, const can::BusMap& map, const std::string& spec,
                    double connect_timeout_s, CanTarget& target, std::string& error);

class ArmConnection : public QObject {
  Q_OBJECT
 public:
  /// For `session`, whose arm is the simulated one, or the CAN arm of `initial` when given (built
  /// with can::canArmFactory). `bus_map` is the arm file's `can` section (none: simulated only).
  ArmConnection(session::Session& session, std::optional<can::BusMap> bus_map,
                const CanTarget* initial = nullptr, QObject* parent = nullptr);

  /// Whether the arm file says where the arm's CAN nodes are (without it, simulated only).
  bool canAvailable() const { return m_bus_map.has_value(); }
  /// Solids only the simulated arm touches (--sim-hidden; design/observer.md's hidden obstacles):
  /// every simulated arm this connection starts has them, beside the session's environment.
  void setHiddenObstacles(std::shared_ptr<const env::Environment> hidden) { m_hidden = std::move(hidden); }
  /// The arm file's bus map (which board and channel reads which sensor), if it has one.
  const can::BusMap* busMap() const { return m_bus_map ? &*m_bus_map : nullptr; }
  /// Qt's CAN bus plugins on this machine (can::canPlugins), for the connection dialog.
  static QStringList plugins();
  /// The arm file's bus names (the interfaces the buses normally run on), in file order.
  QStringList busNames() const;
  bool onCan() const { return m_can.has_value(); }
  /// Whether the session runs on an arm (false: on no arm, after a CAN arm did not connect at
  /// launch). failure() is then the reason, failedTarget() the CAN arm that was asked for.
  bool connected() const { return m_connected; }
  QString failure() const { return m_failure; }
  const CanTarget* failedTarget() const { return m_failed ? &*m_failed : nullptr; }
  /// Whether a connect's reason is the feed that needs homing (not homed since power-on, or
  /// outside its limits where homing brings it in): "Home the feed" would get it connected.
  static bool needsFeedHoming(const QString& reason);

  /// Connects the session's arm as built (cdhm-console at launch; Session::startServingEvents).
  /// False with the reason in `error`: the console is then on no arm (connected() false), told in
  /// the event log, and switched() is emitted.
  bool connectAtLaunch(QString& error);
  /// The CAN arm's spec and bus load, in full and in short (empty on the simulated arm).
  QString spec() const;
  QString busLoadReport() const;
  QString busLoadSummary() const;

  /// Switches to the CAN arm of `spec`, connecting within `connect_timeout_s` per interface. A bad
  /// spec changes nothing; a CAN arm that does not connect leaves the session back on the
  /// simulated arm (on no arm where it was on no arm). Either way false with the reason in `error`. Returns when connected or not;
  /// meanwhile the connect runs on a thread of its own and the GUI thread goes on handling events
  /// (Session::startServingEvents); another connect or switch asked meanwhile is refused. With
  /// `can_log`, every frame goes to that file (candump format, as `--can-log`).
  /// With `home_feed`, a feed not homed since power-on is homed at connect (it retracts to its
  /// stop); without it such a connect is refused with the reason.
  bool connectCan(const QString& spec, double connect_timeout_s, QString& error, const QString& can_log = {},
                  bool home_feed = false);
  /// Back to the simulated arm (from its startup state). False with `error` if it does not start.
  bool useSimulatedArm(QString& error);

 signals:
  /// Right before the session is stopped for another arm (stop what would post to it).
  void aboutToSwitch();
  /// The session runs on another arm now (onCan(), spec()), from the startup state.
  void switched();
  /// A line for the event log.
  void message(const QString& text);

 private:
  /// `simulated`: the factory makes the simulated arm, which `m_session.model()` may be unable to be.
  bool switchTo(const hw::ArmFactory& factory, std::string& error, bool simulated = false);
  bool refuseWhileConnecting(QString& error);  // true (and the reason) while a connect runs
  void leaveOnNoArm(CanTarget target, const QString& reason);
  session::Session& m_session;
  std::optional<can::BusMap> m_bus_map;
  std::shared_ptr<const env::Environment> m_hidden;
  std::optional<CanTarget> m_can;
  bool m_connected = true;
  QString m_failure;
  std::optional<CanTarget> m_failed;  // on no arm: the CAN arm that did not connect
};

}  // namespace cdhm::console
