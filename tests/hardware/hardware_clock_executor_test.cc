#include "hardware/hardware_clock_executor.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hardware/arm_device_source.h"
#include "hardware/arm_torque_sink.h"
#include "hardware/deployment_diagram.h"
#include "hardware/realtime_platform.h"
#include "hardware/replay_tactile_device.h"
#include "hardware/tactile_device_source.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/integrator_block.h"
#include "systems/primitives/zero_order_hold.h"
#include "tests/hardware/executor_test_options.h"
#include "tests/hardware/mock_devices.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using test::Counter;

// A counter at 500 Hz feeding a 500 Hz zero-order hold, and a 100 Hz counter.
std::unique_ptr<Diagram> CounterDiagram() {
  DiagramBuilder b;
  auto& counter = b.AddSystem<Counter>("counter", 0.002);
  auto& slow = b.AddSystem<Counter>("slow", 0.01);
  auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.002, 1);
  b.Connect(counter.output("count"), zoh.input("u"));
  b.ExportOutput(zoh.output("y"), "held");
  b.ExportOutput(counter.output("count"), "count");
  b.ExportOutput(slow.output("count"), "slow");
  return b.Build("counters");
}

ExecutorOptions QuietOptions(double period) {
  ExecutorOptions o = test::TestExecutorOptions();
  o.period_s = period;
  return o;
}

void ExpectCounts(double period) {
  auto d = CounterDiagram();
  ExecutorOptions o = QuietOptions(period);
  o.sched_fifo_priority = 80;  // tried; refused where not permitted (then a note)
  HardwareClockExecutor exec(*d, {}, o);
  const ExecutorStats s = exec.Run(0.2);
  const auto ticks = std::llround(0.2 / period);
  // Under kSkip an overrun on a loaded machine drops ticks; count what ran. A stall at the end of the run can add the
  // one period it overlapped (CI: 101 of 100 with 14 skipped, on a host that stalled this VM for 36 ms).
  EXPECT_NEAR(static_cast<double>(s.ticks + s.skipped_ticks), static_cast<double>(ticks), 3.0);
  EXPECT_GE(s.ticks, ticks / 2);
  EXPECT_EQ(s.stop_reason, StopReason::kDurationElapsed);
  const double count = exec.context().EvalVectorOutput(1)[0];
  const double held = exec.context().EvalVectorOutput(0)[0];
  const double slow = exec.context().EvalVectorOutput(2)[0];
  if (s.skipped_ticks == 0) {
    EXPECT_EQ(count, 100.0);  // 0.2 s at 500 Hz, at either tick period
    EXPECT_EQ(slow, 20.0);
  }
  EXPECT_EQ(held, count - 1.0);  // the hold samples the count before this tick's update is committed
  // One jitter sample per period after the first, one compute sample per tick; a skip (a stalled host) shifts them
  // by the periods it straddled.
  const double slack = s.skipped_ticks == 0 ? 0.0 : 2.0;
  EXPECT_NEAR(static_cast<double>(s.jitter.count), static_cast<double>(s.ticks - 1), slack);
  EXPECT_NEAR(static_cast<double>(s.tick_compute.count), static_cast<double>(s.ticks), slack);
  EXPECT_GT(s.tick_compute.max_us, 0.0);
  EXPECT_LE(s.tick_compute.p50_us, s.tick_compute.p99_us);
  EXPECT_LE(s.tick_compute.p99_us, s.tick_compute.max_us);
  EXPECT_LE(s.jitter.p50_us, s.jitter.max_us);
  EXPECT_GE(s.run_wall_s, 0.19);
  EXPECT_LE(s.run_wall_s, 0.5);  // later only by a stalled host
  EXPECT_EQ(s.ToJson()["stop_reason"], "duration_elapsed");
  EXPECT_TRUE(s.ToJson()["jitter_us"].contains("p99"));
  // SCHED_FIFO was either granted or refused with a note.
  if (!s.sched_fifo) {
    bool noted = false;
    for (const auto& n : s.notes) noted = noted || n.find("SCHED_FIFO") != std::string::npos;
    EXPECT_TRUE(noted);
  }
}

