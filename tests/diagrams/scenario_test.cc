// Scenario files: good ones load; every kind of bad input is refused naming file, line, field and what is allowed.
#include "diagrams/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "diagrams/exploration_diagram.h"
#include "systems/common/text_parse.h"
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
  } catch (const std::invalid_argument& e) { return e.what(); }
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
  const Scenario s =
      LoadScenario(Write("fields.yaml", "dynamics_patches: 300\nestimator_frame: P\nforce_window_s: 1.5\n"));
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
  EXPECT_NE(e.find("bad.yaml:3: field 'target_force_N': 'lots' is not a number (in (0, 20])"), std::string::npos) << e;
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
  EXPECT_NE(e.find("field 'integrator': 'leapfrog' is not one of: cvode-bdf"), std::string::npos) << e;
}

TEST(ScenarioTest, TiltBeyondReachIsRefused) {
  const std::string e = LoadError("tilt_deg: [45, 0]\n");
  EXPECT_NE(e.find("bad.yaml:1: field 'tilt_deg' (value 1 of 2): '45' is out of range (allowed: in [-30, 30])"),
            std::string::npos)
      << e;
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
  for (const char* bad : {"cube", "sphere:", "sphere:x", "sphere:2", "lump:4", "lump:4:30", "sphere:20abc",
                          "sphere:20:30", "sphere:20/../../victim", "cylinder: 20", "lump:4:10:2", "sphere:nan"}) {
    s.object = bad;
    EXPECT_THROW(ValidateScenario(s), std::invalid_argument) << bad;
  }
}

// Tolerances, rates, gains and the deadband: YAML's infinities, NaN and absurd magnitudes are refused by each
// field's range, with the file, line and field.
TEST(ScenarioTest, NonFiniteAndHugeValuesAreRefused) {
  const char* cases[][2] = {{"rtol", ".inf"},
                            {"atol", "nan"},
                            {"rtol", "1e300"},
                            {"force_rate_N_per_s", "1e300"},
                            {"force_rate_N_per_s", ".nan"},
                            {"servo_deadband_counts", ".inf"},
                            {"servo_deadband_counts", "1e300"},
                            {"force_ki", ".inf"},
                            {"force_ki", "-.inf"},
                            {"force_window_s", "nan"},
                            {"servo_step_deg", ".NaN"},
                            {"control_rate_hz", "1e300"},
                            {"trace_rate_hz", ".Inf"},
                            {"align_imbalance", "nan"},
                            {"target_force_N", "1e300"},
                            {"max_step", "1e300"}};
  for (const auto& c : cases) {
    const std::string e = LoadError(fmt::format("material: aluminum\n{}: {}\n", c[0], c[1]));
    EXPECT_NE(e.find(fmt::format("bad.yaml:2: field '{}': '{}' is ", c[0], c[1])), std::string::npos) << e;
    EXPECT_TRUE(e.find("(allowed: in ") != std::string::npos || e.find("(in ") != std::string::npos) << e;
  }
  // And from code: ValidateScenario refuses what LoadScenario would.
  Scenario s;
  s.force_ki = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ValidateScenario(s), std::invalid_argument);
  s = Scenario{};
  s.servo_deadband_counts = std::nan("");
  EXPECT_THROW(ValidateScenario(s), std::invalid_argument);
}

TEST(ScenarioTest, OutOfRangeNamesTheLimit) {
  const std::string e = LoadError("hold_s: 1e6\n");
  EXPECT_NE(e.find("bad.yaml:1: field 'hold_s': '1e6' is out of range (allowed: in [0, 600])"), std::string::npos) << e;
  EXPECT_NE(LoadError("force_ki: 1e4\n").find("in [0, 1000]"), std::string::npos);
  EXPECT_NE(LoadError("seed: -5\n").find("field 'seed': '-5' is not a whole number"), std::string::npos);
  EXPECT_NE(LoadError("seed: 99999999999999999999\n").find("is too large"), std::string::npos);
  EXPECT_NE(LoadError("patches: 800.5\n").find("field 'patches'"), std::string::npos);
  EXPECT_NE(LoadError("estimator_pdc_fusion: maybe\n").find("true, false"), std::string::npos);
  EXPECT_NE(LoadError("pac_knot_rate_hz: 250\n").find("multiple of 100 Hz"), std::string::npos);
}

