#pragma once
// The BioTac sensor as a block: the plant's skin state in, 100 Hz BioTac frames out.

#include <array>
#include <cstdint>
#include <memory>

#include "systems/framework/leaf_system.h"
#include "systems/sensors/biotac_frame.h"
#include "systems/sensors/biotac_sensor_model.h"
#include "systems/sensors/skin_state.h"

namespace palpate {

/// A discrete block around BioTacSensorModel.
///
///                       +--------------+
///   skin_state -------->| BioTacSensor |----> frame
///   (SkinState)         |              |      (BioTacFrame)
///   [fluid_pressure] -->|              |
///   (1, Pa; optional)   +--------------+
///
/// One periodic discrete update at the PAC rate (2200 Hz) samples the fluid pressure into the PAC ring; every 22nd
/// tick (t = 0, 0.01, 0.02 ... s) it also makes a frame (electrodes, PDC, TDC, TAC, the last 22 PAC samples). Both
/// live in the block's abstract state, so the output "frame" is held between frames and does not feed through from
/// the input (it breaks algebraic loops). Before the first update the frame holds the sensor's noise-free resting
/// counts (sequence 0). The update allocates nothing once the model has seen the plant's SkinMesh (pass it to the
/// constructor to build the electrode kernels up front).
///
/// With fluid_pressure_input the block has a second input, the fluid pressure alone, which the 2200 Hz PAC samples
/// read; skin_state is then read only at the 100 Hz frames. A plant whose per-patch skin state is expensive (a fine
/// sensor mesh over a coarser mechanics mesh, WamBioTacPlantConfig::dynamics_patches) computes it 22 times less
/// often that way.
///
/// Pressure knots (pressure_knot_rate_hz > 0, with fluid_pressure_input): a third input, fluid_pressure_rate (Pa/s),
/// and the update runs at the knot rate (a multiple of 100 Hz, e.g. 500) instead of 2200 Hz. Each update reads the
/// pressure and its rate (a knot); at each frame the 22 PAC samples of the last 10 ms, at the same instants as
/// without knots, are the cubic Hermite interpolant of the knots. A simulated plant then solves its contact at the
/// knots only, which at 500 Hz are the controller's ticks where it is solved anyway, instead of 2200 times a second
/// at states its integrator interpolates. The interpolant has the same order as that state interpolation (the
/// integrators' dense output is cubic Hermite too) over 2 ms: for a 150 Hz pressure oscillation it is within about
/// 3% (sensors/biotac_sensor_test.cc).
class BioTacSensor final : public LeafSystem {
 public:
  /// Most knots per frame (pressure_knot_rate_hz up to 1600 Hz).
  static constexpr int kMaxKnotsPerFrame = 16;
  /// The knot rate the simulated experiment and the emulated WAM use: the WAM's 500 Hz control ticks, where a
  /// simulated plant solves its contact anyway. A rate that does not divide the control rate puts knots between
  /// ticks, each a contact solve at an interpolated state.
  static constexpr double kDefaultKnotRateHz = 500.0;
  /// Whether pressure_knot_rate_hz is a multiple of the 100 Hz frame rate, 100 Hz to 100 kMaxKnotsPerFrame Hz (0,
  /// no knots, is not one).
  static bool IsValidKnotRate(double pressure_knot_rate_hz);

  /// Throws std::invalid_argument for a knot rate that is not a multiple of 100 Hz up to 1600 Hz or not 0, or
  /// knots without fluid_pressure_input.
  explicit BioTacSensor(const BioTacSensorModelConfig& config = {}, std::shared_ptr<const SkinMesh> mesh = nullptr,
                        bool fluid_pressure_input = false, double pressure_knot_rate_hz = 0.0);

  const AbstractInputPort<SkinState>& skin_state_port() const { return skin_port_; }
  /// Only with fluid_pressure_input (throws std::logic_error otherwise).
  const VectorInputPort& fluid_pressure_port() const;
  /// Only with pressure knots (throws std::logic_error otherwise).
  const VectorInputPort& fluid_pressure_rate_port() const;
  const AbstractOutputPort<BioTacFrame>& frame_port() const { return frame_port_; }
  // The same ports under their older names, for code not yet moved to the *_port() accessors.
  InputPort skin_state() const { return skin_port_; }
  InputPort fluid_pressure() const { return fluid_pressure_port(); }
  InputPort fluid_pressure_rate() const { return fluid_pressure_rate_port(); }
  OutputPort frame() const { return frame_port_; }
  const BioTacSensorModelConfig& config() const { return config_; }

  /// What the block keeps in its context.
  struct SensorState {
    BioTacSensorModel model;
    BioTacFrame frame;
    std::int64_t tick = 0;    ///< PAC samples taken
    SkinState pressure_only;  ///< the fluid_pressure input as a SkinState (no per-patch data), for PAC samples
    /// Pressure knots since the last frame: time (s), pressure (Pa), rate (Pa/s); [0] is the last frame's.
    std::array<double, kMaxKnotsPerFrame + 1> knot_t{}, knot_p{}, knot_dp{};
    int knots = 0;  ///< knots held
  };

 private:
  BioTacSensorModelConfig config_;
  AbstractInputPort<SkinState> skin_port_;
  VectorInputPort pressure_port_, pressure_rate_port_;  // index -1 when absent
  AbstractOutputPort<BioTacFrame> frame_port_;
  AbstractStateSlot<SensorState> state_;
};

}  // namespace palpate