TEST(HardwareClockExecutor, RunsCountersAt2ms) { ExpectCounts(0.002); }
TEST(HardwareClockExecutor, RunsCountersAt1ms) { ExpectCounts(0.001); }

TEST(HardwareClockExecutor, RefusesContinuousStateNamingTheBlock) {
  DiagramBuilder b;
  auto& c = b.AddSystem<Constant>("c", Eigen::VectorXd::Ones(2));
  auto& integ = b.AddSystem<IntegratorBlock>("my_integrator", 2);
  b.Connect(c.output("y"), integ.input("u"));
  b.ExportOutput(integ.output("y"), "y");
  auto d = b.Build("continuous");
  try {
    HardwareClockExecutor exec(*d, {}, QuietOptions(0.002));
    FAIL() << "accepted a diagram with continuous state";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("my_integrator"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("continuous state"), std::string::npos) << e.what();
  }
}

TEST(HardwareClockExecutor, NotesEventsRoundedToTicks) {
  DiagramBuilder b;
  b.AddSystem<Counter>("odd_rate", 0.003);  // not a multiple of the 2 ms tick
  auto d = b.Build("odd");
  HardwareClockExecutor exec(*d, {}, QuietOptions(0.002));
  ASSERT_EQ(exec.notes().size(), 1u);
  EXPECT_NE(exec.notes()[0].find("odd_rate"), std::string::npos);
  exec.Start(0.06);  // 30 ticks; occurrences at 0, 3, 6, ... ms round to ticks 0, 2 (1.5), 3, 4 (4.5 -> 5?) ...
  int ticks = 0;
  while (exec.Tick()) ++ticks;
  exec.Finish();
  EXPECT_EQ(ticks + 1, 30);
  // 60 ms / 3 ms = 20 occurrences, each in its own tick.
  EXPECT_EQ(exec.context().discrete_state()[0], 20.0);
}

// The deployment diagram between mock devices, ticked by hand in this thread: no heap allocation in any tick.
TEST(HardwareClockExecutor, TicksAllocateNothing) {
  auto ctrl_builder = std::make_unique<DiagramBuilder>();
  auto& ctrl = ctrl_builder->AddSystem<test::TestController>("ctrl", 7, 2.0, 0.1);
  auto& zoh = ctrl_builder->AddSystem<ZeroOrderHold>("zoh", 0.002, 7);
  ctrl_builder->Connect(ctrl.output("torque"), zoh.input("u"));
  ctrl_builder->ExportInput(ctrl.input("encoders"), "encoders");
  ctrl_builder->ExportInput(ctrl.input("frame"), "frame");
  ctrl_builder->ExportOutput(zoh.output("y"), "torque");
  ctrl_builder->ExportOutput(ctrl.output("force"), "force");
  auto d = BuildDeploymentDiagram(ctrl_builder->Build("controller"));
  test::MockArm arm(7);
  arm.q_ = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7);
  test::MockTactile biotac(0.01);
  biotac.new_each_read = true;
  ExecutorOptions o = QuietOptions(0.002);
  o.force_output = "force";
  o.safety = SafetyLimits::Uniform(7, 10.0, 10.0, 1.0);
  o.safety->force_limit_N = 20.0;
  o.trace_csv_path = ::testing::TempDir() + "/alloc_trace.csv";
  HardwareClockExecutor exec(*d, {&arm, &biotac, nullptr}, o);
  exec.Start(0.0);
  ASSERT_TRUE(exec.Tick());  // first tick outside the counter
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 500; ++i) ASSERT_TRUE(exec.Tick());
    EXPECT_EQ(counter.count(), 0);
  }
  // The command reached the arm: zoh(-2 q + 0.1), one tick late.
  EXPECT_NEAR(arm.tau_[6], -2.0 * 0.7 + 0.1, 1e-12);
  exec.RequestStop();
  while (exec.Tick()) {}
  const ExecutorStats s = exec.Finish();
  EXPECT_EQ(s.stop_reason, StopReason::kRequested);
  EXPECT_EQ(arm.activates, 1);
  EXPECT_EQ(arm.deactivates, 1);
  EXPECT_EQ(arm.safe_stops.load(), 1);
  EXPECT_GT(s.hold_ticks, 0);
  EXPECT_EQ(s.log_rows_written, s.ticks_executed);
}

