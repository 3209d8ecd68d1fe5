// System (systems/framework/system.h), the base of blocks and diagrams: names and path names, ports looked up by
// index and by name with errors that list what exists, duplicate port names refused, a default context, and the
// Graphviz drawing.
#include "systems/framework/system.h"

#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/gain.h"
#include "tests/support/test_diagrams.h"

namespace palpate {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) { return e.what(); }
  return "";
}

// Two inputs and an output; the same names declared twice are refused.
class TwoPorts : public LeafSystem {
 public:
  TwoPorts() {
    set_name("two");
    DeclareVectorInputPort("a", 1);
    DeclareVectorInputPort("b", 3);
    DeclareVectorOutputPort(
        "sum", 1, [](const LeafContext& c, VectorRef y) { y[0] = 0; }, Dependencies::None());
  }
  using LeafSystem::DeclareVectorInputPort;
  using LeafSystem::DeclareVectorOutputPort;
};

TEST(SystemTest, PortsByIndexAndByName) {
  TwoPorts s;
  EXPECT_FALSE(s.is_diagram());
  ASSERT_EQ(s.num_input_ports(), 2);
  ASSERT_EQ(s.num_output_ports(), 1);
  EXPECT_EQ(s.input("b").index, 1);
  EXPECT_EQ(s.input("b").system, &s);
  EXPECT_EQ(s.input(1).description().size, 3);
  EXPECT_EQ(s.input_description(0).name, "a");
  EXPECT_EQ(s.output("sum").index, 0);
  EXPECT_EQ(s.output_description(0).name, "sum");
  EXPECT_EQ(ErrorOf([&] { s.input("c"); }), "system 'two' has no input port 'c'; its input ports are: a, b");
  EXPECT_EQ(ErrorOf([&] { s.output("y"); }), "system 'two' has no output port 'y'; its output ports are: sum");
  EXPECT_EQ(ErrorOf([&] { s.input(2); }), "system 'two' has no input port 2 (it has 2)");
  EXPECT_EQ(ErrorOf([&] { s.output(-1); }), "system 'two' has no output port -1 (it has 1)");
  EXPECT_THROW(s.input_description(5), std::out_of_range);
}

TEST(SystemTest, APortNameTwiceIsRefused) {
  TwoPorts s;
  EXPECT_EQ(ErrorOf([&] { s.DeclareVectorInputPort("a", 2); }), "system 'two' declares input port 'a' twice");
  EXPECT_EQ(ErrorOf([&] {
              s.DeclareVectorOutputPort(
                  "sum", 1, [](const LeafContext&, VectorRef) {}, Dependencies::None());
            }),
            "system 'two' declares output port 'sum' twice");
  EXPECT_EQ(s.num_input_ports(), 2);
}

TEST(SystemTest, PathNamesAndNoRenameInsideADiagram) {
  DiagramBuilder b;
  auto& g = b.AddSystem<Gain>("g", 2, 3.0);
  EXPECT_EQ(g.PathName(), "g");
  EXPECT_EQ(g.parent(), nullptr);
  g.set_name("gain");  // still free to rename before Build
  b.ExportInput(g.input("u"), "u");
  b.ExportOutput(g.output("y"), "y");
  auto d = b.Build("outer");
  EXPECT_EQ(g.parent(), d.get());
  EXPECT_EQ(g.PathName(), "outer/gain");
  EXPECT_EQ(ErrorOf([&] { g.set_name("other"); }),
            "cannot rename system 'gain' to 'other': it is already part of diagram 'outer'");
  EXPECT_EQ(ErrorOf([&] { d->input("v"); }), "system 'outer' has no input port 'v'; its input ports are: u");
}

TEST(SystemTest, DefaultContextOfALeafAndOfADiagram) {
  Gain g(2, 3.0);
  auto leaf = g.CreateDefaultContext();
  leaf->FixInputPort(g.u_port(), Eigen::Vector2d(1, -2));
  EXPECT_EQ(Eigen::Vector2d(leaf->EvalVectorOutput(g.y_port())), Eigen::Vector2d(3, -6));
  EXPECT_EQ(leaf->time(), 0.0);
  auto d = test::MakeMixedDiagram();
  EXPECT_TRUE(d->is_diagram());
  auto root = d->CreateDefaultContext();
  auto other = d->CreateDefaultContext();
  EXPECT_NE(root.get(), other.get());  // each a context of its own
  EXPECT_EQ(root->continuous_state().size(), d->num_continuous_states());
}

// Node ids come from the systems' paths, not their addresses: two diagrams built alike (at other addresses) print
// the same graph, and a nested block is named by its path.
TEST(SystemTest, GraphvizNodeIdsAreTheSystemPaths) {
  auto a = test::MakeMixedDiagram();
  auto b = test::MakeMixedDiagram();
  ASSERT_NE(a.get(), b.get());
  const std::string dot = a->GetGraphvizString();
  EXPECT_EQ(dot, b->GetGraphvizString());
  const std::string root = a->name();
  EXPECT_NE(dot.find("subgraph \"cluster_" + root + "/limiter\" {"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"" + root + "/limiter/gain\" [shape=plaintext"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"" + root + "/g1\":y0 -> \"" + root + "/add\":u0;"), std::string::npos) << dot;
  EXPECT_NE(dot.find("\"" + root + "/add\":y0 -> \"" + root + "/limiter:u0\";"), std::string::npos) << dot;
  EXPECT_EQ(dot.find("\"s1"), std::string::npos);
}

// A name holding the ids' separators is escaped, so it cannot be taken for a path or a port.
TEST(SystemTest, GraphvizEscapesSeparatorsInNames) {
  DiagramBuilder b;
  auto& c = b.AddSystem<Constant>("a/b:c\"d", Eigen::Vector2d(1, 2));
  auto& g = b.AddSystem<Gain>("g", 2, 2.0);
  b.Connect(c.output("y"), g.input("u"));
  b.ExportOutput(g.output("y"), "y");
  const std::string dot = b.Build("top")->GetGraphvizString();
  EXPECT_NE(dot.find("\"top/a%2Fb%3Ac%22d\":y0 -> \"top/g\":u0;"), std::string::npos) << dot;
}

TEST(SystemTest, GraphvizOfANestedDiagramIsValidDot) {
  auto d = test::MakeMixedDiagram();
  const std::string dot = d->GetGraphvizString();
  EXPECT_NE(dot.find("subgraph \"cluster_"), std::string::npos);
  EXPECT_NE(dot.find("label=\"limiter\""), std::string::npos);  // the nested diagram is a cluster
  const std::string path = testing::TempDir() + "/mixed.dot";
  std::ofstream(path) << dot;
  const std::string cmd = "dot -Tsvg " + path + " -o " + path + ".svg 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[512];
  std::string out;
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  const int rc = pclose(pipe);
  EXPECT_EQ(rc, 0) << "dot rejected the graph: " << out << "\n" << dot;
  std::ifstream svg(path + ".svg");
  std::string svg_text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg_text.find("limiter"), std::string::npos);
  EXPECT_NE(svg_text.find("integrator"), std::string::npos);
}

}  // namespace
}  // namespace palpate
