// io::ReadNumericCsv / ReadTrace: columns by header name; malformed files rejected with file:line.
#include "io/trace_reader.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

namespace tocsim::io {
namespace {

namespace fs = std::filesystem;

fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path path =
      fs::temp_directory_path() / ("tocsim_trace_reader_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ErrorOf(const std::string& name, const std::string& text,
                    const std::vector<std::string>& required = {}) {
  const fs::path path = WriteTemp(name, text);
  auto table = ReadNumericCsv(path, required);
  fs::remove(path);
  EXPECT_FALSE(table.ok());
  if (table.ok()) return "";
  EXPECT_EQ(table.error().exit_code(), 2);
  return table.error().ToString();
}

TEST(TraceReader, ReadsColumnsByHeaderName) {
  const fs::path path =
      WriteTemp("good.csv", "t,robot,wR\r\n0,0,1.5\n\n0.001,1,-inf\n0.002,0,nan\n");
  auto table = ReadNumericCsv(path, {"wR"});
  fs::remove(path);
  ASSERT_TRUE(table.ok()) << table.error().ToString();
  EXPECT_EQ(table->rows(), 3u);
  EXPECT_EQ(table->names(), (std::vector<std::string>{"t", "robot", "wR"}));
  EXPECT_EQ(table->column("t"), (std::vector<double>{0, 0.001, 0.002}));
  EXPECT_EQ(table->column("wR")[0], 1.5);
  EXPECT_TRUE(std::isinf(table->column("wR")[1]) && table->column("wR")[1] < 0);
  EXPECT_TRUE(std::isnan(table->column("wR")[2]));
  EXPECT_EQ(table->line_of_row(1), 4);  // the blank line 3 is skipped but counted
  EXPECT_FALSE(table->has("wL"));
}

TEST(TraceReader, RejectsANonNumberWithFileLineAndColumn) {
  const std::string message = ErrorOf("bad_number.csv", "t,robot,wR\n0,0,1\n0,1,1.2.3\n");
  EXPECT_NE(message.find("bad_number.csv:3: error: column wR: \"1.2.3\" is not a number"),
            std::string::npos)
      << message;
}

TEST(TraceReader, RejectsAShortRowWithFileAndLine) {
  const std::string message = ErrorOf("short_row.csv", "t,robot,wR\n0,0,1\n0,1,2\n0,2\n");
  EXPECT_NE(message.find("short_row.csv:4: error: row has 2 fields, the header has 3"),
            std::string::npos)
      << message;
}

TEST(TraceReader, RejectsAMissingColumnAndADuplicateName) {
  EXPECT_NE(ErrorOf("missing.csv", "t,robot\n0,0\n", {"wR"})
                .find("missing.csv:1: error: "
                      "the header has no column wR"),
            std::string::npos);
  EXPECT_NE(ErrorOf("dup.csv", "t,t\n0,0\n").find("dup.csv:1: error: header names column t twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("empty.csv", "").find("the file is empty"), std::string::npos);
}

TEST(TraceReader, ReadTraceRequiresEveryTraceColumn) {
  const fs::path path = WriteTemp("partial_trace.csv", "t,robot,x,y\n0,0,0,0\n");
  auto table = ReadTrace(path);
  fs::remove(path);
  ASSERT_FALSE(table.ok());
  EXPECT_NE(table.error().ToString().find("has no column yaw"), std::string::npos)
      << table.error().ToString();
}

}  // namespace
}  // namespace tocsim::io
