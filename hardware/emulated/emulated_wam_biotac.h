#pragma once
// EmulatedWamBioTac: the WAM and the BioTac as devices, emulated by palpate's own plant (WamBioTacPlant: the
// Simbody arm with cable drives and the skin contact with a compliant object) and sensor model (BioTacSensor),
// simulated in real time on the device's own thread. It is what `palpate deploy --device emulated` runs against,
// and what `palpate emulator` serves over the bridge (hardware/emulated/emulator_session.h). The object and its
// pose belong to the emulated world (the plant config), as they would to the real one.
//
// The simulation thread: every arm period (2 ms) it applies the latest torque command (held between commands, as
// the WAM's drives do), advances the plant and sensor diagram with the Simulator by that period, and publishes the
// encoders and the latest BioTac frame through seqlocks, so the real-time loop reads them without waiting. It
// steps when the command for the period arrives (sync_to_commands, the default: the controller's loop clocks the
// arm, as libbarrett's does the WAM's), or at the latest half a period after the wall time the step stands for. If one step takes longer than the wall time it emulates, the emulation runs late rather than skipping:
// the physics stays exact, the world just runs slower than real time. That lateness is measured and reported, not
// hidden: every step records its compute time and its lag (the wall time at which the state of world time t was
// published, minus the wall time t stands for); stats() gives steps, late steps, the lag's max and where it
// occurred, and the step times' p50/p99/max. A lag above max_lag_s makes the device fault with a message that says
// the emulation fell behind real time (the executor then stops with device_fault, and that message as its detail),
// since a controller fed states that old is no longer tested at its period. The real world does not stop on a
// fault: the emulation thread goes on stepping, and after SafeStop the arm holds itself.
// After SafeStop the emulated WAM holds its position itself (libbarrett's joint PD gains with gravity
// compensation, as the WAM's own hold would). A simulation failure becomes fault(). WriteTorque acts as the WAM's
// own safety: a torque that is not finite is a fault (and the arm holds), a finite one is limited to the joint's
// continuous torque (WamConfig::continuous_torque; stats().clamped_commands counts them).
//
// This is the one place in hardware/ that needs plant/ (docs/architecture.md): it lives alone in hardware/emulated.

#include <semaphore.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "hardware/arm_device.h"
#include "hardware/seqlock.h"
#include "hardware/stop_reason.h"
#include "hardware/tactile_device.h"
#include "hardware/timing_histogram.h"
#include "hardware/trace_source.h"
#include "systems/analysis/simulator.h"
#include "systems/sensors/biotac_sensor.h"
#include "systems/sensors/biotac_sensor_model.h"

namespace palpate {

struct WamBioTacPlantConfig;

struct EmulatedWamBioTacConfig {
  /// The world: arm, object (required) and initial pose. Shared so the header needs nothing of plant/.
  std::shared_ptr<const WamBioTacPlantConfig> plant;
  BioTacSensorModelConfig sensor;
  /// The sensor's pressure knots (BioTacSensor; Scenario::pac_knot_rate_hz): PAC interpolated between the plant's
  /// pressure at this rate instead of a contact solve at each of the 2200 PAC samples; 0: a solve at each.
  double pac_knot_rate_hz = BioTacSensor::kDefaultKnotRateHz;
  SimulatorOptions simulator;
  /// The world's step: how often the emulation publishes arm states. Set it to the controller's period (`palpate
  /// deploy` does): in lockstep each ReadArm advances the world by exactly this much.
  double arm_period_s = 0.002;
  /// SCHED_FIFO priority tried for the simulation thread (0: do not try), below the executor's 80 so the
  /// controller's loop still wins; where refused the emulation runs at normal priority (sched_note() says so).
  int sched_fifo_priority = 70;
  /// Real time: step the world when the controller's command for the period arrives (the WAM applies a torque on
  /// receipt; libbarrett's loop clocks the arm), at the latest half a period after the wall time the step stands
  /// for (then with the held command). The world's clock is locked to the first command, so the state of world
  /// time k T is ready before tick k reads it whatever the phase start-up left between this thread and the
  /// controller's loop, as in the simulation (where tick k sees the plant at k T).
  /// false: a free-running clock from Activate() on, whose phase against the controller's loop is arbitrary: up
  /// to two periods of loop delay (tick k reading the state of (k - 1) T, its command applied from (k + 1) T).
  bool sync_to_commands = true;
  /// Lockstep instead of real time, for machines that cannot simulate the contact in real time: no thread; each
  /// ReadArm() first advances the world by one arm period under the last command, in the caller's thread. The
  /// executor then runs as fast as the world allows (use OverrunPolicy::kCatchUp so no tick is skipped): the
  /// physics and the controller are exact, the timing statistics describe the emulation, not a real loop.
  bool lockstep = false;
  /// Real time only: the largest lag behind the wall clock the emulation may reach before it faults (s); <= 0: no
  /// limit (the lag is still measured). The default is one frame period of a 100 Hz BioTac (five 2 ms ticks):
  /// below the executor's 30 ms stale-frame limit, so a world falling behind says why instead of looking like a
  /// stale sensor, and small enough that the controller is still tested against a world near its own time (a
  /// soft object's contact onset fed 15-20 ms old states bounced the finger off long enough to lose contact).
  double max_lag_s = 0.010;
};

/// What the emulation measured about itself during a run (stats()).
struct EmulationStats {
  bool lockstep = false;
  long steps = 0;
  long late_steps = 0;        ///< steps that started more than one arm period after their due wall time
  long commanded_steps = 0;   ///< sync_to_commands: steps a command started (the others held the last one)
  long clamped_commands = 0;  ///< torque commands limited to the joints' continuous torques (WriteTorque)
  double max_lag_ms = 0.0;    ///< largest lag of a published state behind the wall clock
  double max_lag_at_s = 0.0;  ///< the world time where it occurred
  double final_lag_ms = 0.0;
  double sim_time_s = 0.0;     ///< world time simulated since Activate()
  TimingSummary step_compute;  ///< wall time of one arm period of the world (us)
};

/// Also a TraceSource: the executor's trace gets the world's time, its lag, the step time and the ground-truth
/// contact (normal force and the object's normal under the fingertip, for the facet tilt error).
class EmulatedWamBioTac final : public ArmDevice, public TactileDevice, public TraceSource {
 public:
  explicit EmulatedWamBioTac(EmulatedWamBioTacConfig config);
  ~EmulatedWamBioTac() override;

