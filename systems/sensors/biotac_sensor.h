#pragma once
// The BioTac sensor as a block: the plant's skin state in, 100 Hz BioTac frames out.

#include <cstdint>
#include <memory>

#include "systems/framework/leaf_system.h"
#include "systems/sensors/biotac_frame.h"
#include "systems/sensors/biotac_sensor_model.h"
#include "systems/sensors/skin_state.h"

namespace palpate {

/// A discrete block around BioTacSensorModel.
///
///                   +--------------+
///   skin_state ---->| BioTacSensor |----> frame
///   (SkinState)     +--------------+      (BioTacFrame)
///
/// One periodic discrete update at the PAC rate (2200 Hz) samples the fluid pressure into the PAC ring; every 22nd
/// tick (t = 0, 0.01, 0.02 ... s) it also makes a frame (electrodes, PDC, TDC, TAC, the last 22 PAC samples). Both
/// live in the block's abstract state, so the output "frame" is held between frames and does not feed through from
/// the input (it breaks algebraic loops). Before the first update the frame holds the sensor's noise-free resting
/// counts (sequence 0). The update allocates nothing once the model has seen the plant's SkinMesh (pass it to the
/// constructor to build the electrode kernels up front).
class BioTacSensor final : public LeafSystem {
 public:
  explicit BioTacSensor(const BioTacSensorModelConfig& config = {}, std::shared_ptr<const SkinMesh> mesh = nullptr);

  InputPort skin_state() const { return input(skin_port_); }
  OutputPort frame() const { return output(frame_port_); }
  const BioTacSensorModelConfig& config() const { return config_; }

  /// What the block keeps in its context.
  struct SensorState {
    BioTacSensorModel model;
    BioTacFrame frame;
    std::int64_t tick = 0;  ///< PAC samples taken
  };

 private:
  BioTacSensorModelConfig config_;
  int skin_port_ = -1, frame_port_ = -1;
};

}  // namespace palpate
