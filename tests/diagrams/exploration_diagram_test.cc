// The exploration diagram: it builds from a scenario, its controller is the deployable subdiagram, it prints as
// valid DOT, and bad scenarios are refused naming the field.
#include "diagrams/exploration_diagram.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"

namespace palpate {
namespace {

TEST(ExplorationDiagramTest, BuildsWithTheControllerSubdiagram) {
  Scenario s;
  s.material = "aluminum";
  s.patches = 200;
  const ExplorationDiagram e = BuildExplorationDiagram(s);
  ASSERT_NE(e.diagram, nullptr);
  EXPECT_EQ(&e.diagram->GetSubsystemByName("controller"), e.controller);
  EXPECT_TRUE(e.controller->is_diagram());
  // The controller is purely discrete (so the hardware executor can run it) and has the hardware ports.
  EXPECT_EQ(e.controller->num_continuous_states(), 0);
  for (const char* in : {"encoders", "frame", "force"}) EXPECT_NO_THROW(e.controller->input(in)) << in;
  EXPECT_NO_THROW(e.controller->output("torque"));
  // The plant's continuous state is the diagram's: arm (28) + skin shear (3).
  EXPECT_EQ(e.diagram->num_continuous_states(), WamBioTacPlant::kNumStates);
  EXPECT_GT(e.duration_s, 5.0);
  // The estimator was calibrated on the simulated force plate.
  EXPECT_TRUE(e.calibration.valid());
}

TEST(ExplorationDiagramTest, ObjectPoseFollowsTiltAndOffset) {
  Scenario s;
  s.tilt_deg[0] = 10;
  s.offset_mm[0] = 5;
  const ExplorationGeometry g = MakeExplorationGeometry(s);
  const Eigen::Vector3d n = g.X_WO.linear().col(2);
  EXPECT_NEAR(std::acos(n.z()) * 180 / M_PI, 10.0, 1e-9);
  EXPECT_NEAR(g.X_WO.translation().x() - g.X_WP_nominal.translation().x(), 5e-3, 1e-12);
  // The controller's approach pose knows nothing of the tilt: it faces straight down.
  EXPECT_NEAR(g.X_WP_approach.linear().col(2).z(), -1.0, 1e-12);
}

TEST(ExplorationDiagramTest, GraphIsValidDot) {
  Scenario s;
  s.patches = 200;
  const std::string dot = BuildExplorationDiagram(s).diagram->GetGraphvizString();
  const std::string path = testing::TempDir() + "/exploration.dot";
  std::ofstream(path) << dot;
  EXPECT_EQ(std::system(("dot -Tsvg " + path + " -o " + path + ".svg").c_str()), 0);
  EXPECT_NE(dot.find("controller"), std::string::npos);
  EXPECT_NE(dot.find("force_estimator"), std::string::npos);
}

TEST(ExplorationDiagramTest, BadScenarioIsRefusedNamingTheField) {
  Scenario s;
  s.material = "jelly";
  try {
    BuildExplorationDiagram(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("field 'material'"), std::string::npos) << e.what();
  }
}

TEST(ExplorationDiagramTest, ObjectsOfEveryShape) {
  Scenario s;
  for (const char* o : {"slab", "sphere:30", "cylinder:40", "lump:5:10"}) {
    s.object = o;
    const auto object = MakeObject(s, Eigen::Isometry3d::Identity());
    // The surface point of the scenario's frame lies on every object's surface.
    EXPECT_NEAR(object->CalcContactPoint(object->X_WO().inverse() * Eigen::Vector3d::Zero()).depth, 0.0, 1e-9) << o;
  }
}

}  // namespace
}  // namespace palpate
