// A short custom diagram: the simulated WAM holds its pose over a Shore 30 00 slab with a hand-written joint PD
// controller (instead of the paper's controllers), while the BioTac model samples the skin and a LogSink streams
// PDC and E17 to CSV. Shows how to compose your own exploration diagram from palpate's blocks.
//
//   build/examples/custom_diagram [out.csv]
#include <cstdio>

#include <fmt/format.h>

#include "plant/materials.h"
#include "plant/wam_biotac_plant.h"
#include "systems/analysis/simulator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/log_sink.h"
#include "systems/sensors/biotac_sensor.h"

namespace palpate {

// tau = tau_hold + Kp (q_ref - q) - Kd qdot on the drive-side encoders, updated at 500 Hz.
class JointPd final : public LeafSystem {
 public:
  JointPd(const Eigen::VectorXd& q_ref, const Eigen::VectorXd& tau_hold) {
    DeclareVectorInputPort("encoders", 14);
    DeclareDiscreteState(tau_hold);
    DeclarePeriodicDiscreteUpdate(0.002, 0.0, [this, q_ref, tau_hold](const LeafContext& c, State& next) {
      const auto enc = EvalVectorInput(c, 0);
      const Eigen::VectorXd kp = (Eigen::VectorXd(7) << 900, 2500, 600, 500, 50, 50, 8).finished();
      const Eigen::VectorXd kd = (Eigen::VectorXd(7) << 10, 20, 5, 2, 0.5, 0.5, 0.05).finished();
      next.discrete() = tau_hold + kp.cwiseProduct(q_ref - enc.head(7)) - kd.cwiseProduct(enc.tail(7));
    });
    DeclareVectorOutputPort("torque", 7, [](const LeafContext& c, VectorRef y) { y = c.discrete_state(); },
                            Dependencies::StateOnly(), {}, "joint_torque");
  }
};

// PDC and E17 of each frame, as a vector for the LogSink.
class FrameChannels final : public LeafSystem {
 public:
  FrameChannels() {
    DeclareAbstractInputPort<BioTacFrame>("frame");
    DeclareVectorOutputPort(
        "pdc_e17", 2,
        [this](const LeafContext& c, VectorRef y) {
          const auto& f = EvalAbstractInput<BioTacFrame>(c, 0);
          y << f.pdc, f.E(17);
        },
        Dependencies::AllInputs(), {"PDC", "E17"});
  }
};

}  // namespace palpate

int main(int argc, char** argv) {
  using namespace palpate;  // NOLINT: an example's main
  const std::string csv = argc > 1 ? argv[1] : "custom_diagram.csv";
  WamBioTacPlantConfig config;
  // The slab's surface 2 mm below the facet's skin at the pressing pose: the arm sags into it under gravity.
  Eigen::Isometry3d X_WO = WamPressingFacetPose();
  X_WO.linear().setIdentity();
  X_WO.translation().z() -= 1.6e-3 + 2e-3;
  config.object = std::make_shared<CompliantSlab>(MaterialByName("polyurethane_30oo"), X_WO);

  DiagramBuilder builder;
  auto& plant = builder.AddSystem<WamBioTacPlant>("plant", config);
  auto& pd = builder.AddSystem<JointPd>("joint_pd", Eigen::VectorXd(WamPressingPose()), plant.initial_hold_torque());
  auto& biotac = builder.AddSystem<BioTacSensor>("biotac", BioTacSensorModelConfig{}, plant.skin_mesh());
  auto& channels = builder.AddSystem<FrameChannels>("channels");
  builder.Connect(plant.encoders(), pd.input("encoders"));
  builder.Connect(pd.output("torque"), plant.torque());
  builder.Connect(plant.skin_state(), biotac.skin_state());
  builder.Connect(biotac.frame(), channels.input("frame"));
  LogSinkOptions log;
  log.period = 0.01;
  log.csv_path = csv;
  auto& sink = LogOutput(builder, channels.output("pdc_e17"), "log", log);
  auto diagram = builder.Build("custom");

  Simulator sim(*diagram, {.integrator = "arkode-erk", .rtol = 1e-5});
  sim.AdvanceTo(0.5);
  const LogData& data = sink.GetLog(sim.context());
  const auto first = data.row(1), last = data.row(data.num_rows() - 1);
  fmt::print("simulated {:.2f} s in {:.2f} s wall ({} steps): PDC {:.0f} -> {:.0f}, E17 {:.0f} -> {:.0f} counts; "
             "every 10 ms in {}\n",
             sim.time(), sim.stats().wall_s, sim.stats().steps, first[0], last[0], first[1], last[1], csv);
  return 0;
}