// The same, counted inside the real-time thread through the tick hook.
std::atomic<long> g_rt_allocs{0};
std::int64_t g_tick_start_allocs = 0;
long g_hooked_ticks = 0;
void CountingHook(void*, int phase) {
  if (phase == 0) {
    g_tick_start_allocs = test::ThreadAllocations();
  } else {
    g_rt_allocs += test::ThreadAllocations() - g_tick_start_allocs;
    ++g_hooked_ticks;
  }
}

TEST(HardwareClockExecutor, RealTimeThreadTicksAllocateNothing) {
  auto d = CounterDiagram();
  ExecutorOptions o = QuietOptions(0.001);
  o.tick_hook = &CountingHook;
  o.trace_csv_path = ::testing::TempDir() + "/rt_trace.csv";
  HardwareClockExecutor exec(*d, {}, o);
  g_rt_allocs = 0;
  g_hooked_ticks = 0;
  const ExecutorStats s = exec.Run(0.1);
  EXPECT_EQ(g_hooked_ticks, s.ticks);
  EXPECT_EQ(g_rt_allocs.load(), 0);
  std::ifstream trace(o.trace_csv_path);
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header.rfind("t_s,tick,period_us,compute_us", 0), 0u);
  long rows = 0;
  for (std::string line; std::getline(trace, line);) ++rows;
  EXPECT_EQ(rows, s.ticks);
}

std::unique_ptr<Diagram> StallDiagram(long first, long last, double busy_s, bool sleep = false) {
  DiagramBuilder b;
  b.AddSystem<Counter>("counter", 0.002);
  b.AddSystem<test::Staller>("staller", 0.002, first, last, busy_s, sleep);
  return b.Build("stall");
}

TEST(HardwareClockExecutor, OverrunSkipDropsTicks) {
  auto d = StallDiagram(10, 10, 0.0071);  // one tick takes 7.1 ms: releases 11, 12, 13 pass
  HardwareClockExecutor exec(*d, {}, QuietOptions(0.002));
  const ExecutorStats s = exec.Run(0.1);
  EXPECT_GE(s.overruns, 1);
  EXPECT_GE(s.skipped_ticks, 3);
  EXPECT_EQ(s.missed_deadlines, s.skipped_ticks);
  // Every release is run or skipped; a host stall in the last ticks can skip releases past the end (release 50 and
  // on), so the count may exceed 50 but never fall short.
  EXPECT_GE(s.ticks + s.skipped_ticks, 50);
  EXPECT_LE(s.ticks, 47);
  EXPECT_EQ(s.stop_reason, StopReason::kDurationElapsed);
}

TEST(HardwareClockExecutor, OverrunCatchUpRunsEveryTick) {
  auto d = StallDiagram(10, 10, 0.0071);
  ExecutorOptions o = QuietOptions(0.002);
  o.overrun_policy = OverrunPolicy::kCatchUp;
  HardwareClockExecutor exec(*d, {}, o);
  const ExecutorStats s = exec.Run(0.1);
  EXPECT_GE(s.overruns, 1);
  EXPECT_GE(s.missed_deadlines, 3);
  EXPECT_EQ(s.skipped_ticks, 0);
  EXPECT_EQ(s.ticks, 50);
  EXPECT_EQ(exec.context().discrete_state()[0], 50.0);  // the counter ran every tick
}

