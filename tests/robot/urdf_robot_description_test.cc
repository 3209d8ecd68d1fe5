// The robot read from robots/wam7_bh280_biotac.urdf (and its drive file) against the built-in WAM: the numbers, the
// controllers' model (mass matrix, gravity and bias torques, forward kinematics, Jacobians), the plant (Simbody and
// the fast recursion) and a whole press; a heavier link against Orocos KDL; and bad files refused naming the element.
#include "systems/robot/urdf_robot_description.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>

#include "diagrams/press.h"
#include "plant/wam_multibody.h"
#include "systems/robot/dh_robot_model.h"

namespace palpate {
namespace {

const std::string kUrdf = std::string(PALPATE_SOURCE_DIR) + "/robots/wam7_bh280_biotac.urdf";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder for one test's files.
std::filesystem::path TempFolder(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("urdf_robot_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// `text` with `from` replaced once, the first time it occurs after `anchor` (which must occur too).
std::string Edit(std::string text, const std::string& anchor, const std::string& from, const std::string& to) {
  const std::size_t a = text.find(anchor);
  if (a == std::string::npos) throw std::logic_error("anchor not in the URDF: " + anchor);
  const std::size_t p = text.find(from, a);
  if (p == std::string::npos) throw std::logic_error("text not after the anchor: " + from);
  return text.replace(p, from.size(), to);
}

// Writes `urdf` and `drives` as NAME.urdf and NAME.drives.yaml into a fresh folder; returns the URDF's path.
std::string WriteRobot(const std::string& name, const std::string& urdf, const std::string& drives) {
  const std::filesystem::path dir = TempFolder(name);
  const std::string path = (dir / (name + ".urdf")).string();
  std::ofstream(path) << urdf;
  std::ofstream(UrdfDriveFilePath(path)) << drives;
  return path;
}

double MaxAbs(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

// Zero, the pressing pose and random configurations inside the joint limits.
std::vector<Eigen::VectorXd> Configurations(const WamConfig& c) {
  std::vector<Eigen::VectorXd> qs = {Eigen::VectorXd::Zero(7), Eigen::VectorXd(WamPressingPose())};
  std::mt19937 rng(20);
  for (int k = 0; k < 6; ++k) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(c.q_min[j], c.q_max[j])(rng);
    qs.push_back(q);
  }
  return qs;
}

TEST(UrdfRobotDescriptionTest, DriveFileIsTheUrdfPathWithDrivesYaml) {
  EXPECT_EQ(UrdfDriveFilePath("a/b/wam.urdf"), "a/b/wam.drives.yaml");
  EXPECT_EQ(UrdfDriveFilePath("wam"), "wam.drives.yaml");
}

TEST(UrdfRobotDescriptionTest, TheRepositorysUrdfHoldsTheBuiltInNumbers) {
  const WamConfig u = LoadUrdfRobot(kUrdf);
  const WamConfig c = DefaultWamConfig();
  // The URDF writes each number with the fewest digits that give it to 1e-15 relative + 1e-16 absolute.
  const double tol = 1e-14;
  for (int i = 0; i < 7; ++i) {
    SCOPED_TRACE("joint " + std::to_string(i + 1));
    EXPECT_NEAR(u.dh[i].a, c.dh[i].a, tol);
    EXPECT_NEAR(u.dh[i].alpha, c.dh[i].alpha, tol);
    EXPECT_NEAR(u.dh[i].d, c.dh[i].d, tol);
    EXPECT_EQ(u.q_min[i], c.q_min[i]);
    EXPECT_EQ(u.q_max[i], c.q_max[i]);
    EXPECT_EQ(u.velocity_limit[i], c.velocity_limit[i]);
    EXPECT_EQ(u.continuous_torque[i], c.continuous_torque[i]);
    EXPECT_EQ(u.viscous_friction[i], c.viscous_friction[i]);
    EXPECT_EQ(u.coulomb_friction[i], c.coulomb_friction[i]);
    EXPECT_EQ(u.reflected_inertia[i], c.reflected_inertia[i]);
    EXPECT_NEAR(u.cable_stiffness[i], c.cable_stiffness[i], 1e-15 * c.cable_stiffness[i]);
    EXPECT_NEAR(u.cable_soft_stiffness[i], c.cable_soft_stiffness[i], 1e-15 * c.cable_soft_stiffness[i]);
    EXPECT_NEAR(u.cable_slack_torque[i], c.cable_slack_torque[i], 1e-15 * c.cable_slack_torque[i]);
    EXPECT_EQ(u.cable_seat_torque[i], c.cable_seat_torque[i]);
    EXPECT_EQ(u.kp[i], c.kp[i]);
    EXPECT_EQ(u.kd[i], c.kd[i]);
    EXPECT_EQ(u.links[i].mass, c.links[i].mass);
    EXPECT_LT(MaxAbs(u.links[i].p_com, c.links[i].p_com), tol);
    EXPECT_LT(MaxAbs(u.links[i].I_com, c.links[i].I_com), tol);
  }
  EXPECT_EQ(u.gravity, c.gravity);
  EXPECT_EQ(u.cable_damping_ratio, c.cable_damping_ratio);
  EXPECT_EQ(u.coulomb_velocity_scale, c.coulomb_velocity_scale);
  ASSERT_TRUE(u.include_hand);
  const std::vector<WeldedBody> ub = WamToolBodies(u), cb = WamToolBodies(c);
  ASSERT_EQ(ub.size(), cb.size());
  for (std::size_t k = 0; k < ub.size(); ++k) {
    SCOPED_TRACE(cb[k].name);
    EXPECT_EQ(ub[k].name, cb[k].name);
    EXPECT_LT(MaxAbs(ub[k].X_LB.matrix(), cb[k].X_LB.matrix()), tol);
    EXPECT_NEAR(ub[k].inertia.mass, cb[k].inertia.mass, 1e-15 * cb[k].inertia.mass + 1e-16);
    EXPECT_LT(MaxAbs(ub[k].inertia.p_com, cb[k].inertia.p_com), tol);
    EXPECT_LT(MaxAbs(ub[k].inertia.I_com, cb[k].inertia.I_com), tol);
  }
  for (const FixedFrame& f : WamToolFrames(c)) {
    SCOPED_TRACE(f.name);
    bool found = false;
    for (const FixedFrame& g : WamToolFrames(u)) {
      if (g.name != f.name) continue;
      found = true;
      EXPECT_LT(MaxAbs(g.X_LF.matrix(), f.X_LF.matrix()), tol);
    }
    EXPECT_TRUE(found);
  }
}

TEST(UrdfRobotDescriptionTest, ControllerModelEqualsTheBuiltInOneTo1e9) {
  const WamConfig c = DefaultWamConfig();
  DhRobotModel built_in(c, DhRobotModelOptions{true});
  DhRobotModel from_urdf(LoadUrdfRobot(kUrdf), DhRobotModelOptions{true});
  std::mt19937 rng(7);
  double e_M = 0, e_g = 0, e_h = 0, e_X = 0, e_J = 0;
  for (const Eigen::VectorXd& q : Configurations(c)) {
    Eigen::VectorXd v(7);
    for (int j = 0; j < 7; ++j) v[j] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    built_in.SetState(q, v);
    from_urdf.SetState(q, v);
    Eigen::MatrixXd M1(7, 7), M2(7, 7), J1(6, 7), J2(6, 7);
    Eigen::VectorXd g1(7), g2(7), h1(7), h2(7);
    built_in.CalcMassMatrix(M1);
    from_urdf.CalcMassMatrix(M2);
    built_in.CalcGravityTorques(g1);
    from_urdf.CalcGravityTorques(g2);
    built_in.CalcBiasTorques(h1);
    from_urdf.CalcBiasTorques(h2);
    e_M = std::max(e_M, MaxAbs(M1, M2));
    e_g = std::max(e_g, MaxAbs(g1, g2));
    e_h = std::max(e_h, MaxAbs(h1, h2));
    for (const char* name : {"hand", "finger_tip", "biotac", "facet"}) {
      const int f1 = built_in.FrameIndex(name), f2 = from_urdf.FrameIndex(name);
      e_X = std::max(e_X, MaxAbs(built_in.CalcFramePose(f1).matrix(), from_urdf.CalcFramePose(f2).matrix()));
      built_in.CalcFrameJacobian(f1, J1);
      from_urdf.CalcFrameJacobian(f2, J2);
      e_J = std::max(e_J, MaxAbs(J1, J2));
    }
    EXPECT_GT(g1.norm(), 1.0);  // a real load: the comparison is not of zeros
  }
  std::printf("URDF vs built-in DhRobotModel, 8 configurations: M %.1e g %.1e h %.1e X %.1e J %.1e\n", e_M, e_g, e_h,
              e_X, e_J);
  EXPECT_LT(e_M, 1e-9);
  EXPECT_LT(e_g, 1e-9);
  EXPECT_LT(e_h, 1e-9);
  EXPECT_LT(e_X, 1e-9);
  EXPECT_LT(e_J, 1e-9);
}

TEST(UrdfRobotDescriptionTest, PlantEqualsTheBuiltInOneWithSimbodyAndTheFastRecursion) {
  const WamConfig c = DefaultWamConfig();
  const WamConfig u = LoadUrdfRobot(kUrdf);
  for (WamDynamics dynamics : {WamDynamics::kSimbody, WamDynamics::kFast}) {
    SCOPED_TRACE(WamDynamicsName(dynamics));
    WamMultibodyOptions options;
    options.dynamics = dynamics;
    WamMultibody a(c, options), b(u, options);
    std::mt19937 rng(3);
    double e_xdot = 0, e_pose = 0, scale = 0;
    for (const Eigen::VectorXd& q : Configurations(c)) {
      double x[WamMultibody::kNumStates];
      Eigen::VectorXd tau(7);
      a.MakeRestState(q, x, tau);
      for (int k = 7; k < WamMultibody::kNumStates; ++k) x[k] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
      WamMultibody::Vector6d F;
      F << 0.01, -0.02, 0.005, 1.0, -2.0, 8.0;
      double xa[WamMultibody::kNumStates], xb[WamMultibody::kNumStates];
      a.CalcDerivatives(x, tau, F, xa);
      b.CalcDerivatives(x, tau, F, xb);
      for (int k = 0; k < WamMultibody::kNumStates; ++k) {
        e_xdot = std::max(e_xdot, std::abs(xa[k] - xb[k]));
        scale = std::max(scale, std::abs(xa[k]));
      }
      e_pose = std::max(e_pose, MaxAbs(a.CalcBioTacPose(x).matrix(), b.CalcBioTacPose(x).matrix()));
    }
    std::printf("URDF vs built-in plant (%s): max |xdot| diff %.1e of max |xdot| %.1e, BioTac pose %.1e\n",
                WamDynamicsName(dynamics), e_xdot, scale, e_pose);
    EXPECT_LT(e_xdot, 1e-9 * std::max(1.0, scale));
    EXPECT_LT(e_pose, 1e-9);
  }
}

// One more kilogram on link 4, at its centre of mass: the gravity torques change by what that point mass alone
// weighs on the chain, computed by Orocos KDL from the DH rows.
TEST(UrdfRobotDescriptionTest, HeavierLinkChangesGravityTorquesByThePointMassKdlComputes) {
  const std::string urdf = ReadText(kUrdf), drives = ReadText(UrdfDriveFilePath(kUrdf));
  const std::string heavier =
      Edit(urdf, "<link name=\"wam_link4\">", "<mass value=\"2.17266212\"/>", "<mass value=\"3.17266212\"/>");
  const WamConfig base = LoadUrdfRobot(kUrdf);
  const WamConfig changed = LoadUrdfRobot(WriteRobot("heavier", heavier, drives));
  EXPECT_NEAR(changed.links[3].mass - base.links[3].mass, 1.0, 1e-12);
  DhRobotModel a(base), b(changed);

  KDL::Chain chain;
  for (int j = 0; j < 4; ++j) {
    const KDL::RigidBodyInertia point =
        j == 3 ? KDL::RigidBodyInertia(
                     1.0, KDL::Vector(base.links[3].p_com.x(), base.links[3].p_com.y(), base.links[3].p_com.z()))
               : KDL::RigidBodyInertia();
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame::DH(base.dh[j].a, base.dh[j].alpha, base.dh[j].d, 0), point));
  }
  KDL::ChainDynParam kdl(chain, KDL::Vector(0, 0, -base.gravity));
  double worst = 0, largest = 0;
  for (const Eigen::VectorXd& q : Configurations(base)) {
    a.SetState(q, Eigen::VectorXd::Zero(7));
    b.SetState(q, Eigen::VectorXd::Zero(7));
    Eigen::VectorXd ga(7), gb(7);
    a.CalcGravityTorques(ga);
    b.CalcGravityTorques(gb);
    KDL::JntArray q4(4), g4(4);
    for (int j = 0; j < 4; ++j) q4(j) = q[j];
    ASSERT_EQ(kdl.JntToGravity(q4, g4), 0);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(7);
    for (int j = 0; j < 4; ++j) expected[j] = g4(j);
    worst = std::max(worst, MaxAbs(gb - ga, expected));
    largest = std::max(largest, expected.cwiseAbs().maxCoeff());
  }
  std::printf("1 kg more on link 4: largest gravity torque change %.3f N m, |change - KDL| %.1e\n", largest, worst);
  EXPECT_GT(largest, 1.0);  // the kilogram is felt
  EXPECT_LT(worst, 1e-9);
}

// A whole press with the robot from the URDF: the same summary as with the built-in WAM.
TEST(UrdfRobotDescriptionTest, PressWithTheRepositorysUrdfGivesTheSameSummary) {
  Scenario s;
  s.material = "polyurethane_30oo";
  s.tilt_deg = {6.0, -4.0};
  s.offset_mm = {3.0, -2.0};
  s.surface_gap_mm = 2.0;
  s.target_force_N = 4.0;
  s.hold_s = 0.6;
  s.patches = 400;
  const std::filesystem::path dir = TempFolder("press");
  const PressSummary built_in = RunPress(s, (dir / "built_in").string()).summary;
  s.robot = kUrdf;
  const PressSummary from_urdf = RunPress(s, (dir / "urdf").string()).summary;
  const std::vector<std::pair<const char*, std::pair<double, double>>> numbers = {
      {"hold normal force (true)", {built_in.hold.normal_force_true_N, from_urdf.hold.normal_force_true_N}},
      {"hold normal force (estimated)", {built_in.hold.normal_force_est_N, from_urdf.hold.normal_force_est_N}},
      {"hold lateral force", {built_in.hold.lateral_force_true_N, from_urdf.hold.lateral_force_true_N}},
      {"facet tilt error", {built_in.hold.facet_tilt_error_deg, from_urdf.hold.facet_tilt_error_deg}},
      {"contact time", {built_in.contact_time_s, from_urdf.contact_time_s}},
      {"time to target", {built_in.time_to_target_s, from_urdf.time_to_target_s}},
      {"indentation (encoders)", {built_in.indentation_encoder_mm, from_urdf.indentation_encoder_mm}},
      {"indentation (true)", {built_in.object_indentation_true_mm, from_urdf.object_indentation_true_mm}},
      {"PDC rise", {built_in.pdc_rise_counts, from_urdf.pdc_rise_counts}},
      {"E17 drop", {built_in.e17_drop_counts, from_urdf.e17_drop_counts}},
      {"E7-E10 drop", {built_in.e7_10_drop_counts, from_urdf.e7_10_drop_counts}},
      {"compliance index", {built_in.compliance_index, from_urdf.compliance_index}}};
  EXPECT_TRUE(built_in.reached_target);
  EXPECT_EQ(built_in.reached_target, from_urdf.reached_target);
  EXPECT_EQ(built_in.final_phase, from_urdf.final_phase);
  EXPECT_EQ(built_in.stop_reason, from_urdf.stop_reason);
  for (const auto& [name, v] : numbers) {
    std::printf("press %-32s built-in %.12g  URDF %.12g  diff %.1e\n", name, v.first, v.second,
                std::abs(v.first - v.second));
    EXPECT_NEAR(v.first, v.second, 1e-8 * std::max(1.0, std::abs(v.first))) << name;
  }
}

// --- bad files ---

// The message of LoadUrdfRobot on `path`, or "" if it loads.
std::string LoadError(const std::string& path) {
  try {
    LoadUrdfRobot(path);
  } catch (const std::invalid_argument& e) { return e.what(); }
  return "";
}

struct BadUrdf {
  const char* name;
  const char* anchor;
  const char* from;
  const char* to;
  std::vector<std::string> says;
};

TEST(UrdfRobotDescriptionTest, BadUrdfsAreRefusedNamingTheElementAndAttribute) {
  const std::string urdf = ReadText(kUrdf), drives = ReadText(UrdfDriveFilePath(kUrdf));
  const std::vector<BadUrdf> cases = {
      {"axis",
       "<joint name=\"wam_j3\"",
       "<axis xyz=\"0 0 1\"/>",
       "<axis xyz=\"0 1 0\"/>",
       {"axis.urdf: <joint name=\"wam_j3\">: <axis xyz=\"0 1 0\">: must be \"0 0 1\""}},
      {"origin",
       "<joint name=\"wam_j4\"",
       "xyz=\"0.045 0 0.55\"",
       "xyz=\"0.045 0.01 0.55\"",
       {"origin.urdf: <joint name=\"wam_j4\">: <origin xyz=\"0.045 0.01 0.55\"", "standard-DH"}},
      {"mass",
       "<link name=\"wam_link2\"",
       "<mass value=\"3.8749\"/>",
       "<mass value=\"-3.8749\"/>",
       {"mass.urdf: <link name=\"wam_link2\">: <inertial>: <mass value=\"-3.8749\">: must be > 0"}},
      {"inertia",
       "<link name=\"wam_link5\"",
       "ixx=\"0.00037112\"",
       "ixx=\"-0.00037112\"",
       {"<link name=\"wam_link5\">: <inertial>: <inertia ixx=\"-0.00037112\"", "not positive definite"}},
      {"moments",
       "<link name=\"wam_link6\"",
       "izz=\"0.00045133\"",
       "izz=\"0.01\"",
       {"<link name=\"wam_link6\">: <inertial>", "no rigid body has these principal moments"}},
      {"prismatic",
       "<joint name=\"wam_j2\"",
       "type=\"revolute\"",
       "type=\"prismatic\"",
       {"<joint name=\"wam_j2\">: joint 2 of the arm's chain is not revolute"}},
      {"limits",
       "<joint name=\"wam_j1\"",
       "lower=\"-2.6\"",
       "lower=\"3\"",
       {"<joint name=\"wam_j1\">: <limit lower=\"3\" upper=\"2.6\">: lower must be below upper"}},
      {"effort",
       "<joint name=\"wam_j7\"",
       "effort=\"1.36\"",
       "effort=\"0\"",
       {"<joint name=\"wam_j7\">: <limit effort=\"0\">: must be > 0"}},
      {"friction",
       "<joint name=\"wam_j5\"",
       "friction=\"0.03627\"",
       "friction=\"-1\"",
       {"<joint name=\"wam_j5\">: <dynamics friction=\"-1\">: must be >= 0"}},
      {"moving_tool",
       "<joint name=\"biotac_mount\"",
       "type=\"fixed\"",
       "type=\"continuous\"",
       {"<joint name=\"biotac_mount\">: below the tool plate every joint must be fixed"}},
      {"no_facet",
       "<joint name=\"facet_frame\"",
       "<child link=\"facet\"/>",
       "<child link=\"pad\"/>",
       {"<link name=\"wam_tool_plate\">: the tool below it needs a link \"biotac\""}},
      {"not_a_number",
       "<link name=\"wam_link3\"",
       "<mass value=\"1.8023\"/>",
       "<mass value=\"1.8x\"/>",
       {"not_a_number.urdf:67: <link name=\"wam_link3\">: <inertial>: <mass value=\"1.8x\">", "not a number"}},
      {"inf",
       "<joint name=\"wam_j6\"",
       "xyz=\"0 0 0.3\"",
       "xyz=\"0 0 inf\"",
       {"inf.urdf:104: <joint name=\"wam_j6\">: <origin xyz=\"0 0 inf\">"}},
      {"two_numbers",
       "<joint name=\"wam_j6\"",
       "<axis xyz=\"0 0 1\"/>",
       "<axis xyz=\"0 1\"/>",
       {"<joint name=\"wam_j6\">: <axis xyz=\"0 1\">: 2 numbers where 3 are needed"}},
      {"no_limit",
       "<joint name=\"wam_j6\"",
       "<limit",
       "<limits",
       {"no_limit.urdf: not a URDF that urdfdom can read", "wam_j6"}},
      {"not_xml", "<robot", "<robot", "<robot <", {"not_xml.urdf:", "not XML"}},
      // The joints must form a tree (urdfdom would build the loop and never free it).
      {"loop",
       "<joint name=\"wam_j4\"",
       "<parent link=\"wam_link3\"/>",
       "<parent link=\"wam_link6\"/>",
       {"loop.urdf:",
        "<joint name=\"wam_j4\">: <parent link=\"wam_link6\"> closes a loop of joints back to link "
        "\"wam_link4\""}},
      {"two_parents",
       "<joint name=\"finger_tip_frame\"",
       "<child link=\"finger_tip\"/>",
       "<child link=\"biotac\"/>",
       {"two_parents.urdf:", "<child link=\"biotac\">: the link is already the child of <joint name=\"",
        "a link has one parent joint"}},
      {"own_parent",
       "<joint name=\"wam_j2\"",
       "<child link=\"wam_link2\"/>",
       "<child link=\"wam_link1\"/>",
       {"own_parent.urdf:", "<joint name=\"wam_j2\">: <parent link=\"wam_link1\"> is its own child"}},
  };
  for (const BadUrdf& c : cases) {
    SCOPED_TRACE(c.name);
    std::string text = urdf;
    if (std::string(c.name) == "no_facet") text = Edit(text, "<link name=\"facet\"/>", "facet", "pad");
    const std::string message = LoadError(WriteRobot(c.name, Edit(text, c.anchor, c.from, c.to), drives));
    std::printf("%s: %s\n", c.name, message.c_str());
    for (const std::string& s : c.says) EXPECT_NE(message.find(s), std::string::npos) << message;
  }
}

TEST(UrdfRobotDescriptionTest, BadDriveFilesAreRefusedNamingTheLineAndKey) {
  const std::string urdf = ReadText(kUrdf), drives = ReadText(UrdfDriveFilePath(kUrdf));
  const std::string path = WriteRobot("no_drives", urdf, "");
  std::filesystem::remove(UrdfDriveFilePath(path));
  EXPECT_NE(LoadError(path).find("no_drives.drives.yaml: cannot be read"), std::string::npos) << LoadError(path);

  struct Case {
    const char* name;
    std::string drives;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases = {
      {"stiffness",
       Edit(drives, "wam_j4:", "cable_stiffness_N_m_per_rad: 476.2757176", "cable_stiffness_N_m_per_rad: -4"),
       {"stiffness.drives.yaml:26: joints/wam_j4/cable_stiffness_N_m_per_rad", "> 0"}},
      {"soft_above_stiff",
       Edit(drives, "wam_j4:", "cable_soft_stiffness_N_m_per_rad: 476.2757176",
            "cable_soft_stiffness_N_m_per_rad: 2000"),
       {"soft_above_stiff.drives.yaml:26: joints/wam_j4/cable_soft_stiffness_N_m_per_rad: 2000 must not exceed "
        "cable_stiffness_N_m_per_rad (476.2757176"}},
      {"slack_negative",
       Edit(drives, "wam_j6:", "cable_slack_torque_N_m: 0,", "cable_slack_torque_N_m: -0.1,"),
       {"slack_negative.drives.yaml:28: joints/wam_j6/cable_slack_torque_N_m", ">= 0"}},
      {"seat_missing",
       Edit(drives, "wam_j2:", " cable_seat_torque_N_m: 0,", ""),
       {"seat_missing.drives.yaml:24: joints/wam_j2: key 'cable_seat_torque_N_m' is missing"}},
      {"unknown_key",
       Edit(drives, "\ncable_damping_ratio", "cable_damping_ratio", "cable_damping"),
       {"unknown_key.drives.yaml:21: cable_damping: unknown key"}},
      {"missing_joint",
       Edit(drives, "  wam_j7:", "  wam_j7:", "  wam_j8:"),
       {"missing_joint.drives.yaml:29: joints/wam_j8: unknown key (allowed: wam_j1"}},
      {"nan", Edit(drives, "\ngravity_m_per_s2", "9.805", ".nan"), {"nan.drives.yaml:19: gravity_m_per_s2"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string message = LoadError(WriteRobot(c.name, urdf, c.drives));
    std::printf("%s: %s\n", c.name, message.c_str());
    for (const std::string& s : c.says) EXPECT_NE(message.find(s), std::string::npos) << message;
  }
}

TEST(UrdfRobotDescriptionTest, ABareArmHasNoToolFrames) {
  const std::string urdf = ReadText(kUrdf);
  // Everything after the tool plate's link removed: the arm alone.
  const std::size_t cut = urdf.find("  <!--", urdf.find("<link name=\"wam_tool_plate\"/>"));
  ASSERT_NE(cut, std::string::npos);
  const std::string bare = urdf.substr(0, cut) + "</robot>\n";
  const WamConfig u = LoadUrdfRobot(WriteRobot("bare", bare, ReadText(UrdfDriveFilePath(kUrdf))));
  EXPECT_FALSE(u.include_hand);
  EXPECT_TRUE(WamToolBodies(u).empty());
  WamConfig c = DefaultWamConfig();
  c.include_hand = false;
  DhRobotModel a(c), b(u);
  const Eigen::VectorXd q = WamPressingPose();
  a.SetState(q, Eigen::VectorXd::Zero(7));
  b.SetState(q, Eigen::VectorXd::Zero(7));
  Eigen::VectorXd ga(7), gb(7);
  a.CalcGravityTorques(ga);
  b.CalcGravityTorques(gb);
  EXPECT_LT(MaxAbs(ga, gb), 1e-9);
}

}  // namespace
}  // namespace palpate
