#pragma once
// EmulatedWamBioTac: the WAM and the BioTac as devices, emulated by palpate's own plant (WamBioTacPlant: the
// Simbody arm with cable drives and the skin contact with a compliant object) and sensor model (BioTacSensor),
// simulated in real time on the device's own thread. It is what `palpate deploy --device emulated` runs against,
// and what `palpate emulator` serves over the bridge (hardware/emulated/emulator_session.h). The object and its
// pose belong to the emulated world (the plant config), as they would to the real one.
//
// The simulation thread: every arm period (2 ms) of wall time it applies the latest torque command (held between
// commands, as the WAM's drives do), advances the plant and sensor diagram with the Simulator to that time, and
// publishes the encoders and the latest BioTac frame through seqlocks, so the real-time loop reads them without
// waiting. If one step takes longer than the wall time it emulates, the emulation runs late (late_steps() counts
// them) rather than skipping: the physics stays exact, the world just runs slower than real time.
// After SafeStop the emulated WAM holds its position itself (libbarrett's joint PD gains with gravity
// compensation, as the WAM's own hold would). A simulation failure becomes fault().
//
// This is the one place in hardware/ that needs plant/ (ARCHITECTURE.md): it lives alone in hardware/emulated.

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "hardware/arm_device.h"
#include "hardware/seqlock.h"
#include "hardware/stop_reason.h"
#include "hardware/tactile_device.h"
#include "systems/analysis/simulator.h"
#include "systems/sensors/biotac_sensor_model.h"

namespace palpate {

struct WamBioTacPlantConfig;

struct EmulatedWamBioTacConfig {
  /// The world: arm, object (required) and initial pose. Shared so the header needs nothing of plant/.
  std::shared_ptr<const WamBioTacPlantConfig> plant;
  BioTacSensorModelConfig sensor;
  SimulatorOptions simulator;
  double arm_period_s = 0.002;   ///< how often the emulation publishes arm states
  /// SCHED_FIFO priority tried for the simulation thread (0: do not try), below the executor's 80 so the
  /// controller's loop still wins; where refused the emulation runs at normal priority (sched_note() says so).
  int sched_fifo_priority = 70;
  /// Lockstep instead of real time, for machines that cannot simulate the contact in real time: no thread; each
  /// ReadArm() first advances the world by one arm period under the last command, in the caller's thread. The
  /// executor then runs as fast as the world allows (use OverrunPolicy::kCatchUp so no tick is skipped): the
  /// physics and the controller are exact, the timing statistics describe the emulation, not a real loop.
  bool lockstep = false;
};

class EmulatedWamBioTac final : public ArmDevice, public TactileDevice {
 public:
  explicit EmulatedWamBioTac(EmulatedWamBioTacConfig config);
  ~EmulatedWamBioTac() override;

  std::string name() const override { return "emulated"; }
  /// Builds the plant + sensor diagram and puts the arm at rest at its initial pose. Throws on a bad config.
  void Configure() override;
  /// Starts the simulation thread (the world's time 0 is now).
  void Activate() override;
  void Deactivate() override;
  const char* fault() const noexcept override { return fault_.triggered() ? fault_.detail_c_str() : nullptr; }

  int num_joints() const override { return 7; }
  bool ReadArm(ArmReading* out) noexcept override;
  bool WriteTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept override;
  void SafeStop(const char* reason) noexcept override;

  double frame_period() const override;
  bool ReadFrame(TactileReading* out) noexcept override;

  double sim_time() const { return sim_time_.load(); }
  /// Empty, or why SCHED_FIFO was refused.
  const std::string& sched_note() const { return sched_note_; }
  long steps() const { return steps_.load(); }
  long late_steps() const { return late_.load(); }
  /// Ground truth for checks: the contact wrench on the BioTac [torque; force] in B at the last step.
  Eigen::Matrix<double, 6, 1> contact_wrench_B() const;

 private:
  struct Arm {
    double t;
    double q[7], qdot[7];
  };
  struct Frame {
    BioTacFrame frame;
    double received_s;
  };
  struct Command {
    double tau[7];
  };
  struct Wrench {
    double w[6];
  };
  class World;
  void Loop() noexcept;
  /// One arm period of the world under the latest command; publishes the results. Throws on a simulation failure.
  void Step(long k);
  long lockstep_k_ = 0;
  Eigen::Matrix<double, 7, 1> q_stop_ = Eigen::Matrix<double, 7, 1>::Zero();
  bool have_stop_ = false;
  std::uint32_t last_seq_ = 0;
  double sim0_ = 0.0;

  EmulatedWamBioTacConfig config_;
  std::unique_ptr<World> world_;
  std::thread thread_;
  std::atomic<bool> quit_{false}, holding_{false};
  SeqLock<Arm> arm_;
  SeqLock<Frame> frame_;
  SeqLock<Command> command_;
  SeqLock<Wrench> wrench_;
  StopLatch fault_;
  std::atomic<double> sim_time_{0.0};
  std::atomic<long> steps_{0}, late_{0};
  std::string sched_note_;
};

}  // namespace palpate
