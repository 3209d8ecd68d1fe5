// ExplorationTrace (diagrams/exploration_trace.h), on the pattern of Drake's adder_test: its twelve inputs and no
// outputs, a publish at the trace rate, and what one row records: the true force in the facet frame, the encoders'
// indentation from where the press began, the tilt error and the CSV row under CsvHeader(); an unwritable CSV path
// is refused naming it.
#include "diagrams/exploration_trace.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "systems/framework/compiled_model.h"
#include "systems/framework/context.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

struct Fixture {
  std::shared_ptr<DhRobotModel> model = std::make_shared<DhRobotModel>(DefaultWamConfig());
  ExplorationTrace trace;
  std::unique_ptr<Context> context;
  explicit Fixture(const std::string& csv) : trace(ExplorationTraceOptions{100.0, csv, 16}, model) {
    context = trace.CreateDefaultContext();
    BioTacFrame frame;
    for (int k = 0; k < BioTacFrame::kNumElectrodes; ++k) frame.electrodes[k] = static_cast<std::uint16_t>(3000 + k);
    frame.pdc = 2222;
    context->FixInputPort(trace.input("frame").index, frame);
    SetEncoders(Eigen::VectorXd(WamPressingPose()));
    context->FixInputPort(trace.input("force_P_est").index, Eigen::Vector3d(0.1, 0.2, 9.5));
    context->FixInputPort(trace.input("force_B_est").index, Eigen::Vector3d(1, 2, 3));
    SetPhase(1.0);
    context->FixInputPort(trace.input("stop_reason").index, Eigen::VectorXd::Zero(1));
    context->FixInputPort(trace.input("force_d").index, Eigen::Vector3d(0, 0, 10));
    context->FixInputPort(trace.input("servo_angles").index, Eigen::Vector2d(0.01, -0.02));
    Eigen::VectorXd wrench(6);
    wrench << 0, 0, 0, 0, 0, -4.0;  // the object's force on the BioTac, in B: -4 N along z_B
    context->FixInputPort(trace.input("contact_wrench_B").index, wrench);
    context->FixInputPort(trace.input("object_indentation").index, Eigen::Vector2d(1.5e-3, 1.0e-3));
  }
  void SetEncoders(const Eigen::VectorXd& q) {
    Eigen::VectorXd enc = Eigen::VectorXd::Zero(14);
    enc.head(7) = q;
    context->FixInputPort(trace.input("encoders").index, enc);
  }
  void SetPhase(double phase) {
    context->FixInputPort(trace.input("phase").index, Eigen::VectorXd::Constant(1, phase));
  }
  // The BioTac at pose X_WB, the surface normal under the contact n_W.
  void SetPose(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& n_W) {
    context->FixInputPort(trace.input("biotac_pose").index, X_WB);
    context->FixInputPort(trace.input("contact_normal_W").index, n_W);
  }
  void Publish(double t) {
    context->SetTime(t);
    const auto& events = context->model().periodic_events;
    context->RunPublishes(events.data(), static_cast<int>(events.size()));
  }
};

TEST(ExplorationTraceTest, PortsAndNoOutputs) {
  Fixture f("");
  EXPECT_EQ(f.trace.num_input_ports(), 12);
  EXPECT_EQ(f.trace.num_output_ports(), 0);
  EXPECT_EQ(f.trace.input("encoders").description().size, 14);
  EXPECT_EQ(f.trace.input("contact_wrench_B").description().size, 6);
  EXPECT_EQ(f.trace.input("servo_angles").description().size, 2);
  EXPECT_EQ(f.context->model().periodic_events.size(), 1u);
  EXPECT_EQ(f.trace.num_discrete_states(), 0);
  EXPECT_TRUE(f.trace.rows(*f.context).empty());
}