// The automatic run limit allows the hold asked for (it was once cut at 40 s without a word): reach + approach +
// ramp + align budget + 2 s + hold, from the scenario's own fields.
TEST(ScenarioTest, TheRunLimitAllowsALongHold) {
  Scenario s;
  s.hold_s = 60.0;
  const ExplorationDiagram e = BuildExplorationDiagram(s);
  const double approach = (s.surface_gap_mm + 10.0) / s.approach_speed_mm_per_s;
  EXPECT_NEAR(e.duration_s, 1.5 + approach + 10.0 / 4.0 + 3.0 + 2.0 + 60.0, 1e-9);
  EXPECT_GT(e.duration_s, 40.0);
}

TEST(ScenarioTest, ARepeatedKeyIsRefused) {
  const std::string e = LoadError("material: aluminum\nhold_s: 2\nrtol: 1e-6\nhold_s: 3\n");
  EXPECT_NE(e.find("bad.yaml:4: field 'hold_s' is given twice (first on line 2)"), std::string::npos) << e;
}

TEST(ScenarioTest, ASecondDocumentIsRefused) {
  const std::string e = LoadError("material: aluminum\n---\nmaterial: neoprene_50a\n");
  EXPECT_NE(e.find("bad.yaml:3: a second YAML document"), std::string::npos) << e;
  // One document with its start marker is fine.
  EXPECT_EQ(LoadError("---\nmaterial: aluminum\n"), "");
}

// A list or map where one value belongs is an error with file, line and field, not yaml-cpp's bare "bad conversion".
TEST(ScenarioTest, AListOrMapWhereAValueBelongsNamesFileLineAndField) {
  std::string e = LoadError("material: aluminum\nhold_s: [1, 2]\n");
  EXPECT_NE(e.find("bad.yaml:2: field 'hold_s': expected one value, got a list"), std::string::npos) << e;
  e = LoadError("material: {name: aluminum}\n");
  EXPECT_NE(e.find("bad.yaml:1: field 'material': expected one value, got a map"), std::string::npos) << e;
  e = LoadError("tilt_deg: [1, [2, 3]]\n");
  EXPECT_NE(e.find("bad.yaml:1: field 'tilt_deg' (value 2 of 2): expected a number, got a list or map"),
            std::string::npos)
      << e;
  e = LoadError("tilt_deg: 5\n");
  EXPECT_NE(e.find("field 'tilt_deg': expected a list of two numbers"), std::string::npos) << e;
  e = LoadError("hold_s:\n");
  EXPECT_NE(e.find("bad.yaml:1: field 'hold_s': no value given"), std::string::npos) << e;
  e = LoadError("? [a, b]\n: 1\n");
  EXPECT_NE(e.find("a field's name must be a plain word"), std::string::npos) << e;
  e = LoadError("- material: aluminum\n");
  EXPECT_NE(e.find("a scenario is a map of fields"), std::string::npos) << e;
}

// Every row of the table is read, written and checked through the same member: a file that gives each field its
// default loads to the default scenario, and a file that gives each field another value loads to exactly those.
TEST(ScenarioTest, EveryFieldOfTheTableIsReadIntoItsMember) {
  std::string defaults_yaml;
  for (const ScenarioFieldInfo& f : ScenarioFields()) defaults_yaml += f.name + ": " + f.default_text + "\n";
  EXPECT_EQ(ScenarioToJson(LoadScenario(Write("defaults.yaml", defaults_yaml))), ScenarioToJson(Scenario{}));

  Scenario other;
  other.material = "neoprene_50a";
  other.modulus_MPa = 1.5;
  other.object = "lump:3:10";
  other.thickness_mm = 30;
  other.tilt_deg = {5, -3};
  other.offset_mm = {1, 2};
  other.surface_gap_mm = 7;
  other.target_force_N = 8;
  other.force_rate_N_per_s = 3;
  other.hold_s = 1;
  other.duration_s = 12;
  other.reach_duration_s = 1.25;
  other.approach_speed_mm_per_s = 12;
  other.seed = 12345678901234ULL;
  other.patches = 600;
  other.estimator_frame = "P";
  other.estimator_pdc_fusion = false;
  other.dynamics_patches = 100;
  other.plant = "simbody";
  other.robot = std::string(PALPATE_SOURCE_DIR) + "/robots/wam7_bh280_biotac.urdf";
  other.integrator = "cvode-bdf";
  other.rtol = 1e-6;
  other.atol = 1e-8;
  other.max_step = 0.01;
  other.trace_rate_hz = 50;
  other.pac_knot_rate_hz = 1000;
  other.control_rate_hz = 1000;
  other.servo_step_deg = 0.02;
  other.servo_deadband_counts = 5;
  other.servo_adapt_step = false;
  other.align_imbalance = 0.3;
  other.align_max_wait_s = 2;
  other.force_ki = 15;
  other.force_window_s = 0.7;
  const nlohmann::json want = ScenarioToJson(other);
  ASSERT_EQ(want.size(), ScenarioFields().size());
  std::string yaml;
  for (const ScenarioFieldInfo& f : ScenarioFields()) {
    const nlohmann::json& v = want.at(f.name);
    EXPECT_NE(v, ScenarioToJson(Scenario{}).at(f.name)) << f.name << ": give it a value other than its default";
    yaml += f.name + ": " + (v.is_string() ? v.get<std::string>() : v.dump()) + "\n";
  }
  EXPECT_EQ(ScenarioToJson(LoadScenario(Write("other.yaml", yaml))), want);
  // The JSON echo leaves out what it is asked to.
  const nlohmann::json some = ScenarioToJson(other, {"material", "seed"});
  EXPECT_FALSE(some.contains("material"));
  EXPECT_FALSE(some.contains("seed"));
  EXPECT_EQ(some.at("hold_s"), 1.0);
}

