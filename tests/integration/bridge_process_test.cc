// Issue 8's bridge must-shows with two real processes: the built `palpate` binary runs `palpate emulator` (the
// driver: palpate's plant and sensor model behind the bridge socket) and `palpate deploy --device bridge:PATH` (the
// exploration controller on the hardware-clock executor), both in lockstep (the world advances one arm period per
// torque command: the only configuration in which a 2-core machine emulates a contact reliably; see
// hardware/README.md). Every process is bounded by a wall-clock limit and killed past it: a failing test fails, it
// does not hang. Nothing here asserts a duration.
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/palpate_child.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;
using test_support::Clock;

using test_support::Since;
using Child = test_support::PalpateChild;

bool WaitForFile(const std::string& path, double timeout_s) {
  return test_support::WaitFor([&] { return fs::exists(path); }, timeout_s);
}

struct TempDir : test_support::ShortTempDir {
  TempDir() : ShortTempDir("pbp") {}
};

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in, nullptr, false);
}

// The numbers of one CSV column (by header name), and the number of data rows. Only complete lines count: a file
// still being written (the emulator's truth.csv.part) may end in half a line.
std::vector<double> Column(const std::string& path, const std::string& name, long* rows = nullptr) {
  std::ifstream in(path);
  std::string header, line;
  std::vector<double> out;
  if (!std::getline(in, header)) return out;
  std::stringstream hs(header);
  long col = -1, i = 0;
  for (std::string n; std::getline(hs, n, ','); ++i)
    if (n == name) col = i;
  long n = 0;
  while (std::getline(in, line) && !in.eof()) {
    ++n;
    if (col < 0) continue;
    std::stringstream ls(line);
    std::string field;
    for (long c = 0; c <= col; ++c) std::getline(ls, field, ',');
    out.push_back(std::strtod(field.c_str(), nullptr));
  }
  if (rows != nullptr) *rows = n;
  return out;
}

std::vector<std::string> EmulatorArgs(const std::string& socket, const std::string& material,
                                      const std::string& truth) {
  std::vector<std::string> a = {"emulator", "--socket",    socket, "--material", material,  "--tilt-deg",
                                "5,5",      "--offset-mm", "0,0",  "--lockstep", "--max-s", "100"};
  if (!truth.empty()) a.insert(a.end(), {"--truth-csv", truth});
  return a;
}

std::vector<std::string> DeployArgs(const std::string& socket, const std::string& out, const std::string& truth) {
  // The controller's scenario is the default one (target, gains, the sensor calibration); the world, material and
  // tilt included, is the emulator's (deploy refuses world options with a bridge).
  std::vector<std::string> a = {"deploy", "--device", "bridge:" + socket, "--lockstep", "--duration", "12",
                                "--out",  out};
  if (!truth.empty()) a.insert(a.end(), {"--truth", truth});
  return a;
}

void PressHoldsTheTarget(const std::string& material) {
  TempDir tmp;
  ASSERT_FALSE(tmp.path.empty());
  const std::string socket = tmp.path + "/s", truth = tmp.path + "/truth.csv", out = tmp.path + "/out";
  const auto t0 = Clock::now();
  Child emulator(EmulatorArgs(socket, material, truth), tmp.path + "/emulator.log");
  ASSERT_TRUE(WaitForFile(socket, 30.0)) << "the emulator never created its socket:\n" << emulator.log();
  Child deploy(DeployArgs(socket, out, truth), tmp.path + "/deploy.log");
  const bool deploy_done = deploy.Wait(120.0);
  const bool emulator_done = emulator.Wait(15.0);
  std::printf("%s over the bridge (two processes, lockstep): %.1f s wall\n--- deploy\n%s--- emulator\n%s",
              material.c_str(), Since(t0), deploy.log().c_str(), emulator.log().c_str());
  ASSERT_TRUE(deploy_done) << "deploy did not finish within 120 s";
  EXPECT_TRUE(deploy.exited_normally());
  EXPECT_TRUE(emulator_done);
  EXPECT_TRUE(emulator.exited_normally());
  EXPECT_NE(emulator.log().find("stop: duration_elapsed"), std::string::npos);

  const nlohmann::json j = ReadJson(out + "/summary.json");
  ASSERT_TRUE(j.is_object()) << "no summary.json";
  EXPECT_EQ(j["executor"]["stop_reason"], "duration_elapsed") << j["executor"]["stop_detail"];
  EXPECT_EQ(j["lockstep"], true);
  EXPECT_EQ(j["bridge"]["driver_lockstep"], true);
  EXPECT_EQ(j["truth"]["merged"], true);
  EXPECT_EQ(j["truth"]["matched_rows"], j["truth"]["trace_rows"]);  // every tick read a state the world recorded
  EXPECT_EQ(j["hold"]["from"], "hold_phase");
  const double f = j["hold"]["normal_force_est_N"];
  EXPECT_NEAR(f, 10.0, 0.5);
  ASSERT_TRUE(j["hold"].contains("facet_tilt_error_deg"));
  EXPECT_LT(j["hold"]["facet_tilt_error_deg"].get<double>(), 2.0);
  EXPECT_EQ(j["held_target"], true) << j.dump(2);
}

