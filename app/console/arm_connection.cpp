#include "arm_connection.h"

#include <cstdio>
#include <memory>

#include "core/can/can_bus.h"
#include "core/can/can_transport.h"
#include "core/runtime/can_arm.h"

namespace cdhm::console {
namespace {

// CanArm keeps references to the bus map and the layout: they live here, constructed before it
// and destroyed after it (its destructor disconnects with them).
struct CanArmParts {
  can::BusMap map;
  can::BusLayout layout;
};

class OwnedCanArm : private CanArmParts, public runtime::CanArm {
 public:
  OwnedCanArm(const model::ArmModel& arm, const can::BusMap& map, const can::BusLayout& layout,
              std::unique_ptr<can::FrameTransport> transport, runtime::CanArmOptions options)
      : CanArmParts{map, layout},
        runtime::CanArm(arm, CanArmParts::map, CanArmParts::layout, std::move(transport), options) {
  }
};

constexpr double kMaxBusLoad = 0.70;

}  // namespace

bool parseCanTarget(const model::ArmModel& model, const can::BusMap& map, const std::string& spec,
                    double connect_timeout_s, CanTarget& target, std::string& error) {
  target = {};
  target.spec = spec;
  if (!(connect_timeout_s > 0 && connect_timeout_s <= 60)) {
    error = "the connect timeout must be in (0, 60] s";
    return false;
  }
  target.connect_timeout_s = connect_timeout_s;
  if (!can::parseBusLayout(spec, map, target.layout, error)) return false;  // names the spec's part
  const double rate_hz = model.controller.rate_hz;
  if (!runtime::CanArm::checkBusLoad(map, target.layout, rate_hz, kMaxBusLoad,
                                     target.bus_load_report)) {
    error = "\"" + spec + "\": the control rate " + std::to_string(static_cast<int>(rate_hz)) +
            " Hz would load the buses beyond 70 %: " + target.bus_load_report;
    return false;
  }
  const std::vector<can::InterfaceLoad> loads =
      can::interfaceLoads(map, target.layout, rate_hz, kMaxBusLoad);
  for (std::size_t i = 0; i < loads.size() && i < target.layout.interfaces.size(); ++i) {
    char load[32];
    std::snprintf(load, sizeof load, " %.1f %%", 100.0 * loads[i].load_fraction);
    target.bus_load_summary += (i ? ", " : "") + target.layout.interfaces[i].log_name + load;
  }
  return true;
}

runtime::Session::ArmFactory canArmFactory(const can::BusMap& map, const CanTarget& target) {
  return [map, target](const model::ArmModel& arm) -> std::unique_ptr<runtime::Arm> {
    can::quietCanPluginLogging();
    can::QtCanTransport::Options t;
    t.plugin = target.layout.plugin;
    t.interfaces = target.layout.interfaces;
    t.connect_timeout_s = target.connect_timeout_s;
    runtime::CanArmOptions o;
    o.rate_hz = arm.controller.rate_hz;
    o.max_bus_load = kMaxBusLoad;
    return std::make_unique<OwnedCanArm>(arm, map, target.layout,
                                         std::make_unique<can::QtCanTransport>(t), o);
  };
}

ArmConnection::ArmConnection(runtime::Session& session, std::optional<can::BusMap> bus_map,
                             const CanTarget* initial, QObject* parent)
    : QObject(parent), m_session(session), m_bus_map(std::move(bus_map)) {
  if (initial) m_can = *initial;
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

bool ArmConnection::switchTo(const runtime::Session::ArmFactory& factory, std::string& error) {
  emit aboutToSwitch();
  m_session.replaceArm(factory);
  return m_session.start(error);
}

bool ArmConnection::connectCan(const QString& spec, double connect_timeout_s, QString& error) {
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
  emit message(tr("Connecting to the CAN arm on %1 (bus load: %2)")
                   .arg(QString::fromStdString(target.spec),
                        QString::fromStdString(target.bus_load_report)));
  if (switchTo(canArmFactory(*m_bus_map, target), why)) {
    m_can = std::move(target);
    emit message(tr("Connected to the CAN arm on %1").arg(spec));
    emit switched();
    return true;
  }
  error = tr("Not connected to %1: %2")
              .arg(QString::fromStdString(target.spec), QString::fromStdString(why));
  m_can.reset();
  std::string sim_error;
  if (switchTo(runtime::Session::simulatedArm(), sim_error)) {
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
  const bool was_can = m_can.has_value();
  m_can.reset();
  std::string why;
  const bool ok = switchTo(runtime::Session::simulatedArm(), why);
  if (ok)
    emit message(was_can ? tr("Disconnected from the CAN arm; on the simulated arm")
                         : tr("Simulated arm restarted"));
  else
    error = tr("The simulated arm did not start: %1").arg(QString::fromStdString(why));
  emit switched();
  return ok;
}

}  // namespace cdhm::console
