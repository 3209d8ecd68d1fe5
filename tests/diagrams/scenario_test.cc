// Scenario files: good ones load; every kind of bad input is refused naming file, line, field and what is allowed.
#include "diagrams/scenario.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "diagrams/exploration_diagram.h"
#include "systems/controllers/exploration_supervisor.h"

namespace palpate {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& text) {
  // One folder per test: ctest runs the tests of this program in parallel processes, which share TempDir().
  const std::string dir = std::string("bad_") + testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(testing::TempDir() + "/" + dir);
  try {
    LoadScenario(Write(dir + "/bad.yaml", text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, ThePaperScenarioLoads) {
  const Scenario s = LoadScenario(std::string(PALPATE_SOURCE_DIR) + "/diagrams/scenarios/paper.yaml");
  EXPECT_EQ(s.target_force_N, 10.0);
  EXPECT_EQ(s.object, "slab");
}

TEST(ScenarioTest, TheNoAlignWaitScenarioLoads) {
  const Scenario n = LoadScenario(std::string(PALPATE_SOURCE_DIR) + "/diagrams/scenarios/no_align_wait.yaml");
  EXPECT_EQ(n.align_imbalance, 0.0);
  EXPECT_EQ(n.tilt_deg[0], 6.0);
  EXPECT_NO_THROW(ValidateScenario(n));
}

TEST(ScenarioTest, FieldsAreRead) {
  const Scenario s = LoadScenario(Write("good.yaml",
                                        "material: polyurethane_50oo\ntilt_deg: [10, -5]\noffset_mm: [3, -2]\n"
                                        "target_force_N: 8\nintegrator: cvode-bdf\nrtol: 1.0e-7\nobject: sphere:30\n"));
  EXPECT_EQ(s.material, "polyurethane_50oo");
  EXPECT_EQ(s.tilt_deg[0], 10.0);
  EXPECT_EQ(s.tilt_deg[1], -5.0);
  EXPECT_EQ(s.offset_mm[1], -2.0);
  EXPECT_EQ(s.target_force_N, 8.0);
  EXPECT_EQ(s.integrator, "cvode-bdf");
  EXPECT_EQ(s.object, "sphere:30");
}

TEST(ScenarioTest, SimulationAndEstimatorFieldsAreReadAndChecked) {
  const Scenario s = LoadScenario(Write("fields.yaml", "dynamics_patches: 300\nestimator_frame: P\nforce_window_s: 1.5\n"));
  EXPECT_EQ(s.dynamics_patches, 300);
  EXPECT_EQ(s.estimator_frame, "P");
  EXPECT_EQ(s.force_window_s, 1.5);
  const Scenario d;
  EXPECT_EQ(d.dynamics_patches, 200);
  EXPECT_EQ(d.estimator_frame, "B");
  EXPECT_EQ(d.force_window_s, 0.5);
  EXPECT_NE(LoadError("estimator_frame: Q\n").find("estimator_frame"), std::string::npos);
  EXPECT_NE(LoadError("patches: 400\ndynamics_patches: 500\n").find("dynamics_patches"), std::string::npos);
  EXPECT_NE(LoadError("force_window_s: 0\n").find("force_window_s"), std::string::npos);
}

// The press's align wait is the scenario's to set (0 disables it), and reaches the supervisor of the controller
// subdiagram, the one that also runs on hardware.
TEST(ScenarioTest, AlignWaitFieldsAreReadCheckedAndReachTheSupervisor) {
  const Scenario s = LoadScenario(Write("align.yaml", "align_imbalance: 0\nalign_max_wait_s: 1.5\n"));
  EXPECT_EQ(s.align_imbalance, 0.0);
  EXPECT_EQ(s.align_max_wait_s, 1.5);
  std::shared_ptr<const RobotModel> model;
  const std::unique_ptr<Diagram> controller = BuildControllerForDeployment(s, &model);
  const auto& supervisor = dynamic_cast<const ExplorationSupervisor&>(controller->GetSubsystemByName("supervisor"));
  EXPECT_EQ(supervisor.config().align_imbalance, 0.0);
  EXPECT_EQ(supervisor.config().align_max_wait_s, 1.5);
  EXPECT_EQ(Scenario{}.align_imbalance, ExplorationSupervisorConfig{}.align_imbalance);
  const std::string e = LoadError("align_imbalance: 2.5\n");
  EXPECT_NE(e.find("align_imbalance"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 2]"), std::string::npos) << e;
  EXPECT_NE(LoadError("align_max_wait_s: -1\n").find("align_max_wait_s"), std::string::npos);
}

TEST(ScenarioTest, UnknownFieldNamesLineAndKnownFields) {
  const std::string e = LoadError("material: aluminum\ntilt: [1, 2]\n");
  EXPECT_NE(e.find("bad.yaml:2: unknown field 'tilt'"), std::string::npos) << e;
  EXPECT_NE(e.find("tilt_deg"), std::string::npos) << e;
}

TEST(ScenarioTest, WrongTypeNamesLineAndField) {
  const std::string e = LoadError("material: aluminum\n\ntarget_force_N: lots\n");
  EXPECT_NE(e.find("bad.yaml:3: field 'target_force_N': expected a number, got 'lots'"), std::string::npos) << e;
}

TEST(ScenarioTest, PairMustHaveTwoNumbers) {
  const std::string e = LoadError("tilt_deg: [1, 2, 3]\n");
  EXPECT_NE(e.find("field 'tilt_deg': expected a list of two numbers"), std::string::npos) << e;
}

TEST(ScenarioTest, UnknownMaterialListsTheKnownOnes) {
  const std::string e = LoadError("material: jelly\n");
  EXPECT_NE(e.find("field 'material'"), std::string::npos) << e;
  EXPECT_NE(e.find("jelly"), std::string::npos) << e;
  EXPECT_NE(e.find("polyurethane_30oo"), std::string::npos) << e;
}

TEST(ScenarioTest, UnknownIntegratorListsTheKnownOnes) {
  const std::string e = LoadError("integrator: leapfrog\n");
  EXPECT_NE(e.find("unknown integrator 'leapfrog' (known: cvode-bdf"), std::string::npos) << e;
}

TEST(ScenarioTest, TiltBeyondReachIsRefused) {
  const std::string e = LoadError("tilt_deg: [45, 0]\n");
  EXPECT_NE(e.find("field 'tilt_deg': [45, 0] is beyond what the arm can follow"), std::string::npos) << e;
}

TEST(ScenarioTest, MalformedYamlNamesTheLine) {
  const std::string e = LoadError("material: aluminum\ntilt_deg: [1, 2\n");
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(ScenarioTest, ObjectSyntaxIsChecked) {
  Scenario s;
  for (const char* good : {"slab", "sphere:30", "cylinder:50", "lump:4:10"}) {
    s.object = good;
    EXPECT_NO_THROW(ValidateScenario(s)) << good;
  }
  for (const char* bad : {"cube", "sphere:", "sphere:x", "sphere:2", "lump:4", "lump:4:30"}) {
    s.object = bad;
    EXPECT_THROW(ValidateScenario(s), std::invalid_argument) << bad;
  }
}

TEST(ScenarioTest, MissingFileIsReported) {
  try {
    LoadScenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace palpate