TEST(ExplorationTraceTest, ARowHoldsTheFacetForceIndentationAndTiltError) {
  Fixture f("");
  // The true facet normal z_P = R_WB z_P in B, against a surface whose normal is exactly opposite: no tilt error.
  const Eigen::Vector3d z_P_B(0.5, 0, -0.866);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  f.SetPose(X_WB, -z_P_B);
  f.Publish(0.0);
  f.SetPhase(2.0);  // the press begins: the facet's position and normal are kept
  f.Publish(0.01);
  Eigen::VectorXd q = WamPressingPose();
  q[3] += 0.01;  // the elbow moves the facet
  f.SetEncoders(q);
  // 90 degrees off the facet normal.
  f.SetPose(X_WB, Eigen::Vector3d(0, 1, 0));
  f.Publish(0.02);
  const std::vector<TraceRow>& rows = f.trace.rows(*f.context);
  ASSERT_EQ(rows.size(), 3u);
  // F_ref_B is the fingertip's force on the object: +4 N along z_B; in P, z_P . (0, 0, 4) = -3.464 N.
  EXPECT_EQ(rows[0].F_ref_B, Eigen::Vector3d(0, 0, 4));
  EXPECT_NEAR(rows[0].F_true_P.z(), -0.866 * 4, 1e-12);
  EXPECT_NEAR(rows[0].F_true_P.y(), 0.5 * 4, 1e-12);
  EXPECT_EQ(rows[0].frame.pdc, 2222);
  EXPECT_NEAR(rows[0].tilt_error_deg, 0.0, 0.01);
  EXPECT_NEAR(rows[2].tilt_error_deg, 90.0, 0.01);
  EXPECT_EQ(rows[0].indentation_encoder, 0.0);  // before the press
  EXPECT_EQ(rows[1].indentation_encoder, 0.0);  // where it began
  // The encoders' facet travel along the normal it had when the press began, by the controllers' own model.
  DhRobotModel model(DefaultWamConfig());
  const int facet = model.FrameIndex("facet");
  model.SetState(Eigen::VectorXd(WamPressingPose()), Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X0 = model.CalcFramePose(facet);
  model.SetState(q, Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X1 = model.CalcFramePose(facet);
  const double expected = (X1.translation() - X0.translation()).dot(X0.linear().col(2));
  EXPECT_GT(std::abs(expected), 1e-4);
  EXPECT_NEAR(rows[2].indentation_encoder, expected, 1e-12);
  EXPECT_EQ(rows[2].q[3], q[3]);
}

TEST(ExplorationTraceTest, TheCsvHasTheHeaderAndOneCellPerColumn) {
  const std::string path = ::testing::TempDir() + "/exploration_trace_test.csv";
  {
    Fixture f(path);
    f.SetPose(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0, 0, 1));
    f.Publish(0.0);
    f.Publish(0.01);
    f.trace.Flush(*f.context);
  }
  std::ifstream in(path);
  std::string header, row0, row1, extra;
  std::getline(in, header);
  std::getline(in, row0);
  std::getline(in, row1);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header, ExplorationTrace::CsvHeader());
  const std::vector<std::string> names = Split(header), cells = Split(row1);
  ASSERT_EQ(cells.size(), names.size());
  auto cell = [&](const std::string& name) {
    return cells[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())];
  };
  EXPECT_EQ(cell("t_s"), "0.0100");
  EXPECT_EQ(cell("E1"), "3000");
  EXPECT_EQ(cell("E19"), "3018");
  EXPECT_EQ(cell("PDC"), "2222");
  EXPECT_EQ(cell("Fz_ref"), "4.00000");
  EXPECT_EQ(cell("F_est_Pz"), "9.50000");
  EXPECT_EQ(cell("F_des_Pz"), "10.00000");
  EXPECT_EQ(cell("E8_minus_E9"), "-1");
  EXPECT_EQ(cell("object_indentation_max_mm"), "1.50000");
  EXPECT_EQ(names.front(), "t_s");
  EXPECT_EQ(names.back(), "q7");
}

TEST(ExplorationTraceTest, AnUnwritableCsvIsRefusedNamingIt) {
  const std::string path = ::testing::TempDir() + "/no_such_dir/trace.csv";
  Fixture f(path);
  f.SetPose(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0, 0, 1));
  try {
    f.Publish(0.0);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write the trace '" + path + "'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace palpate
