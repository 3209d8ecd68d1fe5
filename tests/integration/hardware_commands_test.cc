// `palpate deploy` and `palpate emulator` as processes, on bad input: option values out of range (exit 2), a
// bridge driver that sends a non-finite joint angle (a device fault and a safe stop, exit 3, the trace on disk),
// SIGINT during a deploy (exit 3 after a safe stop), and the emulator's socket: a stalled client, a second
// emulator on the same path, SIGTERM, a malformed client record. Every process is bounded by a wall-clock limit.
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/palpate_child.h"

#include "hardware/bridge_device.h"
#include "hardware/bridge_protocol.h"
#include "hardware/bridge_server.h"
#include "hardware/deploy_trace.h"
#include "systems/common/subprocess.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;
using test_support::Clock;

using test_support::Since;
using Child = test_support::PalpateChild;

using test_support::WaitFor;

struct TempDir : test_support::ShortTempDir {
  TempDir() : ShortTempDir("phc") {}
};

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in, nullptr, false);
}

// A client that connects to the socket and never says a word.
int ConnectSilently(const std::string& path) {
  const int fd = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", path.c_str());
  if (fd < 0 || connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) return -1;
  return fd;
}

SubprocessResult Palpate(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {PALPATE_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  SubprocessOptions o;
  o.timeout_s = 60.0;  // a refused command line returns at once; one taken as valid might run on
  return RunSubprocess(argv, o);
}

TEST(DeployCommand, DurationOutsideItsRangeIsACommandLineError) {
  TempDir tmp;
  for (const char* bad : {"-1", "nan", "1e12", "0", "inf", "12s"}) {
    const SubprocessResult r = Palpate({"deploy", "--duration", bad, "--out", tmp.path + "/out"});
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--duration"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(0, 3600]"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(tmp.path + "/out")) << bad;  // refused before anything ran
  }
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--period-ms", "nan"},
                                              {"--max-lag-ms", "nan"},
                                              {"--tilt-deg", "nan,0"},
                                              {"--device", "usb"}}) {
    std::vector<std::string> args = {"deploy", "--out", tmp.path + "/out"};
    args.insert(args.end(), bad.begin(), bad.end());
    const SubprocessResult r = Palpate(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0] << " " << bad[1] << ": " << r.output;
    EXPECT_NE(r.output.find(bad[0]), std::string::npos) << r.output;
  }
}

TEST(EmulatorCommand, OptionValuesOutsideTheirRangeAreACommandLineError) {
  TempDir tmp;
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--max-s", "-1"}, {"--max-s", "nan"}, {"--max-lag-ms", "nan"}, {"--accept-s", "0"}}) {
    std::vector<std::string> args = {"emulator", "--socket", tmp.path + "/s"};
    args.insert(args.end(), bad.begin(), bad.end());
    const SubprocessResult r = Palpate(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0] << " " << bad[1] << ": " << r.output;
    EXPECT_NE(r.output.find(bad[0]), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(tmp.path + "/s"));
  }
  EXPECT_EQ(Palpate({"emulator", "--help"}).exit_code, 0);
  EXPECT_EQ(Palpate({"emulator", "--no-such-option"}).exit_code, 2);
  EXPECT_EQ(Palpate({"emulator"}).exit_code, 2);  // --socket is required
}

TEST(DeployCommand, SigintEndsInASafeStopWithExitCodeThreeAndTheTraceWritten) {
  TempDir tmp;
  const std::string out = tmp.path + "/out";
  Child deploy({"deploy", "--device", "emulated", "--lockstep", "--duration", "60", "--out", out},
               tmp.path + "/deploy.log");
  // Running once the trace has rows.
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out + "/trace.csv") && fs::file_size(out + "/trace.csv") > 4096; }, 90.0))
      << deploy.log();
  deploy.Signal(SIGINT);
  ASSERT_TRUE(deploy.Wait(60.0)) << deploy.log();
  EXPECT_EQ(deploy.exit_code(), 3) << deploy.log();
  const nlohmann::json j = ReadJson(out + "/summary.json");
  ASSERT_TRUE(j.is_object()) << deploy.log();
  EXPECT_EQ(j["executor"]["stop_reason"], "signal");
  EXPECT_NE(j["executor"]["stop_detail"].get<std::string>().find("SIGINT"), std::string::npos);
  const DeployTrace t = ReadDeployTrace(out + "/trace.csv");
  EXPECT_GT(t.rows, 10u);
  EXPECT_EQ(static_cast<long>(t.rows), j["executor"]["log_rows_written"].get<long>());  // flushed to the last row
}

