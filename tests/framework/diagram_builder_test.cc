// Every way DiagramBuilder refuses a diagram, and that the message names the systems, ports, types and sizes.
#include "systems/framework/diagram_builder.h"

#include <gtest/gtest.h>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/zero_order_hold.h"

namespace palpate {
namespace {

struct Frame {
  int value = 0;
};
struct Pose {
  double x = 0;
};

class AbstractSource : public LeafSystem {
 public:
  AbstractSource() {
    DeclareAbstractOutputPort<Frame>("frame", Frame{}, [](const LeafContext&, Frame* f) { f->value = 1; });
  }
};
class PoseSink : public LeafSystem {
 public:
  PoseSink() { DeclareAbstractInputPort<Pose>("pose"); }
};

std::string BuildError(const std::function<void(DiagramBuilder&)>& make) {
  DiagramBuilder b;
  try {
    make(b);
    b.Build("d");
  } catch (const std::logic_error& e) { return e.what(); }
  return "";
}

TEST(DiagramBuilderTest, UnconnectedInputNamesSystemPortAndType) {
  const std::string msg = BuildError([](DiagramBuilder& b) {
    b.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
    b.AddSystem<Gain>("amplifier", 3, 2.0);
  });
  EXPECT_NE(msg.find("input 'u' of system 'amplifier'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vector<3>"), std::string::npos) << msg;
}

TEST(DiagramBuilderTest, SizeMismatchNamesBothPortsAndSizes) {
  const std::string msg = BuildError([](DiagramBuilder& b) {
    auto& src = b.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
    auto& g = b.AddSystem<Gain>("amplifier", 3, 2.0);
    b.Connect(src.output("y"), g.input("u"));
  });
  EXPECT_NE(msg.find("source.y (vector<2>)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("amplifier.u (vector<3>)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sizes differ (2 vs 3)"), std::string::npos) << msg;
}

TEST(DiagramBuilderTest, TypeMismatchNamesBothTypes) {
  const std::string msg = BuildError([](DiagramBuilder& b) {
    auto& src = b.AddSystem<AbstractSource>("camera");
    auto& sink = b.AddSystem<PoseSink>("planner");
    b.Connect(src.output("frame"), sink.input("pose"));
  });
  EXPECT_NE(msg.find("camera.frame (abstract<palpate::(anonymous namespace)::Frame>)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("planner.pose (abstract<palpate::(anonymous namespace)::Pose>)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("types differ"), std::string::npos) << msg;
}

TEST(DiagramBuilderTest, VectorToAbstractIsRefused) {
  const std::string msg = BuildError([](DiagramBuilder& b) {
    auto& src = b.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
    auto& sink = b.AddSystem<PoseSink>("planner");
    b.Connect(src.output("y"), sink.input("pose"));
  });
  EXPECT_NE(msg.find("a vector port and an abstract port"), std::string::npos) << msg;
}

TEST(DiagramBuilderTest, QuantityMismatchIsRefused) {
  class Torque : public LeafSystem {
   public:
    Torque() {
      DeclareVectorOutputPort(
          "tau", 7, [](const LeafContext&, VectorRef y) { y.setZero(); }, Dependencies::None(), {}, "joint_torque");
    }
  };
  class Angles : public LeafSystem {
   public:
    Angles() { DeclareVectorInputPort("q", 7, {}, "joint_angle"); }
  };
  const std::string msg = BuildError([](DiagramBuilder& b) {
    auto& t = b.AddSystem<Torque>("controller");
    auto& a = b.AddSystem<Angles>("display");
    b.Connect(t.output("tau"), a.input("q"));
  });
  EXPECT_NE(msg.find("vector<7> joint_torque"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vector<7> joint_angle"), std::string::npos) << msg;
}

TEST(DiagramBuilderTest, DuplicateNamesAreRefused) {
  const std::string msg = BuildError([](DiagramBuilder& b) {
    b.AddSystem<Constant>("twin", Eigen::Vector2d(1, 2));
    b.AddSystem<Constant>("twin", Eigen::Vector2d(1, 2));
  });
  EXPECT_NE(msg.find("duplicate system name 'twin'"), std::string::npos) << msg;
}

TEST(DiagramBuilderTest, InputConnectedTwiceIsRefused) {
  const std::string msg = BuildError([](DiagramBuilder& b) {
    auto& a = b.AddSystem<Constant>("a", Eigen::Vector2d(1, 2));
    auto& c = b.AddSystem<Constant>("c", Eigen::Vector2d(1, 2));
    auto& g = b.AddSystem<Gain>("g", 2, 2.0);
    b.Connect(a.output("y"), g.input("u"));
    b.Connect(c.output("y"), g.input("u"));
  });
  EXPECT_NE(msg.find("input g.u is already connected"), std::string::npos) << msg;
}

TEST(DiagramBuilderTest, AlgebraicLoopListsEverySystemAndPort) {
  const std::string msg = BuildError([](DiagramBuilder& b) {
    auto& src = b.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
    auto& sum = b.AddSystem<Adder>("sum", 2, 2);
    auto& g1 = b.AddSystem<Gain>("forward", 2, 0.5);
    auto& g2 = b.AddSystem<Gain>("feedback", 2, 0.5);
    b.Connect(src.output("y"), sum.input("u0"));
    b.Connect(sum.output("y"), g1.input("u"));
    b.Connect(g1.output("y"), g2.input("u"));
    b.Connect(g2.output("y"), sum.input("u1"));
  });
  EXPECT_NE(msg.find("algebraic loop"), std::string::npos) << msg;
  for (const char* part : {"d/sum.y", "d/forward.u", "d/forward.y", "d/feedback.u", "d/feedback.y", "d/sum.u1"})
    EXPECT_NE(msg.find(part), std::string::npos) << part << " missing in: " << msg;
  EXPECT_EQ(msg.find("source"), std::string::npos) << "the source is not on the loop: " << msg;
}

TEST(DiagramBuilderTest, ZeroOrderHoldBreaksTheLoop) {
  DiagramBuilder b;
  auto& src = b.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
  auto& sum = b.AddSystem<Adder>("sum", 2, 2);
  auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.1, 2);
  b.Connect(src.output("y"), sum.input("u0"));
  b.Connect(sum.output("y"), zoh.input("u"));
  b.Connect(zoh.output("y"), sum.input("u1"));
  b.ExportOutput(sum.output("y"), "y");
  EXPECT_NO_THROW(b.Build("loop_with_hold"));
}

TEST(DiagramBuilderTest, UnknownPortNameListsThePorts) {
  Gain g(2, 1.0);
  g.set_name("g");
  try {
    g.input("x");
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("no input port 'x'; its input ports are: u"), std::string::npos) << e.what();
  }
}

TEST(DiagramBuilderTest, ConnectingASystemOfAnotherBuilderIsRefused) {
  DiagramBuilder a;
  DiagramBuilder b;
  auto& src = a.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
  auto& g = b.AddSystem<Gain>("g", 2, 1.0);
  EXPECT_THROW(b.Connect(src.output("y"), g.input("u")), std::logic_error);
}

}  // namespace
}  // namespace palpate
