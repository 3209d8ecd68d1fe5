// BridgeServer (hardware/bridge_server.h), the driver side of the bridge: a private socket file and the
// handshake, torque commands clamped to the limits and non-finite ones refused, a stop record and a closed client
// seen by Poll, and arm states and frames sent that the client decodes.
#include "hardware/bridge_server.h"

#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "hardware/bridge_device.h"
#include "tests/hardware/hardware_test_support.h"

namespace palpate {
namespace {

using Pair = test::SocketPair;

// The driver side refuses a torque command that is not finite (an error, never applied) and clamps finite ones
// to its torque limits, as the arm's own safety would.
TEST(BridgeServer, RefusesNonFiniteTorqueAndClampsToTheLimits) {
  Pair p;
  BridgeServerOptions so;
  so.torque_limit = Eigen::VectorXd::Constant(7, 5.0);
  auto server = BridgeServer::FromConnectedSocket(p.server, so);
  std::uint32_t seq = 0;
  auto send_tau = [&](const std::array<double, 7>& tau) {
    bridge::TorqueCommandPayload c{};
    c.num_joints = 7;
    for (int i = 0; i < 7; ++i) c.tau[i] = tau[static_cast<std::size_t>(i)];
    std::uint8_t buf[bridge::kMaxRecordBytes];
    const std::size_t n = bridge::Encode(bridge::RecordType::kTorqueCommand, ++seq, c, buf);
    ASSERT_EQ(send(p.client, buf, n, 0), static_cast<ssize_t>(n));
  };
  send_tau({1, -2, 30, -1e6, 0, 4.5, -5});
  BridgeServer::Command c = server->Poll(1.0);
  ASSERT_EQ(c.kind, BridgeServer::Command::Kind::kTorque) << c.text;
  EXPECT_EQ(c.tau, (Eigen::VectorXd(7) << 1, -2, 5, -5, 0, 4.5, -5).finished());
  EXPECT_EQ(c.clamped, 1);
  send_tau({1, 1, 1, std::nan(""), 1, 1, 1});
  c = server->Poll(1.0);
  EXPECT_EQ(c.kind, BridgeServer::Command::Kind::kError);
  EXPECT_NE(c.text.find("tau4"), std::string::npos) << c.text;
  EXPECT_NE(c.text.find("not finite"), std::string::npos) << c.text;
  EXPECT_EQ(c.tau[3], -5.0);  // the last finite command stays; the NaN was never taken
  close(p.client);
}

TEST(BridgeServer, AStopRecordAndAClosedClientArePolled) {
  Pair p;
  auto server = BridgeServer::FromConnectedSocket(p.server);
  EXPECT_EQ(server->Poll(0.0).kind, BridgeServer::Command::Kind::kNone);  // nothing sent yet
  bridge::StopPayload stop{};
  std::strncpy(stop.reason, "force_limit", sizeof stop.reason - 1);
  std::uint8_t buf[bridge::kMaxRecordBytes];
  const std::size_t n = bridge::Encode(bridge::RecordType::kStop, 1, stop, buf);
  ASSERT_EQ(send(p.client, buf, n, 0), static_cast<ssize_t>(n));
  const BridgeServer::Command c = server->Poll(1.0);
  EXPECT_EQ(c.kind, BridgeServer::Command::Kind::kStop);
  EXPECT_EQ(c.text, "force_limit");
  close(p.client);
  EXPECT_EQ(server->Poll(1.0).kind, BridgeServer::Command::Kind::kClosed);
}

TEST(BridgeServer, SendsArmStatesTheClientDecodes) {
  Pair p;
  auto server = BridgeServer::FromConnectedSocket(p.server);
  Eigen::VectorXd q(7), qdot(7);
  q << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7;
  qdot.setConstant(-1.5);
  ASSERT_TRUE(server->SendArmState(2.5, q, qdot));
  std::uint8_t buf[bridge::kMaxRecordBytes];
  const ssize_t got = recv(p.client, buf, sizeof buf, 0);
  ASSERT_GT(got, 0);
  bridge::RecordHeader h{};
  ASSERT_EQ(bridge::DecodeRecord(buf, static_cast<std::size_t>(got), &h), bridge::DecodeError::kOk);
  EXPECT_EQ(h.type, static_cast<std::uint16_t>(bridge::RecordType::kArmState));
  EXPECT_EQ(h.sequence, 1u);
  EXPECT_EQ(h.payload_bytes, sizeof(bridge::ArmStatePayload));
  const auto a = bridge::PayloadOf<bridge::ArmStatePayload>(buf);
  EXPECT_EQ(a.t, 2.5);
  EXPECT_EQ(a.num_joints, 7u);
  EXPECT_EQ(a.q[0], 0.1);
  EXPECT_EQ(a.q[6], 0.7);
  EXPECT_EQ(a.qdot[3], -1.5);
  EXPECT_EQ(a.fault, 0u);
  close(p.client);
  EXPECT_FALSE(server->SendArmState(2.502, q, qdot));  // the client is gone
}

TEST(BridgeServer, SocketFileIsPrivateAndHandshakes) {
  // Under /tmp, not the build tree's test folder: a socket's path must fit sun_path's 108 bytes.
  const std::string path = "/tmp/palpate_bridge_test_" + std::to_string(::getpid()) + ".sock";
  BridgeServer server(path, BridgeServerOptions{7, 0.01, 0.002, "test-driver"});
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  BridgeDeviceOptions opts;
  opts.socket_path = path;
  BridgeDevice device(opts);
  std::thread client([&] { device.Configure(); });
  server.Accept(2.0);
  client.join();
  EXPECT_EQ(device.driver_name(), "test-driver");
  EXPECT_EQ(device.state(), DeviceState::kConfigured);
  EXPECT_DOUBLE_EQ(device.frame_period(), 0.01);
  // A regular file in the way is not replaced.
  const std::string file = ::testing::TempDir() + "/palpate_not_a_socket";
  std::ofstream(file) << "x";
  EXPECT_THROW(BridgeServer(file, {}), std::runtime_error);
}

}  // namespace
}  // namespace palpate
