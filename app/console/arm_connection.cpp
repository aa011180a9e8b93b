#include "arm_connection.h"

#include <memory>

#include "core/env/environment.h"
#include "core/sim/simulated_arm_factory.h"

namespace cdhm::console {

bool parseCanTarget(const model::ArmModel& model, const can::BusMap& map, const std::string& spec,
                    double connect_timeout_s, CanTarget& target, std::string& error) {
  return can::parseCanArmTarget(map, spec, model.controller.rate_hz, connect_timeout_s, target, error);
}

ArmConnection::ArmConnection(session::Session& session, std::optional<can::BusMap> bus_map,
                             const CanTarget* initial, QObject* parent)
    : QObject(parent), m_session(session), m_bus_map(std::move(bus_map)) {
  if (initial) m_can = *initial;
}

QStringList ArmConnection::plugins() {
  QStringList names;
  for (const std::string& p : can::canPlugins()) names << QString::fromStdString(p);
  return names;
}

QStringList ArmConnection::busNames() const {
  QStringList names;
  if (m_bus_map)
    for (const can::BusSpec& b : m_bus_map->buses) names << QString::fromStdString(b.name);
  return names;
}

QString ArmConnection::spec() const {
  return m_can ? QString::fromStdString(m_can->spec) : QString();
}

QString ArmConnection::busLoadReport() const {
  return m_can ? QString::fromStdString(m_can->bus_load_report) : QString();
}

QString ArmConnection::busLoadSummary() const {
  return m_can ? QString::fromStdString(m_can->bus_load_summary) : QString();
}

bool ArmConnection::needsFeedHoming(const QString& reason) {
  // The CAN arm's reasons (core/can/can_arm_connect.cpp): a feed not homed since power-on, or one
  // outside its limits that homing would bring in.
  return reason.contains(QLatin1String("has not been homed since power-on")) ||
         reason.contains(QLatin1String("Home the feed (connect with homing)"));
}

bool ArmConnection::connectAtLaunch(QString& error) {
  std::string why;
  if (m_session.startServingEvents(why)) {
    m_connected = true;
    return true;
  }
  error = QString::fromStdString(why);
  std::optional<CanTarget> target = std::move(m_can);
  m_can.reset();
  leaveOnNoArm(target ? std::move(*target) : CanTarget{}, error);
  return false;
}

void ArmConnection::leaveOnNoArm(CanTarget target, const QString& reason) {
  // The arm that did not connect stays built and Disconnected: nothing runs, nothing is sent.
  m_connected = false;
  m_failure = reason;
  m_failed = std::move(target);
  emit message(tr("No arm: the CAN arm on %1 did not connect. Arm → Connect to CAN arm… tries "
                  "again; Arm → Simulated arm runs the simulated one.")
                   .arg(QString::fromStdString(m_failed->spec)));
  emit switched();
}

bool ArmConnection::switchTo(const hw::ArmFactory& factory, std::string& error, bool simulated) {
  // An arm no physics step can simulate would throw from the factory: refused before the switch.
  if (simulated) {
    error = sim::simulationRefusal(m_session.model());
    if (!error.empty()) return false;
  }
  emit aboutToSwitch();
  m_session.replaceArm(factory);
  // The connect on a thread of its own: the window goes on drawing and taking input (E-STOP
  // included) while a CAN arm connects, up to its timeouts.
  return m_session.startServingEvents(error);
}

bool ArmConnection::refuseWhileConnecting(QString& error) {
  if (!m_session.connecting()) return false;
  error = tr("A connection is under way: wait for it to end.");
  emit message(error);
  return true;
}

bool ArmConnection::connectCan(const QString& spec, double connect_timeout_s, QString& error, const QString& can_log,
                               bool home_feed) {
  if (refuseWhileConnecting(error)) return false;
  if (!m_bus_map) {
    error =
        tr("The arm file has no can section (the buses, drives and boards): this arm runs "
           "simulated only.");
    emit message(error);
    return false;
  }
  CanTarget target;
  std::string why;
  if (!parseCanTarget(m_session.model(), *m_bus_map, spec.trimmed().toStdString(),
                      connect_timeout_s, target, why)) {
    error = tr("Not connected: %1").arg(QString::fromStdString(why));
    emit message(error);
    return false;  // the running arm is left as it is
  }
  target.log_path = can_log.trimmed().toStdString();
  target.home_feed = home_feed;
  emit message(tr("Connecting to the CAN arm on %1 (bus load: %2)")
                   .arg(QString::fromStdString(target.spec),
                        QString::fromStdString(target.bus_load_report)));
  const bool was_connected = m_connected;
  if (switchTo(can::canArmFactory(*m_bus_map, target), why)) {
    m_can = std::move(target);
    m_connected = true;
    m_failure.clear();
    m_failed.reset();
    emit message(tr("Connected to the CAN arm on %1").arg(spec));
    emit switched();
    return true;
  }
  error = tr("Not connected to %1: %2")
              .arg(QString::fromStdString(target.spec), QString::fromStdString(why));
  m_can.reset();
  // On no arm before: on no arm still (the operator asked for a CAN arm, not for the simulator).
  if (!was_connected) {
    leaveOnNoArm(std::move(target), QString::fromStdString(why));
    return false;
  }
  std::string sim_error;
  if (switchTo(sim::simulatedArmFactory(env::physicsEnvironment(m_session.environment(), m_hidden)), sim_error, true)) {
    emit message(tr("Back on the simulated arm"));
  } else {
    error +=
        "\n" +
        tr("The simulated arm did not start either: %1").arg(QString::fromStdString(sim_error));
  }
  emit switched();
  return false;
}

bool ArmConnection::useSimulatedArm(QString& error) {
  if (refuseWhileConnecting(error)) return false;
  const bool was_can = m_can.has_value(), was_connected = m_connected;
  m_can.reset();
  std::string why;
  const bool ok = switchTo(sim::simulatedArmFactory(env::physicsEnvironment(m_session.environment(), m_hidden)), why, true);
  m_connected = ok;
  if (ok) {
    m_failure.clear();
    m_failed.reset();
    emit message(was_can         ? tr("Disconnected from the CAN arm; on the simulated arm")
                 : was_connected ? tr("Simulated arm restarted")
                                 : tr("Back on the simulated arm"));
  } else {
    error = m_failure = tr("The simulated arm did not start: %1").arg(QString::fromStdString(why));
  }
  emit switched();
  return ok;
}

}  // namespace cdhm::console
