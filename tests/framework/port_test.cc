// Port descriptions, dependencies and the typed handles Declare*Port returns.
#include "systems/framework/port.h"

#include <string>

#include <gtest/gtest.h>

#include "systems/framework/leaf_system.h"

namespace palpate {
namespace {

struct Pose {
  double x = 0;
};

class Ports final : public LeafSystem {
 public:
  Ports() {
    set_name("ports");
    u = DeclareVectorInputPort("u", 3, {"a", "b", "c"}, "force");
    pose = DeclareAbstractInputPort<Pose>("pose");
    y = DeclareVectorOutputPort(
        "y", 2, [](const LeafContext&, VectorRef y) { y.setZero(); }, Dependencies::Inputs({u}));
    out_pose = DeclareAbstractOutputPort<Pose>(
        "out_pose", Pose{}, [](const LeafContext&, Pose*) {}, Dependencies::None());
  }
  VectorInputPort u;
  AbstractInputPort<Pose> pose;
  VectorOutputPort y;
  AbstractOutputPort<Pose> out_pose;
};

TEST(PortTest, TypedHandlesKnowTheirSystemIndexAndSize) {
  Ports s;
  EXPECT_EQ(s.u.system, &s);
  EXPECT_EQ(s.u.index, 0);
  EXPECT_EQ(s.u.size(), 3);
  EXPECT_EQ(s.pose.index, 1);
  EXPECT_EQ(s.y.size(), 2);
  EXPECT_EQ(s.out_pose.index, 1);
  // The plain handles the builder takes, and the index for index-based code.
  const InputPort plain = s.u;
  EXPECT_EQ(plain.index, 0);
  const int index = s.pose;
  EXPECT_EQ(index, 1);
  static_assert(std::is_same_v<AbstractInputPort<Pose>::ValueType, Pose>);
}

TEST(PortTest, DescriptionsAndFullNames) {
  Ports s;
  EXPECT_EQ(s.u.description().Describe(), "vector<3> force");
  EXPECT_EQ(s.u.description().component_names[2], "c");
  EXPECT_EQ(s.pose.description().kind, PortKind::kAbstract);
  EXPECT_NE(s.pose.description().Describe().find("abstract<"), std::string::npos);
  EXPECT_EQ(s.y.FullName(), "ports.y");
  EXPECT_EQ(s.out_pose.FullName(), "ports.out_pose");
  // Lookup by name gives the same port.
  EXPECT_EQ(s.input("pose").index, s.pose.index);
  EXPECT_EQ(s.output("y").index, s.y.index);
}

TEST(PortTest, Dependencies) {
  EXPECT_TRUE(Dependencies::All().DependsOnInput(5));
  EXPECT_TRUE(Dependencies::All().discrete_state);
  EXPECT_FALSE(Dependencies::StateOnly().DependsOnInput(0));
  EXPECT_TRUE(Dependencies::StateOnly().discrete_state);
  EXPECT_TRUE(Dependencies::Inputs({1, 3}).DependsOnInput(3));
  EXPECT_FALSE(Dependencies::Inputs({1, 3}).DependsOnInput(2));
  EXPECT_FALSE(Dependencies::Inputs({1}).discrete_state);
  EXPECT_TRUE(Dependencies::AllInputs().DependsOnInput(7));
  EXPECT_FALSE(Dependencies::AllInputs().discrete_state);
  EXPECT_FALSE(Dependencies::None().DependsOnInput(0));
  Ports s;
  EXPECT_TRUE(s.output_dependencies(s.y).DependsOnInput(s.u));
  EXPECT_FALSE(s.output_dependencies(s.y).DependsOnInput(s.pose));
}

}  // namespace
}  // namespace palpate