// A lockstep driver in this process whose arm holds still at the pressing pose, q3 NaN from state `bad_from` on.
void NanDriver(BridgeServer* server, int bad_from, std::string* end) {
  try {
    server->Accept(60.0);
  } catch (const std::exception& e) {
    *end = std::string("accept: ") + e.what();
    return;
  }
  const Eigen::VectorXd pose = WamPressingPose();
  Eigen::VectorXd q = pose, qdot = Eigen::VectorXd::Zero(7);
  BioTacFrame frame;
  frame.electrodes.fill(3000);
  frame.pdc = 2000;
  const double T = 0.002;
  for (int k = 0;; ++k) {
    if (k % 5 == 0) {
      frame.sequence = static_cast<std::uint32_t>(k / 5 + 1);
      frame.t = k * T;
      server->SendFrame(frame);
    }
    q = pose;
    if (k >= bad_from) q[2] = std::nan("");
    if (!server->SendArmState(k * T, q, qdot)) {
      *end = "closed";
      return;
    }
    const BridgeServer::Command c = server->Poll(5.0);
    if (c.kind == BridgeServer::Command::Kind::kStop) {
      *end = "stop: " + c.text + " after " + std::to_string(c.torque_commands) + " commands";
      return;
    }
    if (c.kind != BridgeServer::Command::Kind::kTorque) {
      *end = "no command: " + c.text;
      return;
    }
  }
}

TEST(DeployCommand, BridgeDriverSendingNanIsADeviceFaultAndASafeStop) {
  TempDir tmp;
  const std::string socket = tmp.path + "/s", out = tmp.path + "/out";
  BridgeServerOptions so;
  so.lockstep = true;
  so.driver_name = "nan-driver";
  BridgeServer server(socket, so);
  std::string end;
  std::thread driver([&] { NanDriver(&server, 100, &end); });
  Child deploy({"deploy", "--device", "bridge:" + socket, "--lockstep", "--duration", "10", "--out", out},
               tmp.path + "/deploy.log");
  const bool done = deploy.Wait(120.0);
  driver.join();
  ASSERT_TRUE(done) << deploy.log();
  EXPECT_EQ(deploy.exit_code(), 3) << deploy.log();
  EXPECT_EQ(end.rfind("stop: device_fault", 0), 0u) << end;  // the driver was told to hold
  const nlohmann::json j = ReadJson(out + "/summary.json");
  ASSERT_TRUE(j.is_object()) << deploy.log();
  EXPECT_EQ(j["executor"]["stop_reason"], "device_fault") << j["executor"]["stop_detail"];
  const std::string detail = j["executor"]["stop_detail"];
  EXPECT_NE(detail.find("q3"), std::string::npos) << detail;
  EXPECT_NE(detail.find("nan"), std::string::npos) << detail;
  EXPECT_NE(detail.find("bridge:" + socket), std::string::npos) << detail;
  EXPECT_EQ(j["executor"]["ticks"], 100);  // ticks 0..99 ran the controller; tick 100 read the NaN and stopped
  const DeployTrace t = ReadDeployTrace(out + "/trace.csv");
  ASSERT_EQ(t.rows, 101u);  // on disk, up to the faulting tick
  const std::vector<double>& q3 = *t.get("q3");
  EXPECT_TRUE(std::isnan(q3[100]));
  EXPECT_EQ((*t.get("stopping"))[100], 1.0);
  for (int j7 = 1; j7 <= 7; ++j7)
    for (double v : *t.get("tau" + std::to_string(j7))) EXPECT_TRUE(std::isfinite(v));
}

// The emulator serves a client that connects and says nothing for at most half a second: a real client queued
// behind it gets its hello_ack, and hears what was wrong if the emulator cannot serve it.
TEST(EmulatorCommand, AStalledClientDoesNotBlockTheNext) {
  TempDir tmp;
  const std::string socket = tmp.path + "/s";
  Child emulator({"emulator", "--socket", socket, "--lockstep", "--max-s", "30"}, tmp.path + "/emulator.log");
  ASSERT_TRUE(WaitFor([&] { return fs::exists(socket); }, 60.0)) << emulator.log();
  const int staller = ConnectSilently(socket);
  ASSERT_GE(staller, 0);
  BridgeDeviceOptions bo;
  bo.socket_path = socket;
  bo.lockstep = true;
  bo.period_s = 0.002;
  auto device = std::make_unique<BridgeDevice>(bo);
  const auto t0 = Clock::now();
  EXPECT_NO_THROW(device->Configure()) << emulator.log();
  EXPECT_LT(Since(t0), 2.0);
  EXPECT_EQ(device->driver_name(), "palpate-emulator (lockstep)");
  // A third client while the session runs is told the emulator is busy.
  BridgeDevice third(bo);
  try {
    third.Configure();
    ADD_FAILURE() << "a second client must be refused while a session runs";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("busy"), std::string::npos) << e.what();
  }
  close(staller);
  device.reset();  // closes our connection: the session ends
  ASSERT_TRUE(emulator.Wait(30.0)) << emulator.log();
  EXPECT_EQ(emulator.exit_code(), 0) << emulator.log();
  EXPECT_NE(emulator.log().find("no hello from the client within 0.5 s"), std::string::npos) << emulator.log();
}

