#include "hardware/replay_tactile_device.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "hardware/hardware_clock_executor.h"
#include "hardware/tactile_device_source.h"
#include "systems/framework/diagram_builder.h"
#include "tests/hardware/mock_devices.h"

namespace palpate {
namespace {

// rows at 10 ms: E1 = 3000 + i, PDC = 2000 + 10 i.
std::string WriteRecording(int rows) {
  const std::string path = ::testing::TempDir() + "/replay_" + std::to_string(rows) + ".csv";
  std::ofstream out(path);
  out << "t_s";
  for (int e = 1; e <= 19; ++e) out << ",E" << e;
  out << ",PDC,PAC,TDC,TAC\n";
  for (int i = 0; i < rows; ++i) {
    out << 5.0 + 0.01 * i;
    for (int e = 1; e <= 19; ++e) out << "," << (e == 1 ? 3000 + i : 3100);
    out << "," << 2000 + 10 * i << ",2048,2500,10\n";
  }
  return path;
}

TEST(ReplayTactileDevice, PlaysAtTheRecordingsRate) {
  ReplayTactileDevice device(WriteRecording(10));
  EXPECT_EQ(device.num_frames(), 10);
  EXPECT_NEAR(device.frame_period(), 0.01, 1e-9);
  device.Configure();
  device.Activate();
  const double t0 = test::MonotonicNow();
  TactileReading r;
  std::vector<double> first_seen(11, -1.0);
  while (test::MonotonicNow() - t0 < 0.15) {
    ASSERT_TRUE(device.ReadFrame(&r));
    if (r.valid && first_seen[r.frame.sequence] < 0) first_seen[r.frame.sequence] = test::MonotonicNow() - t0;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  for (int k = 1; k <= 10; ++k) {
    ASSERT_GE(first_seen[static_cast<std::size_t>(k)], 0.0) << "frame " << k << " never seen";
    // Never early; late only by the polling and the machine's load (a host that stalls this VM can hold the poller
    // back tens of milliseconds, as CI saw elsewhere).
    EXPECT_GE(first_seen[static_cast<std::size_t>(k)], 0.01 * (k - 1) - 5e-4) << "frame " << k;
    EXPECT_LE(first_seen[static_cast<std::size_t>(k)], 0.01 * (k - 1) + 0.05) << "frame " << k;
  }
  EXPECT_EQ(r.frame.sequence, 10u);  // it ended and holds the last frame
  EXPECT_EQ(r.frame.E(1), 3009);
  EXPECT_EQ(r.frame.pdc, 2090);
  EXPECT_EQ(r.frame.pac[21], 2048);
  EXPECT_DOUBLE_EQ(r.frame.t, 5.09);
  EXPECT_EQ(device.frames_played(), 10);
}

TEST(ReplayTactileDevice, LoopsWhenAsked) {
  ReplayTactileDevice device(WriteRecording(5), ReplayOptions{true, 2.0});  // 5 rows, 2x speed: 25 ms a loop
  using Clock = std::chrono::steady_clock;
  const auto before_activate = Clock::now();
  device.Activate();
  const auto after_activate = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(110));
  TactileReading r;
  const auto before_read = Clock::now();
  device.ReadFrame(&r);
  const auto after_read = Clock::now();
  // About 110 ms at 2x = 220 ms of recording = 4.4 loops of 50 ms: frame 23 (the sequence counts on over loops).
  // The frame is the one due at the read's time on the recording's clock, a frame every 5 ms of wall time; the
  // bounds are the read's time as measured around the two calls (a loaded host may sleep longer than asked).
  auto frame_at = [](Clock::duration d) { return std::floor(std::chrono::duration<double>(d).count() / 0.005) + 1; };
  EXPECT_GE(static_cast<double>(r.frame.sequence), frame_at(before_read - after_activate));
  EXPECT_LE(static_cast<double>(r.frame.sequence), frame_at(after_read - before_activate));
  EXPECT_GE(r.frame.sequence, 22u);
  EXPECT_EQ(device.frames_played(), static_cast<long>(r.frame.sequence));
}

TEST(ReplayTactileDevice, EndOfRecordingIsAStaleSensorStop) {
  ReplayTactileDevice device(WriteRecording(10));
  DiagramBuilder b;
  auto& src = b.AddSystem<TactileDeviceSource>("biotac");
  b.ExportOutput(src.output("frame"), "frame");
  auto d = b.Build("replay");
  ExecutorOptions o;
  o.quiet = true;
  o.handle_signals = false;
  o.lock_memory = false;
  o.sched_fifo_priority = 0;
  HardwareClockExecutor exec(*d, {nullptr, &device, nullptr}, o);
  const ExecutorStats s = exec.Run(2.0);
  EXPECT_EQ(s.stop_reason, StopReason::kStaleSensor);
  // The last frame is due at 90 ms of the recording's clock, which starts when the device is activated; the stop
  // comes once it is 30 ms stale (later still if the host stalls the VM). The executor counts its ticks from its
  // first one, which comes after the activation by the start's cost (tens of ms under a sanitizer), so the count
  // is bounded below by the last frame's time and a part of the stale window.
  EXPECT_GE((s.ticks + s.skipped_ticks) * 0.002, 0.1);
  EXPECT_LE((s.ticks + s.skipped_ticks) * 0.002, 0.3);
  EXPECT_EQ(exec.context().EvalOutput<BioTacFrame>(0).sequence, 10u);  // the diagram saw the last frame
}

// Paced by reads: the replay's clock is the number of reads times read_period_s, not the wall clock, so a loop that
// ticks faster or slower than real time (a lockstep deploy) still sees one recorded second per second of ticks.
TEST(ReplayTactileDevice, PacedByReadsFollowsTheTicksNotTheWallClock) {
  ReplayOptions o;
  o.read_period_s = 0.002;  // 10 ms rows: a new frame every 5 reads
  ReplayTactileDevice device(WriteRecording(10), o);
  device.Activate();
  TactileReading r;
  for (int read = 0; read < 60; ++read) {
    ASSERT_TRUE(device.ReadFrame(&r));
    const std::uint32_t expected = static_cast<std::uint32_t>(std::min(read / 5 + 1, 10));
    ASSERT_TRUE(r.valid);
    ASSERT_EQ(r.frame.sequence, expected) << "read " << read;
    ASSERT_EQ(r.frame.E(1), 3000 + expected - 1) << "read " << read;
  }
  EXPECT_EQ(device.frames_played(), 10);
  // A second Activate starts the recording over.
  device.Activate();
  ASSERT_TRUE(device.ReadFrame(&r));
  EXPECT_EQ(device.frames_played(), 1);
  EXPECT_THROW(ReplayTactileDevice(WriteRecording(3), ReplayOptions{false, 1.0, -1.0}), std::invalid_argument);
}

// A recording with a bad value is refused naming the file, the line and the column.
TEST(ReplayTactileDevice, RefusesABadRecordingNamingFileAndLine) {
  const std::string path = ::testing::TempDir() + "/replay_bad.csv";
  {
    std::ofstream out(path);
    out << "t_s";
    for (int e = 1; e <= 19; ++e) out << ",E" << e;
    out << ",PDC,PAC,TDC,TAC\n";
    for (int i = 0; i < 3; ++i) {
      out << 0.01 * i;
      for (int e = 1; e <= 19; ++e) out << "," << (i == 2 && e == 4 ? "12x" : "3000");
      out << ",2000,2048,2500,10\n";
    }
  }
  try {
    ReplayTactileDevice device(path);
    FAIL() << "a malformed recording was accepted";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("line 4"), std::string::npos) << m;
    EXPECT_NE(m.find("column 5"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace palpate