TEST(ScenarioTest, OptionTextIsParsedByTheFieldsRule) {
  Scenario s;
  SetScenarioField(s, "tilt_deg", "10,-5", "--tilt-deg");
  EXPECT_EQ(s.tilt_deg[0], 10.0);
  EXPECT_EQ(s.tilt_deg[1], -5.0);
  SetScenarioField(s, "seed", "42", "--seed");
  EXPECT_EQ(s.seed, 42u);
  for (const char* bad : {"-5", "nan", "0", "", "10N", "inf", "21"}) {
    try {
      SetScenarioField(s, "target_force_N", bad, "--target-force");
      ADD_FAILURE() << bad;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("--target-force"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("(0, 20]"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(s.target_force_N, 10.0);  // a refused value leaves the field as it was
  EXPECT_THROW(SetScenarioField(s, "material", "", "--material"), ParseError);
  EXPECT_THROW(SetScenarioField(s, "seed", "99999999999999999999", "--seed"), ParseError);
  EXPECT_THROW(SetScenarioField(s, "no_such_field", "1", "--x"), std::invalid_argument);
  // The --help text comes from the same row.
  const std::string help = ScenarioFieldHelp("target_force_N");
  EXPECT_NE(help.find("in (0, 20]"), std::string::npos) << help;
  EXPECT_NE(help.find("default 10"), std::string::npos) << help;
  EXPECT_NE(ScenarioFieldHelp("tilt_deg").find("default 0,0"), std::string::npos);
}

// What MakeControllerConfig once set by hand (a 1.5 s reach where the supervisor's own default is 2 s, a 10 mm/s
// approach) is now the scenario's documented default, and the scenario's value is what reaches the supervisor.
TEST(ScenarioTest, TheReachAndApproachAreTheScenariosFields) {
  Scenario s;
  EXPECT_EQ(s.reach_duration_s, 1.5);
  EXPECT_EQ(s.approach_speed_mm_per_s, 10.0);
  ExplorationControllerConfig c = MakeControllerConfig(s, MakeExplorationGeometry(s));
  EXPECT_EQ(c.supervisor.reach_duration_s, 1.5);
  EXPECT_EQ(c.supervisor.approach_speed, 0.01);
  s.reach_duration_s = 2.5;
  s.approach_speed_mm_per_s = 20;
  c = MakeControllerConfig(s, MakeExplorationGeometry(s));
  EXPECT_EQ(c.supervisor.reach_duration_s, 2.5);
  EXPECT_EQ(c.supervisor.approach_speed, 0.02);
}

// docs/scenario.md holds the field table as `palpate scenario-fields` prints it.
TEST(ScenarioTest, TheDocsFieldTableIsUpToDate) {
  std::ifstream in(std::string(PALPATE_SOURCE_DIR) + "/docs/scenario.md");
  ASSERT_TRUE(in) << "docs/scenario.md is missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string begin = "<!-- scenario-fields begin -->\n", end = "<!-- scenario-fields end -->";
  const std::size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), ScenarioFieldTableMarkdown())
      << "the field table in docs/scenario.md is out of date: replace it with the output of "
         "`build/examples/palpate scenario-fields`";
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
