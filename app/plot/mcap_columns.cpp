#include "mcap_columns.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>

#include "core/io/json_reader.h"
#include "core/io/mcap.h"

namespace {

// "a.b[2][0]" → the steps "a", "b", 2, 0 (a name is a QString, an index an int).
bool parsePath(const QString& path, QList<QVariant>& steps) {
  static const QRegularExpression part(R"(^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$)");
  for (const QString& p : path.split('.')) {
    const QRegularExpressionMatch m = part.match(p);
    if (!m.hasMatch()) return false;
    steps.append(m.captured(1));
    static const QRegularExpression index(R"(\[(\d+)\])");
    for (auto it = index.globalMatch(m.captured(2)); it.hasNext();)
      steps.append(it.next().captured(1).toInt());
  }
  return true;
}

bool valueAt(const QJsonValue& root, const QList<QVariant>& steps, double& out) {
  QJsonValue v = root;
  for (const QVariant& s : steps) {
    if (s.typeId() == QMetaType::Int) {
      if (!v.isArray() || s.toInt() >= v.toArray().size()) return false;
      v = v.toArray()[s.toInt()];
    } else {
      if (!v.isObject() || !v.toObject().contains(s.toString())) return false;
      v = v.toObject()[s.toString()];
    }
  }
  if (!v.isDouble()) return false;
  out = v.toDouble();
  return true;
}

}  // namespace

bool readMcapColumns(const QString& path, const QString& topic, const QStringList& fields,
                     double from_s, double to_s, QList<QList<QPointF>>& points, QString& error) {
  cdhm::io::mcap::File f;
  try {
    f = cdhm::io::mcap::readFile(path.toStdString());
  } catch (const cdhm::io::InputError& e) {
    return error = QString::fromStdString(e.what()), false;
  }
  const cdhm::io::mcap::Channel* c = f.channel(topic.toStdString());
  if (!c) {
    QStringList topics;
    for (const auto& [id, ch] : f.channels) topics << QString::fromStdString(ch.topic);
    return error = "--topic: " + path + " has no topic \"" + topic +
                   "\" (it has: " + topics.join(", ") + ")",
           false;
  }
  if (c->message_encoding != "json")
    return error = path + ": " + topic + " is " + QString::fromStdString(c->message_encoding) +
                   ", not json",
           false;
  QList<QList<QVariant>> steps(fields.size());
  for (int k = 0; k < fields.size(); ++k)
    if (!parsePath(fields[k].trimmed(), steps[k]))
      return error = "--columns: \"" + fields[k] + "\" is not a path (name, name[i], a.b)", false;
  points.resize(fields.size());
  std::vector<bool> found(static_cast<std::size_t>(fields.size()), false);
  std::uint64_t first = 0;
  bool have_first = false;
  std::size_t index = 0;
  for (const cdhm::io::mcap::Message& m : f.messages) {
    if (m.channel_id != c->id) continue;
    ++index;
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(m.data));
    if (!doc.isObject())
      return error =
                 path + ": " + topic + " message " + QString::number(index) + ": not a JSON object",
             false;
    if (!have_first) first = m.log_time, have_first = true;
    const QJsonObject o = doc.object();
    const double t =
        o.value("t_s").isDouble() ? o.value("t_s").toDouble() : (m.log_time - first) * 1e-9;
    if (t < from_s || t > to_s) continue;
    for (int k = 0; k < fields.size(); ++k) {
      double v = 0;
      if (!valueAt(o, steps[k], v)) continue;  // null (e.g. tension unmeasured): a gap
      points[k].append({t, v});
      found[static_cast<std::size_t>(k)] = true;
    }
  }
  if (index == 0) return error = path + ": " + topic + " has no messages", false;
  for (int k = 0; k < fields.size(); ++k)
    if (!found[static_cast<std::size_t>(k)])
      return error = "--columns: \"" + fields[k] + "\" is no number in " + topic + "'s messages",
             false;
  return true;
}