TEST(HardwareClockExecutor, OverrunStopStopsSafely) {
  auto d = StallDiagram(10, 10, 0.0071);
  ExecutorOptions o = QuietOptions(0.002);
  o.overrun_policy = OverrunPolicy::kStop;
  HardwareClockExecutor exec(*d, {}, o);
  const ExecutorStats s = exec.Run(1.0);
  EXPECT_EQ(s.stop_reason, StopReason::kOverrun);
  EXPECT_LE(s.ticks, 12);
  EXPECT_LT(s.run_wall_s, 0.5);
}

TEST(HardwareClockExecutor, WatchdogStopsAStalledLoop) {
  auto d = StallDiagram(5, 5, 0.15, /*sleep=*/true);
  ExecutorOptions o = QuietOptions(0.002);
  o.watchdog_timeout_s = 0.03;
  HardwareClockExecutor exec(*d, {}, o);
  const ExecutorStats s = exec.Run(1.0);
  EXPECT_EQ(s.stop_reason, StopReason::kWatchdog);
  EXPECT_NE(s.stop_detail.find("stalled"), std::string::npos) << s.stop_detail;
  EXPECT_LT(s.run_wall_s, 0.5);
  EXPECT_LE(s.ticks, 8);
}

TEST(HardwareClockExecutor, ExceptionInABlockBecomesASafeStop) {
  DiagramBuilder b;
  b.AddSystem<test::Thrower>("thrower", 7);
  auto d = b.Build("throws");
  HardwareClockExecutor exec(*d, {}, QuietOptions(0.002));
  const ExecutorStats s = exec.Run(1.0);
  EXPECT_EQ(s.stop_reason, StopReason::kTickException);
  EXPECT_NE(s.stop_detail.find("boom"), std::string::npos);
  EXPECT_EQ(s.ticks, 7);  // the throwing tick did not complete
}