  std::string name() const override { return "emulated"; }
  const EmulatedWamBioTacConfig& config() const { return config_; }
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
  /// Real time: waits until the simulation thread has published a state (arm state, frame and truth) or faulted,
  /// or CLOCK_MONOTONIC reaches until_s (seconds); true if it did. A wake-up, not a count: the posts of the states
  /// published since the last wait are taken too, so read ReadArm() to see whether the state is the one waited for.
  /// For one waiter (ServeEmulator's loop, which waits for the state a command started). Allocation-free.
  bool WaitPublished(double until_s) noexcept;
  long steps() const { return steps_.load(); }
  long late_steps() const { return late_.load(); }
  /// The measurements of the last activation; consistent once Deactivate() has returned.
  EmulationStats stats() const;

  /// TraceSource: emu_t_s, emu_lag_ms, emu_step_us, true_normal_force_N, true_normal_W_x/_y/_z (the object's normal
  /// under the contact), true_facet_z_W_x/_y/_z (the facet normal of the links' true pose).
  std::vector<std::string> trace_columns() const override;
  void FillTraceRow(double* out) const noexcept override;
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
  struct Truth {
    double t = 0, lag_ms = 0, step_us = 0, normal_force = 0;
    double n_W[3] = {0, 0, 1};     // the object's normal under the contact
    double z_P_W[3] = {0, 0, -1};  // the true facet normal (the links' pose, not the encoders')
  };
  class World;
  void Loop() noexcept;
  /// One arm period of the world under the latest command; publishes the results. Throws on a simulation failure.
  void Step(long k);
  /// Records step k's compute time and lag (wall time at publication minus the wall time it stands for; both s)
  /// and faults when the lag passes max_lag_s.
  void Measure(long k, double step_s, double lag_s) noexcept;
  long lockstep_k_ = 0;
  Eigen::Matrix<double, 7, 1> q_stop_ = Eigen::Matrix<double, 7, 1>::Zero();
  bool have_stop_ = false;
  std::uint32_t last_seq_ = 0;
  double sim0_ = 0.0;

  EmulatedWamBioTacConfig config_;
  std::unique_ptr<World> world_;
  std::thread thread_;
  std::atomic<bool> quit_{false}, holding_{false};
  sem_t command_posted_;  // WriteTorque posts it: the simulation thread's trigger (sync_to_commands)
  sem_t published_;       // the simulation thread posts it per state published and on a fault: WaitPublished
  SeqLock<Arm> arm_;
  SeqLock<Frame> frame_;
  SeqLock<Command> command_;
  SeqLock<Wrench> wrench_;
  SeqLock<Truth> truth_;
  Truth pending_;              // Step's ground truth, published by Measure
  TimingHistogram step_hist_;  // written by the stepping thread only
  double max_lag_s_ = 0.0, max_lag_at_ = 0.0, last_lag_s_ = 0.0, last_step_s_ = 0.0;
  StopLatch fault_;
  std::atomic<double> sim_time_{0.0};
  std::atomic<long> steps_{0}, late_{0}, commanded_{0}, clamped_{0};
  std::string sched_note_;
};

}  // namespace palpate
