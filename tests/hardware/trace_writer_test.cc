// TraceWriter (hardware/trace_writer.h): rows pushed without allocating reach the file in order, labels write
// text, a full ring drops and counts rows, and bad columns, labels or paths are refused naming the file.
#include "hardware/trace_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(TraceWriter, StreamsRowsAndFlushes) {
  const std::string path = ::testing::TempDir() + "/trace_writer_test.csv";
  TraceWriter w(path, {"a", "b"}, 16);
  double row[2];
  int pushed = 0;
  {
    test::AllocationCounter c;
    for (int i = 0; i < 10; ++i) {
      row[0] = i;
      row[1] = 0.5 * i;
      pushed += w.Push(row) ? 1 : 0;
    }
    EXPECT_EQ(c.count(), 0);
  }
  w.Flush();
  EXPECT_EQ(w.rows_written(), pushed);
  w.Stop();
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "a,b");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, pushed);
  EXPECT_EQ(pushed, 10);
}

TEST(TraceWriter, RefusesLabelsThatDoNotMatchTheColumns) {
  EXPECT_THROW(TraceWriter(::testing::TempDir() + "/bad_labels.csv", {"a", "b"}, 16, {nullptr}), std::runtime_error);
}

const char* Parity(double v) { return static_cast<int>(v) % 2 ? "odd" : "even"; }

TEST(TraceWriter, LabelledColumnsAreWrittenAsText) {
  const std::string path = ::testing::TempDir() + "/trace_writer_labels.csv";
  TraceWriter w(path, {"t", "n"}, 16, {nullptr, Parity});
  for (int i = 0; i < 3; ++i) {
    const double row[2] = {0.25 * i, static_cast<double>(i)};
    ASSERT_TRUE(w.Push(row));
  }
  w.Stop();
  EXPECT_EQ(Lines(path), (std::vector<std::string>{"t,n", "0,even", "0.25,odd", "0.5,even"}));
  w.Stop();  // idempotent
}

TEST(TraceWriter, AFullRingDropsAndCountsRows) {
  const std::string path = ::testing::TempDir() + "/trace_writer_drops.csv";
  TraceWriter w(path, {"i"}, 4);  // the writer drains every 2 ms; 100 pushes take microseconds
  int accepted = 0;
  for (int i = 0; i < 100; ++i) {
    const double v = i;
    accepted += w.Push(&v) ? 1 : 0;
  }
  w.Flush();
  EXPECT_GE(accepted, 4);
  EXPECT_LE(accepted, 50);
  EXPECT_EQ(w.rows_dropped(), 100 - accepted);
  EXPECT_EQ(w.rows_written(), accepted);
  w.Stop();
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(static_cast<int>(lines.size()), accepted + 1);
  EXPECT_EQ(lines[1], "0");  // the first rows got in; the rest were dropped, not reordered
}

TEST(TraceWriter, TooManyColumnsOrAnUnwritablePathIsRefused) {
  const std::vector<std::string> many(TraceWriter::kMaxColumns + 1, "c");
  try {
    TraceWriter w(::testing::TempDir() + "/trace_writer_many.csv", many, 16);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(TraceWriter::kMaxColumns + 1) + " columns, at most " +
                                         std::to_string(TraceWriter::kMaxColumns)),
              std::string::npos)
        << e.what();
  }
  const std::string bad = ::testing::TempDir() + "/no_such_dir/trace.csv";
  try {
    TraceWriter w(bad, {"a"}, 16);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) { EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what(); }
}

}  // namespace
}  // namespace palpate
