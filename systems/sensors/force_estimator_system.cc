#include "systems/sensors/force_estimator_system.h"

#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

ForceEstimatorSystem::ForceEstimatorSystem(const ForceEstimatorConfig& config, double frame_period) {
  if (!(frame_period > 0)) {
    throw std::invalid_argument(
        fmt::format("ForceEstimatorSystem: frame_period = {} s must be positive", frame_period));
  }
  state_ = DeclareAbstractState(EstimatorState{ForceEstimator(config), -1});
  frame_port_ = DeclareAbstractInputPort<BioTacFrame>("frame");
  DeclarePeriodicDiscreteUpdate(frame_period, 0.0, [this](const LeafContext& c, State& next) {
    const BioTacFrame& f = EvalInput(c, frame_port_);
    EstimatorState& s = next.abstract(state_);
    // Only new frames count toward the tare (the update may run more often than frames arrive).
    if (static_cast<std::int64_t>(f.sequence) == s.last_sequence) return;
    s.last_sequence = f.sequence;
    s.estimator.Update(f);
  });
  const std::vector<std::string> xyz = {"x", "y", "z"};
  force_B_port_ = DeclareVectorOutputPort(
      "force_B", 3,
      [this](const LeafContext& c, VectorRef y) {
        y = c.abstract_state(state_).estimator.Evaluate(EvalInput(c, frame_port_)).F_B;
      },
      Dependencies::All(), xyz, "force");
  force_P_port_ = DeclareVectorOutputPort(
      "force_P", 3,
      [this](const LeafContext& c, VectorRef y) {
        y = c.abstract_state(state_).estimator.Evaluate(EvalInput(c, frame_port_)).F_P;
      },
      Dependencies::All(), xyz, "force");
}

}  // namespace palpate
