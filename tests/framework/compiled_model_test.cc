// CompiledModel: the flat form of a diagram (slices of the contiguous state, inputs resolved to outputs,
// topological order with per-output upstream lists, event tables, the restart analysis).
#include "systems/framework/compiled_model.h"

#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/integrator_block.h"
#include "systems/primitives/zero_order_hold.h"

namespace palpate {
namespace {

int GlobalOutput(const CompiledModel& m, const OutputPort& p) {
  return m.leaves[m.leaf_index.at(p.system)].output_offset + p.index;
}

TEST(CompiledModelTest, SlicesInputsOrderAndEvents) {
  // source -> gain -> zoh -> integrator; the integrator's output is the diagram's.
  DiagramBuilder b;
  auto& source = b.AddSystem<Constant>("source", Eigen::Vector2d(1, 2));
  auto& gain = b.AddSystem<Gain>("gain", 2, 3.0);
  auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.1, 2);
  auto& integrator = b.AddSystem<IntegratorBlock>("integrator", 2);
  b.Connect(source.y_port(), gain.u_port());
  b.Connect(gain.y_port(), zoh.u_port());
  b.Connect(zoh.y_port(), integrator.u_port());
  b.ExportOutput(integrator.y_port(), "x");
  auto d = b.Build("chain");
  const CompiledModel& m = d->compiled_model();

  ASSERT_EQ(m.leaves.size(), 4u);
  EXPECT_EQ(m.leaves[3].path, "chain/integrator");
  EXPECT_EQ(m.xc_total, 2);
  EXPECT_EQ(m.leaves[3].xc_size, 2);
  EXPECT_EQ(m.xd_total, 2);
  EXPECT_EQ(m.leaves[2].xd_offset, 0);
  // Each input resolves to the output it reads.
  const InputSource& src = m.input_source[m.leaves[m.leaf_index.at(&gain)].input_offset];
  EXPECT_EQ(src.kind, InputSource::Kind::kOutput);
  EXPECT_EQ(src.index, GlobalOutput(m, source.y_port()));
  // gain.y's upstream list: source.y then itself; zoh.y has no upstream (state only).
  const int g = GlobalOutput(m, gain.y_port());
  ASSERT_EQ(m.output_prereqs[g].size(), 2u);
  EXPECT_EQ(m.output_prereqs[g][0], GlobalOutput(m, source.y_port()));
  EXPECT_EQ(m.output_prereqs[g][1], g);
  EXPECT_EQ(m.output_prereqs[GlobalOutput(m, zoh.y_port())].size(), 1u);
  EXPECT_EQ(m.root_output_source[0], GlobalOutput(m, integrator.y_port()));
  // The ZOH's sample reaches the integrator's derivatives: it restarts the integrator.
  ASSERT_EQ(m.periodic_events.size(), 1u);
  EXPECT_EQ(m.periodic_events[0].leaf, m.leaf_index.at(&zoh));
  EXPECT_TRUE(m.leaves[m.leaf_index.at(&zoh)].update_restarts_integrator);
  EXPECT_FALSE(m.leaves[m.leaf_index.at(&gain)].update_restarts_integrator);
}

// A sampler whose output nothing continuous reads does not restart the integrator.
TEST(CompiledModelTest, ASamplerNobodyIntegratesDoesNotRestart) {
  DiagramBuilder b;
  auto& integrator = b.AddSystem<IntegratorBlock>("integrator", 1);
  auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.1, 1);
  auto& source = b.AddSystem<Constant>("source", Eigen::VectorXd::Ones(1));
  b.Connect(source.y_port(), integrator.u_port());
  b.Connect(integrator.y_port(), zoh.u_port());
  b.ExportOutput(zoh.y_port(), "sampled");
  auto d = b.Build("d");
  const CompiledModel& m = d->compiled_model();
  EXPECT_FALSE(m.leaves[m.leaf_index.at(&zoh)].update_restarts_integrator);
}

TEST(CompiledModelTest, ALoneLeafCompilesToItself) {
  Gain gain(2, 1.0);
  gain.set_name("g");
  auto m = CompiledModel::Compile(gain);
  ASSERT_EQ(m->leaves.size(), 1u);
  EXPECT_EQ(m->root_output_source[0], 0);
  EXPECT_EQ(m->input_source[0].kind, InputSource::Kind::kRootInput);
}

// An algebraic loop is refused naming every output and input on it, in signal-flow order.
TEST(CompiledModelTest, AlgebraicLoopNamesTheLoop) {
  DiagramBuilder b;
  auto& g1 = b.AddSystem<Gain>("g1", 1, 2.0);
  auto& g2 = b.AddSystem<Gain>("g2", 1, 2.0);
  b.Connect(g1.y_port(), g2.u_port());
  b.Connect(g2.y_port(), g1.u_port());
  try {
    b.Build("loop");
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("algebraic loop in diagram 'loop'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("loop/g1.y -> loop/g2.u"), std::string::npos) << msg;
    EXPECT_NE(msg.find("loop/g2.y -> loop/g1.u"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace palpate