TEST(HardwareClockExecutor, SigintStopsCleanly) {
  auto d = CounterDiagram();
  ExecutorOptions o = QuietOptions(0.002);
  o.handle_signals = true;
  o.trace_csv_path = ::testing::TempDir() + "/sigint_trace.csv";
  HardwareClockExecutor exec(*d, {}, o);
  // A process-directed SIGINT, as a Ctrl-C is (raise() would direct it at the raiser thread alone, which under
  // ThreadSanitizer ends before its deferred signal is handled).
  // The signal comes once the run has installed its handler (its start, the trace's ring and files, can take tens
  // of milliseconds under a sanitizer) and has ticked a while. If the run ended early for another reason, its
  // handler is gone and the signal would end the test program: the raiser then sends nothing and the stop reason
  // below says why.
  std::atomic<bool> run_returned{false};
  std::thread raiser([&run_returned] {
    for (int i = 0; i < 5000 && !realtime::StopSignals::Installed() && !run_returned.load(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    if (!run_returned.load()) ::kill(::getpid(), SIGINT);
  });
  const ExecutorStats s = exec.Run(5.0);
  run_returned.store(true);
  raiser.join();
  EXPECT_EQ(s.stop_reason, StopReason::kSignal) << StopReasonName(s.stop_reason) << ": " << s.stop_detail;
  EXPECT_NE(s.stop_detail.find("SIGINT"), std::string::npos);
  EXPECT_LT(s.run_wall_s, 1.0);
  EXPECT_EQ(s.log_rows_written, s.ticks_executed);  // flushed, up to the last tick
  EXPECT_EQ(s.ticks_executed, s.ticks + 1);         // the tick that saw the signal ran no diagram
  // The default disposition is back: a handler is no longer installed.
  struct sigaction now {};
  sigaction(SIGINT, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
}

TEST(HardwareClockExecutor, ParsesOverrunPolicies) {
  EXPECT_EQ(ParseOverrunPolicy("skip"), OverrunPolicy::kSkip);
  EXPECT_EQ(ParseOverrunPolicy("catch_up"), OverrunPolicy::kCatchUp);
  EXPECT_EQ(ParseOverrunPolicy("stop"), OverrunPolicy::kStop);
  EXPECT_THROW(ParseOverrunPolicy("retry"), std::invalid_argument);
}

}  // namespace
}  // namespace palpate

namespace palpate {
namespace {

const char* ParityName(double v) { return static_cast<long>(v) % 2 == 0 ? "even" : "odd"; }

// A TraceSource with two columns: the number of rows filled and a constant.
class CountingSource final : public TraceSource {
 public:
  std::vector<std::string> trace_columns() const override { return {"src_rows", "src_const"}; }
  void FillTraceRow(double* out) const noexcept override {
    out[0] = static_cast<double>(++rows);
    out[1] = 42.0;
  }
  mutable long rows = 0;
};

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::size_t pos = 0;
    for (;;) {
      const std::size_t comma = line.find(',', pos);
      fields.push_back(line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    rows.push_back(std::move(fields));
  }
  return rows;
}

// Diagram outputs in the trace (with a text label column) and a trace source's columns after them, from manual
// ticks: the values of each row are those of its tick, and the ticks stay allocation-free.
TEST(HardwareClockExecutor, TracesDiagramOutputsWithLabelsAndSourceColumns) {
  auto d = CounterDiagram();
  ExecutorOptions o = QuietOptions(0.002);
  o.trace_csv_path = ::testing::TempDir() + "/outputs_trace.csv";
  o.trace_outputs = {{"count", &ParityName}, {"slow", nullptr}};
  CountingSource source;
  ExecutorDevices devices;
  devices.trace_source = &source;
  HardwareClockExecutor exec(*d, devices, o);
  exec.Start(0.0);
  ASSERT_TRUE(exec.Tick());
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(exec.Tick());
    EXPECT_EQ(counter.count(), 0);
  }
  exec.RequestStop();
  while (exec.Tick()) {}
  const ExecutorStats s = exec.Finish();
  const auto rows = ReadCsv(o.trace_csv_path);
  ASSERT_GE(rows.size(), 22u);
  const auto& h = rows[0];
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < h.size(); ++i)
      if (h[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  };
  const int count = col("count"), name = col("count_name"), slow = col("slow"), src = col("src_rows"),
            cst = col("src_const");
  EXPECT_EQ(name, count + 1);
  EXPECT_EQ(src, static_cast<int>(h.size()) - 2);  // the source's columns come last
  for (std::size_t r = 1; r <= 21; ++r) {
    ASSERT_EQ(rows[r].size(), h.size());
    // Tick k (row k + 1) evaluates the counter after its k + 1 updates (0 .. k).
    const long expected = static_cast<long>(r);
    EXPECT_EQ(std::stol(rows[r][static_cast<std::size_t>(count)]), expected) << "row " << r;
    EXPECT_EQ(rows[r][static_cast<std::size_t>(name)], expected % 2 == 0 ? "even" : "odd") << "row " << r;
    EXPECT_EQ(std::stol(rows[r][static_cast<std::size_t>(src)]), static_cast<long>(r));
    EXPECT_EQ(rows[r][static_cast<std::size_t>(cst)], "42");
  }
  // The slow (100 Hz) counter: 1 + floor(k / 5) updates at tick k.
  EXPECT_EQ(std::stol(rows[6][static_cast<std::size_t>(slow)]), 2);
  EXPECT_EQ(s.log_rows_written, static_cast<std::int64_t>(rows.size()) - 1);
  // The controller compute time is recorded for every tick that ran the diagram.
  EXPECT_EQ(s.controller_compute.count, s.ticks);
  EXPECT_TRUE(s.ToJson().contains("controller_compute_us"));
}

// With a tactile device the trace carries the latest frame's raw channels, named as a BioTac recording's columns,
// so that the trace reads back as a recording (BioTacRecording::Read, as `palpate features` reads it); the ticks
// stay allocation-free.
TEST(HardwareClockExecutor, TracesTheRawFrameAsABioTacRecording) {
  const std::string recording = ::testing::TempDir() + "/raw_frame_source.csv";
  {
    std::ofstream out(recording);
    out << "t_s";
    for (int e = 1; e <= 19; ++e) out << ",E" << e;
    out << ",PDC,PAC,TDC,TAC\n";
    for (int i = 0; i < 40; ++i) {  // 100 Hz rows: E_k = 3000 + 10 k + i, PDC = 2000 + 3 i, PAC 1900 + i
      out << 0.01 * i;
      for (int e = 1; e <= 19; ++e) out << "," << 3000 + 10 * e + i;
      out << "," << 2000 + 3 * i << "," << 1900 + i << ",2500," << 20 + i % 3 << "\n";
    }
  }
  ReplayOptions ro;
  ro.read_period_s = 0.002;  // one tick per read: the frame changes every 5 ticks
  ReplayTactileDevice biotac(recording, ro);
  DiagramBuilder b;
  auto& src = b.AddSystem<TactileDeviceSource>("biotac");
  b.AddSystem<Counter>("counter", 0.002);
  b.ExportOutput(src.output("frame"), "frame");
  auto d = b.Build("raw");
  ExecutorOptions o = QuietOptions(0.002);
  o.trace_csv_path = ::testing::TempDir() + "/raw_frame_trace.csv";
  HardwareClockExecutor exec(*d, {nullptr, &biotac, nullptr}, o);
  exec.Start(0.0);
  ASSERT_TRUE(exec.Tick());
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 150; ++i) ASSERT_TRUE(exec.Tick());
    EXPECT_EQ(counter.count(), 0);
  }
  exec.RequestStop();
  while (exec.Tick()) {}
  exec.Finish();
  const BioTacRecording rec = BioTacRecording::Read(o.trace_csv_path);
  ASSERT_GE(rec.size(), 151);  // and the stop's tick
  for (int k = 0; k < rec.size(); ++k) {
    const int row = k / 5;  // the recording's row the tick saw
    const BioTacRecordingRow& r = rec.rows[static_cast<std::size_t>(k)];
    EXPECT_DOUBLE_EQ(r.t, 0.002 * k);
    EXPECT_EQ(r.E[0], 3010 + row) << "tick " << k;
    EXPECT_EQ(r.E[18], 3190 + row) << "tick " << k;
    EXPECT_EQ(r.pdc, 2000 + 3 * row) << "tick " << k;
    EXPECT_EQ(r.pac, 1900 + row) << "tick " << k;
    EXPECT_EQ(r.tdc, 2500) << "tick " << k;
    EXPECT_EQ(r.tac, 20 + row % 3) << "tick " << k;
  }
  // The executor's own columns are still there, as extras of the recording.
  EXPECT_NE(std::find(rec.extra_columns.begin(), rec.extra_columns.end(), "frame_seq"), rec.extra_columns.end());
  // Without trace_frame the columns are left out.
  o.trace_frame = false;
  o.trace_csv_path = ::testing::TempDir() + "/no_raw_frame_trace.csv";
  HardwareClockExecutor plain(*d, {nullptr, &biotac, nullptr}, o);
  plain.Start(0.0);
  plain.Tick();
  plain.RequestStop();
  while (plain.Tick()) {}
  plain.Finish();
  const auto rows = ReadCsv(o.trace_csv_path);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(std::find(rows[0].begin(), rows[0].end(), "E1"), rows[0].end());
}

