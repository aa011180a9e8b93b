#include "core/io/json_reader.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonParseError>
#include <algorithm>
#include <cmath>

namespace cdhm::io {

InputError::InputError(std::string file, std::string field, std::string reason)
    : std::runtime_error(file + (field.empty() ? "" : ": " + field) + ": " + reason),
      m_file(std::move(file)),
      m_field(std::move(field)),
      m_reason(std::move(reason)) {}

QJsonObject readJsonObjectFile(const std::string& path) { return parseJsonObject(path, readJsonFileBytes(path)); }

QByteArray readJsonFileBytes(const std::string& path) {
  QFile f(QString::fromStdString(path));
  if (!f.open(QIODevice::ReadOnly))
    throw InputError(path, "", "cannot be read: " + f.errorString().toStdString());
  // Read at most one byte past the limit: a name such as /dev/zero or /dev/urandom (an arm file's
  // calibration_file, an experiment) would otherwise be read until memory runs out. Pipes
  // (`cdhm run <(...)`) still work.
  const QByteArray bytes = f.read(kMaxJsonFileBytes + 1);
  if (bytes.size() > kMaxJsonFileBytes)
    throw InputError(path, "", "is larger than " + std::to_string(kMaxJsonFileBytes >> 20) +
                                   " MiB: not a file this program writes");
  return bytes;
}

QJsonObject parseJsonObject(const std::string& path, const QByteArray& bytes) {
  QJsonParseError err;
  const QJsonDocument doc = QJsonDocument::fromJson(bytes, &err);
  if (err.error != QJsonParseError::NoError) {
    // Report the line and column of the offset, which an editor can jump to.
    const int offset = std::clamp(err.offset, 0, static_cast<int>(bytes.size()));
    const int line = 1 + static_cast<int>(std::count(bytes.begin(), bytes.begin() + offset, '\n'));
    const int col = offset - static_cast<int>(bytes.lastIndexOf('\n', std::max(0, offset - 1)));
    throw InputError(path, "", "malformed JSON at line " + std::to_string(line) + ", column " +
                                   std::to_string(col) + ": " + err.errorString().toStdString());
  }
  if (!doc.isObject()) throw InputError(path, "", "the top level must be a JSON object");
  return doc.object();
}

JsonReader::JsonReader(std::string file, QJsonObject object, std::string path)
    : m_file(std::move(file)), m_object(std::move(object)), m_path(std::move(path)) {}

std::string JsonReader::fieldPath(const char* key) const {
  return m_path.empty() ? std::string(key) : m_path + "." + key;
}

void JsonReader::fail(const char* key, const std::string& reason) const {
  throw InputError(m_file, fieldPath(key), reason);
}

void JsonReader::fail(const std::string& reason) const {
  throw InputError(m_file, m_path, reason);
}

bool JsonReader::has(const char* key) const {
  m_read.push_back(QString::fromUtf8(key));
  return m_object.contains(QString::fromUtf8(key)) && !m_object.value(QString::fromUtf8(key)).isNull();
}

QJsonValue JsonReader::required(const char* key) const {
  if (!has(key)) fail(key, "is missing");
  return m_object.value(QString::fromUtf8(key));
}

namespace {
const char* typeName(const QJsonValue& v) {
  switch (v.type()) {
    case QJsonValue::Null: return "null";
    case QJsonValue::Bool: return "a boolean";
    case QJsonValue::Double: return "a number";
    case QJsonValue::String: return "a string";
    case QJsonValue::Array: return "an array";
    case QJsonValue::Object: return "an object";
    default: return "undefined";
  }
}
}  // namespace

double JsonReader::number(const char* key) const {
  const QJsonValue v = required(key);
  if (!v.isDouble()) fail(key, std::string("must be a number, got ") + typeName(v));
  const double d = v.toDouble();
  if (!std::isfinite(d)) fail(key, "must be finite");
  return d;
}

double JsonReader::number(const char* key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

int JsonReader::integer(const char* key) const {
  const double d = number(key);
  if (d != std::floor(d) || std::abs(d) > 1e9) fail(key, "must be an integer");
  return static_cast<int>(d);
}

std::string JsonReader::string(const char* key) const {
  const QJsonValue v = required(key);
  if (!v.isString()) fail(key, std::string("must be a string, got ") + typeName(v));
  return v.toString().toStdString();
}

std::string JsonReader::string(const char* key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

bool JsonReader::boolean(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const QJsonValue v = m_object.value(QString::fromUtf8(key));
  if (!v.isBool()) fail(key, std::string("must be true or false, got ") + typeName(v));
  return v.toBool();
}

QJsonArray JsonReader::array(const char* key) const {
  const QJsonValue v = required(key);
  if (!v.isArray()) fail(key, std::string("must be an array, got ") + typeName(v));
  return v.toArray();
}

std::vector<double> JsonReader::numbers(const char* key, int expected_size) const {
  const QJsonArray a = array(key);
  if (expected_size >= 0 && a.size() != expected_size)
    fail(key, "must have " + std::to_string(expected_size) + " numbers, got " +
                  std::to_string(a.size()));
  std::vector<double> out;
  out.reserve(a.size());
  for (qsizetype k = 0; k < a.size(); ++k) {
    if (!a[k].isDouble() || !std::isfinite(a[k].toDouble()))
      throw InputError(m_file, fieldPath(key) + "[" + std::to_string(k) + "]",
                       std::string("must be a finite number, got ") + typeName(a[k]));
    out.push_back(a[k].toDouble());
  }
  return out;
}

JsonReader JsonReader::object(const char* key) const {
  const QJsonValue v = required(key);
  if (!v.isObject()) fail(key, std::string("must be an object, got ") + typeName(v));
  return JsonReader(m_file, v.toObject(), fieldPath(key));
}

std::vector<JsonReader> JsonReader::objects(const char* key) const {
  const QJsonArray a = array(key);
  std::vector<JsonReader> out;
  for (qsizetype k = 0; k < a.size(); ++k) {
    const std::string path = fieldPath(key) + "[" + std::to_string(k) + "]";
    if (!a[k].isObject())
      throw InputError(m_file, path, std::string("must be an object, got ") + typeName(a[k]));
    out.emplace_back(m_file, a[k].toObject(), path);
  }
  return out;
}

void JsonReader::finish() const {
  for (auto it = m_object.begin(); it != m_object.end(); ++it) {
    if (std::find(m_read.begin(), m_read.end(), it.key()) == m_read.end())
      fail(it.key().toStdString().c_str(), "is not a known field (misspelt?)");
  }
}

}  // namespace cdhm::io
