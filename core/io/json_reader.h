#pragma once
// Reading JSON files with errors that name the file, the field and the reason.

#include <QJsonArray>
#include <QJsonObject>
#include <QJsonValue>
#include <QString>
#include <QStringList>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdhm::io {

/// A refused input: `file` and dotted `field` say where, `reason` what is wrong.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string reason);
  const std::string& file() const { return m_file; }
  const std::string& field() const { return m_field; }
  const std::string& reason() const { return m_reason; }

 private:
  std::string m_file, m_field, m_reason;
};

/// The largest JSON file readJsonObjectFile reads (16 MiB; the shipped arm file is a few kB).
inline constexpr qint64 kMaxJsonFileBytes = qint64{16} << 20;

/// Parses a whole JSON file into an object; throws InputError for unreadable or malformed files and
/// for files larger than kMaxJsonFileBytes (an endless device such as /dev/zero included).
QJsonObject readJsonObjectFile(const std::string& path);

/// The bytes readJsonObjectFile parses: the same refusals (unreadable, over kMaxJsonFileBytes), for a
/// caller that keeps the bytes (a sweep hashes and edits its base files).
QByteArray readJsonFileBytes(const std::string& path);

/// Parses JSON text into an object; `name` (a file name) is what errors name. Throws InputError for
/// malformed JSON (with its line and column) or a top level that is not an object. What
/// readJsonObjectFile does with the bytes it read; also the in-memory loaders' (and fuzzers') entry.
QJsonObject parseJsonObject(const std::string& name, const QByteArray& bytes);

/// A view of one JSON object that knows its dotted path, so that every error names its field.
/// Unknown keys are errors too (a typo must not become a silent default): call `finish()`.
class JsonReader {
 public:
  JsonReader(std::string file, QJsonObject object, std::string path = {});

  bool has(const char* key) const;
  double number(const char* key) const;             ///< required finite number
  double number(const char* key, double fallback) const;  ///< optional finite number
  int integer(const char* key) const;               ///< required integral number
  std::string string(const char* key) const;
  std::string string(const char* key, const std::string& fallback) const;
  bool boolean(const char* key, bool fallback) const;
  std::vector<double> numbers(const char* key, int expected_size = -1) const;
  JsonReader object(const char* key) const;
  std::vector<JsonReader> objects(const char* key) const;  ///< an array of objects
  QJsonArray array(const char* key) const;
  /// Every key of the object, sorted (for objects whose keys are names the caller reads, such as a
  /// sweep's fields); marks none of them read.
  QStringList keys() const { return m_object.keys(); }

  /// Throws for any key that was not read: the caller lists what it understood.
  void finish() const;

  std::string fieldPath(const char* key) const;
  [[noreturn]] void fail(const char* key, const std::string& reason) const;
  [[noreturn]] void fail(const std::string& reason) const;  ///< about this object itself
  const std::string& file() const { return m_file; }

 private:
  QJsonValue required(const char* key) const;
  std::string m_file;
  QJsonObject m_object;
  std::string m_path;
  mutable std::vector<QString> m_read;
};

}  // namespace cdhm::io
