#pragma once
// Diagrams shared by the framework's tests and benchmarks.

#include <memory>
#include <string>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/constant.h"
#include "systems/primitives/first_order_low_pass.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/integrator_block.h"
#include "systems/primitives/mux.h"
#include "systems/primitives/saturation.h"
#include "systems/primitives/zero_order_hold.h"

namespace palpate::test {

/// A chain source -> n Gains, output "y".
inline std::unique_ptr<Diagram> MakeGainChain(int n, int width = 1) {
  DiagramBuilder b;
  auto& src = b.AddSystem<Constant>("source", Eigen::VectorXd::Ones(width));
  OutputPort last = src.output("y");
  for (int i = 0; i < n; ++i) {
    auto& g = b.AddSystem<Gain>("gain" + std::to_string(i), width, 1.0001);
    b.Connect(last, g.input("u"));
    last = g.output("y");
  }
  b.ExportOutput(last, "y");
  return b.Build("gain_chain");
}

/// 20 blocks of every kind: constants, gains, adders, saturation, mux/demux, a 500 Hz zero-order hold, a low-pass
/// filter and an integrator (continuous), in a nested subdiagram. Outputs "y" (2) and "z" (4).
inline std::unique_ptr<Diagram> MakeMixedDiagram() {
  DiagramBuilder inner;
  auto& ig = inner.AddSystem<Gain>("gain", 3, 0.5);
  auto& isat =
      inner.AddSystem<Saturation>("sat", Eigen::VectorXd::Constant(3, -1.0), Eigen::VectorXd::Constant(3, 1.0));
  inner.Connect(ig.output("y"), isat.input("u"));
  inner.ExportInput(ig.input("u"), "u");
  inner.ExportOutput(isat.output("y"), "y");

  DiagramBuilder b;
  auto& c1 = b.AddSystem<Constant>("c1", Eigen::Vector3d(1, 2, 3));
  auto& c2 = b.AddSystem<Constant>("c2", Eigen::Vector3d(-1, 0.5, 2));
  auto& g1 = b.AddSystem<Gain>("g1", 3, 2.0);
  auto& g2 = b.AddSystem<Gain>("g2", 3, -0.5);
  auto& add = b.AddSystem<Adder>("add", 2, 3);
  auto& sub = b.AddSystem(inner.Build("limiter"), "limiter");  // 2 blocks inside
  auto& zoh = b.AddSystem<ZeroOrderHold>("zoh", 0.002, 3);
  auto& g3 = b.AddSystem<Gain>("g3", 3, 1.5);
  auto& lp = b.AddSystem<FirstOrderLowPass>("lowpass", 0.05, 3);
  auto& integ = b.AddSystem<IntegratorBlock>("integrator", 3);
  auto& add2 = b.AddSystem<Adder>("add2", 2, 3);
  auto& mux = b.AddSystem<Mux>("mux", std::vector<int>{3, 3});
  auto& demux = b.AddSystem<Demux>("demux", std::vector<int>{2, 4});
  auto& g4 = b.AddSystem<Gain>("g4", 2, 3.0);
  auto& g5 = b.AddSystem<Gain>("g5", 4, 0.25);
  auto& sat2 = b.AddSystem<Saturation>("sat2", Eigen::VectorXd::Constant(4, -5.0), Eigen::VectorXd::Constant(4, 5.0));
  auto& zoh2 = b.AddSystem<ZeroOrderHold>("zoh2", 0.01, 2);
  auto& g6 = b.AddSystem<Gain>("g6", 2, 1.0);
  auto& g7 = b.AddSystem<Gain>("g7", 4, -1.0);
  b.Connect(c1.output("y"), g1.input("u"));
  b.Connect(c2.output("y"), g2.input("u"));
  b.Connect(g1.output("y"), add.input("u0"));
  b.Connect(g2.output("y"), add.input("u1"));
  b.Connect(add.output("y"), sub.input("u"));
  b.Connect(sub.output("y"), zoh.input("u"));
  b.Connect(zoh.output("y"), g3.input("u"));
  b.Connect(g3.output("y"), lp.input("u"));
  b.Connect(lp.output("y"), integ.input("u"));
  b.Connect(integ.output("y"), add2.input("u0"));
  b.Connect(lp.output("y"), add2.input("u1"));
  b.Connect(add2.output("y"), mux.input("u0"));
  b.Connect(g3.output("y"), mux.input("u1"));
  b.Connect(mux.output("y"), demux.input("u"));
  b.Connect(demux.output("y0"), g4.input("u"));
  b.Connect(demux.output("y1"), g5.input("u"));
  b.Connect(g5.output("y"), sat2.input("u"));
  b.Connect(g4.output("y"), zoh2.input("u"));
  b.Connect(zoh2.output("y"), g6.input("u"));
  b.ExportOutput(g6.output("y"), "y");
  b.Connect(sat2.output("y"), g7.input("u"));
  b.ExportOutput(g7.output("y"), "z");
  return b.Build("mixed");
}

}  // namespace palpate::test