// The progress callback runs in Run()'s calling thread, about once per progress period, with the latest tick's
// time and traced outputs; the real-time thread's ticks stay allocation-free meanwhile.
TEST(HardwareClockExecutor, ReportsProgressFromTheCallingThread) {
  auto d = CounterDiagram();
  ExecutorOptions o = QuietOptions(0.002);
  // Every tick runs, late ones too: under kSkip a host that stalls this VM skips tick numbers, and the counters
  // (one update per tick run) then trail the tick index the report carries.
  o.overrun_policy = OverrunPolicy::kCatchUp;
  o.tick_hook = &CountingHook;
  o.trace_outputs = {{"count", nullptr}, {"slow", nullptr}};
  o.progress_period_s = 0.05;
  std::vector<ExecutorProgress> reports;
  std::vector<std::thread::id> threads;
  o.progress = [&](const ExecutorProgress& p) {
    reports.push_back(p);
    threads.push_back(std::this_thread::get_id());
  };
  HardwareClockExecutor exec(*d, {}, o);
  g_rt_allocs = 0;
  g_hooked_ticks = 0;
  const ExecutorStats s = exec.Run(0.4);
  EXPECT_EQ(g_rt_allocs.load(), 0);
  EXPECT_EQ(g_hooked_ticks, s.ticks);
  // 0.4 s at one report per 50 ms: about 7; fewer only if the host stalls this VM.
  ASSERT_GE(reports.size(), 3u);
  EXPECT_LE(reports.size(), 9u);
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const ExecutorProgress& p = reports[i];
    EXPECT_EQ(threads[i], std::this_thread::get_id());
    EXPECT_DOUBLE_EQ(p.duration_s, 0.4);
    EXPECT_DOUBLE_EQ(p.t_s, 0.002 * static_cast<double>(p.tick));
    ASSERT_EQ(p.num_outputs, 2);
    // Tick k evaluates the counter after its k + 1 updates; the 100 Hz one after 1 + floor(k / 5).
    EXPECT_EQ(p.outputs[0], static_cast<double>(p.tick + 1));
    EXPECT_EQ(p.outputs[1], static_cast<double>(1 + p.tick / 5));
    EXPECT_TRUE(std::isnan(p.force_N));  // no force output configured
    if (i > 0) { EXPECT_GT(p.tick, reports[i - 1].tick); }
  }
}

