#include "systems/primitives/log_sink.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/context.h"
#include "systems/primitives/constant.h"

namespace palpate {
namespace {

// A publish records (time, u) in memory and to the CSV, with the port's component names as columns.
TEST(LogSinkTest, RecordsTimeAndValueToMemoryAndCsv) {
  const std::string path = testing::TempDir() + "/log_sink_test.csv";
  std::remove(path.c_str());
  DiagramBuilder b;
  auto& source = b.AddSystem<Constant>("source", Eigen::Vector2d(1.5, -2));
  LogSinkOptions options;
  options.period = 0.5;
  options.csv_path = path;
  options.column_names = {"a", "b"};
  auto& sink = LogOutput(b, source.y_port(), "log", options);
  EXPECT_EQ(sink.u_port().size(), 2);
  EXPECT_EQ(sink.num_output_ports(), 0);
  auto d = b.Build("d");
  auto context = d->CreateDefaultContext();
  const auto& events = context->model().periodic_events;
  ASSERT_EQ(events.size(), 1u);
  context->SetTime(0.5);
  context->RunPublishes(events.data(), 1);
  context->SetTime(1.0);
  context->RunPublishes(events.data(), 1);
  const LogData& log = sink.GetLog(*context);
  ASSERT_EQ(log.num_rows(), 2);
  EXPECT_EQ(log.times[1], 1.0);
  EXPECT_EQ(log.row(1)[1], -2.0);
  sink.Flush(*context);
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "t,a,b");
  EXPECT_EQ(row, "0.5,1.5,-2");
}

TEST(LogSinkTest, WrongColumnCountAndUnwritableFileAreErrors) {
  LogSinkOptions options;
  options.column_names = {"only_one"};
  EXPECT_THROW(LogSink(2, options), std::invalid_argument);

  DiagramBuilder b;
  auto& source = b.AddSystem<Constant>("source", Eigen::VectorXd::Ones(1));
  LogSinkOptions bad;
  bad.period = 1.0;
  bad.csv_path = "/nonexistent-dir/x.csv";
  auto& sink = LogOutput(b, source.y_port(), "log", bad);
  auto d = b.Build("d");
  auto context = d->CreateDefaultContext();
  const auto& events = context->model().periodic_events;
  try {
    context->RunPublishes(events.data(), 1);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos) << e.what();
  }
  (void)sink;
}

}  // namespace
}  // namespace palpate
