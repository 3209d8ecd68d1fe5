// A short custom diagram: the simulated WAM holds its pose over a Shore 30 00 slab with a hand-written joint PD
// controller (instead of the paper's controllers), while the BioTac model samples the skin and a LogSink streams
// PDC and E17 to CSV. Shows how to compose your own exploration diagram from palpate's blocks.
//
//   build/examples/custom_diagram [out.csv]
#include <cmath>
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
//
//   [ encoders (14) ] -> JointPd (discrete, 500 Hz) -> [ torque (7) ]
class JointPd final : public LeafSystem {
 public:
  JointPd(const Eigen::VectorXd& q_ref, const Eigen::VectorXd& tau_hold) {
    encoders_ = DeclareVectorInputPort("encoders", 14);
    tau_ = DeclareDiscreteState<7>("tau", tau_hold);
    DeclarePeriodicDiscreteUpdate(0.002, 0.0, [this, q_ref, tau_hold](const LeafContext& c, State& next) {
      const auto enc = EvalVectorInput(c, encoders_);
      const Eigen::VectorXd kp = (Eigen::VectorXd(7) << 900, 2500, 600, 500, 50, 50, 8).finished();
      const Eigen::VectorXd kd = (Eigen::VectorXd(7) << 10, 20, 5, 2, 0.5, 0.5, 0.05).finished();
      tau_(next.discrete()) = tau_hold + kp.cwiseProduct(q_ref - enc.head(7)) - kd.cwiseProduct(enc.tail(7));
    });
    torque_ = DeclareVectorOutputPort(
        "torque", 7, [this](const LeafContext& c, VectorRef y) { y = tau_(c.discrete_state()); },
        Dependencies::StateOnly(), {}, "joint_torque");
  }
  const VectorInputPort& encoders_port() const { return encoders_; }
  const VectorOutputPort& torque_port() const { return torque_; }

 private:
  VectorInputPort encoders_;
  VectorOutputPort torque_;
  DiscreteStateSlot<7> tau_;
};

// PDC and E17 of each frame, as a vector for the LogSink.
//
//   [ frame (BioTacFrame) ] -> FrameChannels -> [ pdc_e17 (2) ]
class FrameChannels final : public LeafSystem {
 public:
  FrameChannels() {
    frame_ = DeclareAbstractInputPort<BioTacFrame>("frame");
    channels_ = DeclareVectorOutputPort("pdc_e17", 2,
                                        [this](const LeafContext& c, VectorRef y) {
                                          const BioTacFrame& f = EvalInput(c, frame_);
                                          y << f.pdc, f.E(17);
                                        },
                                        Dependencies::AllInputs(), {"PDC", "E17"});
  }
  const AbstractInputPort<BioTacFrame>& frame_port() const { return frame_; }
  const VectorOutputPort& channels_port() const { return channels_; }

 private:
  AbstractInputPort<BioTacFrame> frame_;
  VectorOutputPort channels_;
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
  builder.Connect(plant.encoders_port(), pd.encoders_port());
  builder.Connect(pd.torque_port(), plant.torque_port());
  builder.Connect(plant.skin_state_port(), biotac.skin_state_port());
  builder.Connect(biotac.frame_port(), channels.frame_port());
  LogSinkOptions log;
  log.period = 0.01;
  log.csv_path = csv;
  auto& sink = LogOutput(builder, channels.channels_port(), "log", log);
  auto diagram = builder.Build("custom");

  SimulatorOptions options;
  options.integrator = "arkode-erk";
  options.rtol = 1e-5;
  Simulator sim(*diagram, options);
  sim.AdvanceTo(0.5);
  const LogData& data = sink.GetLog(sim.context());
  // A row every 10 ms from t = 0 to 0.5 s; the first frame arrives at t = 0, so row 1 is the first real one.
  if (data.num_rows() != 51) {
    fmt::print(stderr, "custom_diagram: expected 51 log rows in 0.5 s, got {}\n", data.num_rows());
    return 1;
  }
  const auto first = data.row(1), last = data.row(data.num_rows() - 1);
  fmt::print(
      "simulated {:.2f} s in {:.2f} s wall ({} steps): PDC {:.0f} -> {:.0f}, E17 {:.0f} -> {:.0f} counts; "
      "every 10 ms in {}\n",
      sim.time(), sim.stats().wall_s, sim.stats().steps, first[0], last[0], first[1], last[1], csv);
  // The arm sags into the slab: the skin is pressed, so the fluid pressure rises.
  if (!std::isfinite(last[0]) || !(last[0] > first[0])) {
    fmt::print(stderr, "custom_diagram: PDC did not rise ({} -> {}): the fingertip did not reach the slab\n", first[0],
               last[0]);
    return 1;
  }
  return 0;
}
