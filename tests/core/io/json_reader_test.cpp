#include "core/io/json_reader.h"

#include <gtest/gtest.h>

#include <QJsonArray>

namespace cdhm::io {
namespace {

TEST(JsonReader, NestedPathsInErrors) {
  const JsonReader r("f.json", QJsonObject{{"a", QJsonObject{{"b", QJsonArray{QJsonObject{{"c", "x"}}}}}}});
  const auto items = r.object("a").objects("b");
  ASSERT_EQ(items.size(), 1u);
  try {
    items[0].number("c");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "a.b[0].c");
    EXPECT_EQ(e.reason(), "must be a number, got a string");
  }
}

TEST(JsonReader, OptionalValuesAndUnknownKeys) {
  const JsonReader r("f.json", QJsonObject{{"x", 2.5}, {"typo", 1}});
  EXPECT_EQ(r.number("x", 1.0), 2.5);
  EXPECT_EQ(r.number("y", 1.0), 1.0);
  EXPECT_TRUE(r.boolean("z", true));
  EXPECT_THROW(r.finish(), InputError);
}

// Regression (found writing the arm-file fuzz target): a file name such as /dev/zero (an arm
// file's sensors.calibration_file, an experiment) was read until memory ran out. It is refused
// after kMaxJsonFileBytes, naming the file.
TEST(JsonReader, AnEndlessFileIsRefusedNotReadUntilMemoryRunsOut) {
  try {
    readJsonObjectFile("/dev/zero");
    FAIL() << "accepted /dev/zero";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(e.reason().find("larger than 16 MiB"), std::string::npos) << e.what();
  }
}

TEST(JsonReader, ParsesBytesWithTheNameItIsGiven) {
  EXPECT_EQ(parseJsonObject("m.json", "{\"a\": 1}").value("a").toInt(), 1);
  try {
    parseJsonObject("m.json", "[1]");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "m.json");
    EXPECT_EQ(e.reason(), "the top level must be a JSON object");
  }
}

}  // namespace
}  // namespace cdhm::io