// A second emulator on a socket another one serves refuses to start (it would cut the first off from every new
// client); SIGTERM ends the first one with 143 and removes its socket file.
TEST(EmulatorCommand, ASecondEmulatorRefusesALiveSocketAndSigtermRemovesIt) {
  TempDir tmp;
  const std::string socket = tmp.path + "/s";
  Child first({"emulator", "--socket", socket, "--lockstep"}, tmp.path + "/first.log");
  ASSERT_TRUE(WaitFor([&] { return fs::exists(socket); }, 60.0)) << first.log();
  Child second({"emulator", "--socket", socket, "--lockstep"}, tmp.path + "/second.log");
  ASSERT_TRUE(second.Wait(60.0)) << "the second emulator took the socket over:\n" << second.log();
  EXPECT_EQ(second.exit_code(), 1) << second.log();
  EXPECT_NE(second.log().find("another driver is serving"), std::string::npos) << second.log();
  EXPECT_TRUE(fs::exists(socket));
  // The first still serves: a client gets its hello_ack (the second's probe was dropped as a client without
  // a hello).
  BridgeDeviceOptions bo;
  bo.socket_path = socket;
  bo.lockstep = true;
  {
    BridgeDevice device(bo);
    EXPECT_NO_THROW(device.Configure()) << first.log();
    first.Signal(SIGTERM);  // during the session: the client is told, the arm holds
    ASSERT_TRUE(first.Wait(30.0)) << first.log();
  }
  EXPECT_EQ(first.exit_code(), 143) << first.log();
  EXPECT_FALSE(fs::exists(socket)) << first.log();
  EXPECT_NE(first.log().find("SIGTERM"), std::string::npos) << first.log();
  // SIGINT while waiting for a client: 130, socket removed.
  Child third({"emulator", "--socket", socket, "--lockstep"}, tmp.path + "/third.log");
  ASSERT_TRUE(WaitFor([&] { return fs::exists(socket); }, 60.0)) << third.log();
  third.Signal(SIGINT);
  ASSERT_TRUE(third.Wait(30.0)) << third.log();
  EXPECT_EQ(third.exit_code(), 130) << third.log();
  EXPECT_FALSE(fs::exists(socket)) << third.log();
}

// A client whose record is malformed ends the session as a failure: exit 1 and a message saying what was wrong.
TEST(EmulatorCommand, AMalformedClientRecordEndsTheSessionWithAnError) {
  TempDir tmp;
  const std::string socket = tmp.path + "/s";
  Child emulator({"emulator", "--socket", socket, "--lockstep"}, tmp.path + "/emulator.log");
  ASSERT_TRUE(WaitFor([&] { return fs::exists(socket); }, 60.0)) << emulator.log();
  const int fd = ConnectSilently(socket);
  ASSERT_GE(fd, 0);
  bridge::HelloPayload hello{};
  hello.protocol_version = bridge::kBridgeVersion;
  hello.num_joints = 7;
  hello.client_period_s = 0.002;
  std::uint8_t buf[bridge::kMaxRecordBytes + 64];
  std::size_t n = bridge::Encode(bridge::RecordType::kHello, 1, hello, buf);
  ASSERT_EQ(send(fd, buf, n, 0), static_cast<ssize_t>(n));
  ASSERT_GT(recv(fd, buf, sizeof(buf), 0), 0);  // the hello_ack
  bridge::TorqueCommandPayload c{};
  c.num_joints = 7;
  n = bridge::Encode(bridge::RecordType::kTorqueCommand, 2, c, buf);
  buf[20] ^= 0x10;  // a flipped bit in the payload: a CRC mismatch
  ASSERT_EQ(send(fd, buf, n, 0), static_cast<ssize_t>(n));
  ASSERT_TRUE(emulator.Wait(30.0)) << emulator.log();
  close(fd);
  EXPECT_EQ(emulator.exit_code(), 1) << emulator.log();
  EXPECT_NE(emulator.log().find("client error: malformed record: CRC mismatch"), std::string::npos) << emulator.log();
}

// The commands other than deploy and emulator: SIGINT and SIGTERM end them with 130 and 143 and a message, after
// flushing what they had written (here the progress lines on a pipe, which stdio buffers).
TEST(ProgramSignals, InterruptedCommandsExitWith130Or143) {
  for (int sig : {SIGINT, SIGTERM}) {
    TempDir tmp;
    Child press({"press", "--material", "aluminum", "--out", tmp.path + "/p"}, tmp.path + "/press.log");
    ASSERT_TRUE(WaitFor([&] { return press.log().find("palpate press:") != std::string::npos; }, 120.0)) << press.log();
    press.Signal(sig);
    ASSERT_TRUE(press.Wait(30.0)) << press.log();
    EXPECT_EQ(press.exit_code(), 128 + sig) << press.log();
    EXPECT_NE(press.log().find(sig == SIGINT ? "SIGINT received" : "SIGTERM received"), std::string::npos)
        << press.log();
  }
}

}  // namespace
}  // namespace palpate
