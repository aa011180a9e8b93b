#pragma once
// The shipped arm file edited as a user of another arm of the family would (docs/arms.md): its
// JSON with sections changed in place, then loaded and so checked.

#include <QByteArray>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <functional>
#include <string>
#include <string_view>

#include "tests/support/test_arm.h"

namespace cdhm::test {

/// The shipped arm file's bytes with `edit` applied to its JSON.
inline std::string editedArmBytes(const std::function<void(QJsonObject&)>& edit) {
  QFile f(QString::fromStdString(resourcePath("arms/sjtu-cdhm12.json")));
  if (!f.open(QIODevice::ReadOnly)) return {};
  QJsonObject root = QJsonDocument::fromJson(f.readAll()).object();
  edit(root);
  return QJsonDocument(root).toJson().toStdString();
}

/// Writes the edited arm file to `path`; false where it cannot.
inline bool writeEditedArm(const QString& path, const std::function<void(QJsonObject&)>& edit) {
  const std::string bytes = editedArmBytes(edit);
  QFile f(path);
  return !bytes.empty() && f.open(QIODevice::WriteOnly | QIODevice::Truncate) &&
         f.write(bytes.data(), static_cast<qint64>(bytes.size())) == static_cast<qint64>(bytes.size());
}

/// root[section][key] = v.
inline void setArmField(QJsonObject& root, const char* section, const char* key, const QJsonValue& v) {
  QJsonObject s = root[section].toObject();
  s[key] = v;
  root[section] = s;
}

/// N joints, 3N cables, tubes and link masses as given, a nominal calibration list, no bus map.
inline void makeFamilyArm(QJsonObject& root, int joints, double tube_m, double mass_kg) {
  setArmField(root, "geometry", "joints", joints);
  setArmField(root, "geometry", "cables", 3 * joints);
  setArmField(root, "geometry", "tube_length_m", tube_m);
  setArmField(root, "links", "mass_kg", mass_kg);
  QJsonArray cal;
  for (int j = 1; j <= joints; ++j)
    for (const char* axis : {"alpha", "beta"})
      cal.append(QJsonObject{{"joint", j}, {"axis", axis}, {"gain_counts_per_deg", 50}, {"offset_counts", 2048}});
  setArmField(root, "sensors", "calibration", cal);
  root.remove("can");
}

/// The edited arm loaded (the loader's checks apply; it throws io::InputError where they fail).
inline model::ArmModel editedArm(const std::function<void(QJsonObject&)>& edit) {
  const std::string bytes = editedArmBytes(edit);
  return io::loadArmFileFromBytes("edited.json", std::string_view(bytes)).model;
}

}  // namespace cdhm::test
