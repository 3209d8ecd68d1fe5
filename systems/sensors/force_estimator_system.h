#pragma once
// The seed paper's force estimator as a block: BioTac frames in, force vectors out.

#include <cstdint>

#include "systems/framework/leaf_system.h"
#include "systems/sensors/biotac_frame.h"
#include "systems/sensors/force_estimator.h"

namespace palpate {

/// A block around ForceEstimator (F = diag(S) N (E_rest - E), NORMAL AND TANGENTIAL FORCE EXTRACTION).
///
///                 +----------------------+----> force_B  (vector<3> force, N, sensor frame B)
///   frame ------->| ForceEstimatorSystem |
///   (BioTacFrame) +----------------------+----> force_P  (vector<3> force, N, facet frame P)
///
/// F is the force the fingertip applies to the object (ForceEstimate). The outputs feed through from the frame (no
/// delay) with the tare held in the block's state; a periodic update at frame_period feeds each new frame (a new
/// sequence number) to the tare, so E_rest is the mean of the first tare_frames frames. The outputs are zero until
/// then. Allocates nothing per update or evaluation.
class ForceEstimatorSystem final : public LeafSystem {
 public:
  /// Throws std::invalid_argument like ForceEstimator (no calibration, bad tare settings) or for a period <= 0.
  explicit ForceEstimatorSystem(const ForceEstimatorConfig& config, double frame_period = 0.01);

  const AbstractInputPort<BioTacFrame>& frame_port() const { return frame_port_; }
  const VectorOutputPort& force_B_port() const { return force_B_port_; }
  const VectorOutputPort& force_P_port() const { return force_P_port_; }
  // The same ports under their older names, for code not yet moved to the *_port() accessors.
  InputPort frame() const { return frame_port_; }
  OutputPort force_B() const { return force_B_port_; }
  OutputPort force_P() const { return force_P_port_; }

  struct EstimatorState {
    ForceEstimator estimator;
    std::int64_t last_sequence = -1;  ///< sequence of the last frame fed to the tare
  };

 private:
  AbstractInputPort<BioTacFrame> frame_port_;
  VectorOutputPort force_B_port_, force_P_port_;
  AbstractStateSlot<EstimatorState> state_;
};

}  // namespace palpate