TEST(HardwareClockExecutor, RefusesUnknownOrLabelledVectorTraceOutputs) {
  auto d = CounterDiagram();
  ExecutorOptions o = QuietOptions(0.002);
  o.trace_outputs = {{"phase", nullptr}};
  try {
    HardwareClockExecutor exec(*d, {}, o);
    FAIL() << "accepted a trace output the diagram lacks";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'phase'"), std::string::npos) << e.what();
  }
}

// Run() activates the devices in its real-time thread; an activation that throws ends Run() with that error,
// and every device is deactivated.
class ThrowingActivateArm final : public ArmDevice {
 public:
  std::string name() const override { return "bad_arm"; }
  void Configure() override { set_state(DeviceState::kConfigured); }
  void Activate() override { throw std::runtime_error("no power on the arm"); }
  void Deactivate() override { ++deactivates; }
  const char* fault() const noexcept override { return nullptr; }
  int num_joints() const override { return 7; }
  bool ReadArm(ArmReading*) noexcept override { return true; }
  bool WriteTorque(const Eigen::Ref<const Eigen::VectorXd>&) noexcept override { return true; }
  void SafeStop(const char*) noexcept override {}
  int deactivates = 0;
};

TEST(HardwareClockExecutor, RunReportsAFailedActivation) {
  DiagramBuilder b;
  b.AddSystem<ArmDeviceSource>("arm", 7);
  auto& hold = b.AddSystem<Constant>("hold", Eigen::VectorXd::Zero(7));
  auto& sink = b.AddSystem<ArmTorqueSink>("arm_command", 7);
  b.Connect(hold.output("y"), sink.input("torque"));
  auto d = b.Build("arm_only");
  ThrowingActivateArm arm;
  ExecutorOptions o = QuietOptions(0.002);
  o.safety = SafetyLimits::Uniform(7, 10.0, 10.0, 1.0);
  o.safety->require_tactile = false;
  HardwareClockExecutor exec(*d, {&arm, nullptr, nullptr}, o);
  try {
    exec.Run(0.1);
    FAIL() << "Run() hid the failed activation";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no power on the arm"), std::string::npos) << e.what();
  }
  EXPECT_GE(arm.deactivates, 1);
  EXPECT_EQ(exec.ticks_run(), 0);
}

}  // namespace
}  // namespace palpate