TEST(BridgeProcess, AluminumPressHoldsTheTargetThroughTheEmulatorProcess) { PressHoldsTheTarget("aluminum"); }

TEST(BridgeProcess, PolyurethanePressHoldsTheTargetThroughTheEmulatorProcess) {
  PressHoldsTheTarget("polyurethane_30a");
}

// kill -9 of the emulator mid-press (in contact, about 10 N on the skin): deploy stops safely with the peer's loss
// as its reason, exits normally, and leaves the trace up to the fault and its summary on disk.
TEST(BridgeProcess, KilledEmulatorMidPressIsASafeStopWithTheTraceOnDisk) {
  TempDir tmp;
  ASSERT_FALSE(tmp.path.empty());
  const std::string socket = tmp.path + "/s", truth = tmp.path + "/truth.csv", out = tmp.path + "/out";
  Child emulator(EmulatorArgs(socket, "aluminum", truth), tmp.path + "/emulator.log");
  ASSERT_TRUE(WaitForFile(socket, 30.0)) << emulator.log();
  Child deploy(DeployArgs(socket, out, ""), tmp.path + "/deploy.log");
  // Mid-press: the world's own record (written as it goes) shows the skin in contact with a few newtons on it.
  const auto t0 = Clock::now();
  double contact_force = 0.0, world_t = 0.0;
  while (Since(t0) < 90.0 && contact_force < 5.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::vector<double> f = Column(truth + ".part", "true_normal_force_N");
    const std::vector<double> t = Column(truth + ".part", "emu_t_s");
    if (!f.empty()) contact_force = f.back(), world_t = t.back();
    if (waitpid(deploy.pid(), nullptr, WNOHANG) != 0) break;  // deploy ended early: fails below
  }
  ASSERT_GE(contact_force, 5.0) << "never pressed:\n" << deploy.log() << emulator.log();
  ASSERT_EQ(kill(emulator.pid(), SIGKILL), 0);
  const auto killed = Clock::now();
  const bool emulator_done = emulator.Wait(5.0);
  const bool deploy_done = deploy.Wait(30.0);
  std::printf("killed the emulator at world t = %.2f s (%.1f N); deploy ended %.2f s later\n--- deploy\n%s", world_t,
              contact_force, Since(killed), deploy.log().c_str());
  EXPECT_TRUE(emulator_done && emulator.killed_by(SIGKILL));
  ASSERT_TRUE(deploy_done) << "deploy hung after the emulator died";
  EXPECT_TRUE(deploy.exited_with(3)) << "deploy crashed, or did not report the safe stop in its exit code";

  const nlohmann::json j = ReadJson(out + "/summary.json");
  ASSERT_TRUE(j.is_object()) << "no summary.json";
  EXPECT_EQ(j["executor"]["stop_reason"], "device_fault");
  const std::string detail = j["executor"]["stop_detail"];
  EXPECT_NE(detail.find("the driver closed the connection"), std::string::npos) << detail;
  EXPECT_EQ(j["held_target"], false);
  // The trace up to the fault: one row per tick, in contact at the end, its last row at the world's time of the
  // kill (within what the world simulated between our look at its record and the kill).
  long rows = 0;
  const std::vector<double> t = Column(out + "/trace.csv", "t_s", &rows);
  const std::vector<double> force = Column(out + "/trace.csv", "force_N");
  ASSERT_GT(rows, 0) << "no trace";
  EXPECT_EQ(rows, j["executor"]["ticks_executed"].get<long>());
  EXPECT_EQ(j["executor"]["log_rows_dropped"].get<long>(), 0);
  EXPECT_GE(t.back(), world_t - 0.01);
  EXPECT_LT(t.back(), world_t + 5.0);
  EXPECT_GT(force.back(), 2.0);  // the estimated force at the fault: still pressing
}

}  // namespace
}  // namespace palpate
