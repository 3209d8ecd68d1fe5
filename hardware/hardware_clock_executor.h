#pragma once
// HardwareClockExecutor: runs a purely discrete diagram against the wall clock at a fixed period (default 2 ms;
// 1 ms works), between real devices. The same controller subdiagram that the Simulator runs against the plant runs
// here between device blocks (hardware/deployment_diagram.h).
//
// The loop (a dedicated thread; libbarrett's real-time manager is only a clock around the manual one):
//
//   Start():  Configure + Activate each device, run the diagram's initialization events, open the trace
//             (Run() activates the devices in the real-time thread, after mlockall, before SCHED_FIFO and just
//             before the first release, so that a device's clock starts with the loop's)
//   for k = 0, 1, ...:                                   release time r_k = r_0 + k T (CLOCK_MONOTONIC)
//     clock_nanosleep(TIMER_ABSTIME, r_k)               absolute deadlines: no drift
//     Tick(k):
//       read devices        ArmDevice::ReadArm, TactileDevice::ReadFrame (a fault -> safe stop); each reading
//                           checked before any block sees it (SafetyMonitor::CheckArmReading, CheckTactileReading):
//                           a non-finite or impossible value is a device fault (an arm reading: the arm goes to its
//                           own hold at once, since the executor's hold would close its loop on the same readings)
//       feed the diagram    ArmDeviceSource / TactileDeviceSource state := the readings
//       time := k T; discrete updates due at tick k (all read the same state, committed together), per-step
//       updates, then the publishes due at tick k
//       evaluate outputs    ArmTorqueSink's input (the controller's torque), the force output if configured
//       safety              SafetyMonitor: torque limit (before saturation), force limit, stale frames
//       write devices       ArmDevice::WriteTorque(saturated command)
//       hand the trace row to the writer thread (lock-free ring): the executor's columns, then the diagram outputs
//       named in ExecutorOptions.trace_outputs (e.g. the supervisor's phase and its name), then a TraceSource's
//       columns (e.g. the emulated world's ground truth and lag), then the latest BioTac frame's raw channels
//       E1..E19, PDC, PAC, TDC, TAC (ExecutorOptions.trace_frame), so that the trace is also a BioTac recording
//       publish the progress snapshot (ExecutorOptions.progress: a seqlock, read by Run()'s calling thread)
//     if the tick ended after r_(k+1): an overrun; policy kSkip drops the releases that passed (time jumps to the
//     wall clock), kCatchUp runs them back to back (diagram time stays exact), kStop stops safely
//   Finish(): hand the arm to its own hold (ArmDevice::SafeStop), Deactivate devices, drain and close the trace
//
// Event timing. A periodic event (period p, offset o) is due at tick round((o + j p) / T) for j = 0, 1, ...
// Events whose period or offset is not a multiple of T are thus rounded to ticks (an event faster than the tick
// runs at most once per tick); the constructor says so once in the stats' notes. Per-step events run every tick.
//
// Safe stop. Any stop (fault, signal, request or the end of the duration) cuts the diagram off and holds the arm
// at its last position with SafetyMonitor's PD hold for hold_s, then calls ArmDevice::SafeStop. Faults: the
// safety monitor's checks, device faults, the watchdog (a thread that sees no tick start for watchdog_timeout_s;
// it also calls ArmDevice::SafeStop at once, since the loop may be stuck), an overrun under kStop, and any
// exception out of a block (caught at the tick boundary: the tick itself never lets one out).
//
// Real time. Tick() allocates nothing and does not throw (tests count its allocations). SCHED_FIFO and mlockall
// are tried where enabled; where refused the run says so once (stderr and stats.notes) and goes on.
// SIGINT and SIGTERM (while Run() is running) stop the run cleanly with reason "signal".
//
// Progress. With ExecutorOptions.progress set, Run()'s calling thread (not the real-time one) wakes every
// progress_period_s while the loop runs, copies the latest tick's snapshot (ExecutorProgress: time, force, the
// traced outputs) and calls the callback with it; the tick only writes the snapshot (a fixed-size copy).
//
// Statistics: period jitter |t_start(k) - t_start(k-1) - T|, tick compute time (the whole tick body, device reads
// and writes included) and controller compute time (the diagram's updates and outputs and the safety checks: the
// controller chain alone, without the devices, e.g. without an emulated world that a lockstep device steps in its
// ReadArm), in preallocated histograms (min, mean, p50, p99, max); overruns, missed deadlines, skipped ticks
// (hardware/executor_stats.h).

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "hardware/arm_device.h"
#include "hardware/executor_stats.h"
#include "hardware/safety_monitor.h"
#include "hardware/seqlock.h"
#include "hardware/stop_reason.h"
#include "hardware/tactile_device.h"
#include "hardware/timing_histogram.h"
#include "hardware/trace_source.h"
#include "hardware/trace_writer.h"
#include "systems/framework/context.h"
#include "systems/framework/system.h"
#include "systems/robot/robot_model.h"

namespace palpate {

class ArmDeviceSource;
class ArmTorqueSink;
class TactileDeviceSource;

enum class OverrunPolicy { kSkip, kCatchUp, kStop };

/// "skip", "catch_up", "stop"; throws std::invalid_argument listing them otherwise.
OverrunPolicy ParseOverrunPolicy(const std::string& name);

struct ExecutorDevices {
  ArmDevice* arm = nullptr;             ///< needs an ArmDeviceSource and an ArmTorqueSink in the diagram
  TactileDevice* tactile = nullptr;     ///< feeds a TactileDeviceSource if the diagram has one
  RobotModel* gravity_model = nullptr;  ///< optional: gravity compensation of the safe-stop hold (allocation-free)
  TraceSource* trace_source = nullptr;  ///< optional: more trace columns (a device's own timing, ground truth)
};

/// A root output port of the diagram recorded in every trace row: one column per element ("<port>" for a size-1
/// port, "<port>_1" .. otherwise), and for a size-1 port with a label also a text column "<port>_name"
/// (e.g. {"phase", &PhaseName}: the supervisor's phase number and name). Evaluated every tick the diagram runs;
/// during the safe stop the row keeps the values of the last such tick.
struct TraceOutput {
  std::string port;
  ColumnLabel label = nullptr;
};

/// What the loop reports to ExecutorOptions.progress: the latest tick's time and values.
struct ExecutorProgress {
  static constexpr int kMaxOutputs = 8;
  double t_s = 0.0;         ///< diagram time of the tick (s)
  std::int64_t tick = 0;    ///< its index
  double duration_s = 0.0;  ///< the run's duration (s); 0: until stopped
  double force_N = 0.0;     ///< ExecutorOptions.force_output's value (NaN without one)
  bool stopping = false;    ///< the safe stop has begun
  int num_outputs = 0;      ///< the first value of each trace output (ExecutorOptions.trace_outputs), in order
  std::array<double, kMaxOutputs> outputs{};
};

/// Called in Run()'s calling thread, never in the real-time one (it may print, allocate, take its time).
using ProgressCallback = std::function<void(const ExecutorProgress&)>;

/// A hook called in the real-time thread at the start (phase 0) and end (phase 1) of every tick body: lets a
/// test count allocations inside the real RT thread. Must itself not allocate.
using TickHook = void (*)(void* user, int phase);

struct ExecutorOptions {
  double period_s = 0.002;
  OverrunPolicy overrun_policy = OverrunPolicy::kSkip;
  int sched_fifo_priority = 80;      ///< 0: do not try SCHED_FIFO
  bool lock_memory = true;           ///< try mlockall(MCL_CURRENT | MCL_FUTURE) for the run
  double watchdog_timeout_s = 0.05;  ///< <= 0: no watchdog
  double hold_s = 0.1;               ///< safe-stop PD hold before ArmDevice::SafeStop (s)
  std::string trace_csv_path;        ///< empty: no trace
  int trace_every = 1;               ///< a trace row every n ticks
  /// Diagram outputs added to the trace (see TraceOutput). A missing or non-vector port is an error at construction.
  std::vector<TraceOutput> trace_outputs;
  /// With a tactile device: the latest frame's raw channels in every trace row, as a BioTac recording names them
  /// (E1..E19, PDC, PAC (the frame's first PAC sample, as a recording keeps PAC at the frame rate), TDC, TAC;
  /// systems/sensors/biotac_recording.h). NaN before the first frame.
  bool trace_frame = true;
  /// Run(): called every progress_period_s (wall clock) from the calling thread while the loop runs; empty: none.
  ProgressCallback progress;
  double progress_period_s = 1.0;
  bool handle_signals = true;  ///< SIGINT/SIGTERM stop Run() cleanly
  /// A root output port (vector, size 3: its norm; size 1: its value, N) checked against the force limit. Empty:
  /// no force check.
  std::string force_output;
  /// A root output port (vector, one value per joint) of a torque limiter inside the controller: nonzero where a
  /// joint asked for more than its limit before the limiter clipped it (TorqueLimiter's "saturated", exported by
  /// BuildDeploymentDiagram). Used by the torque-limit check if the diagram has it; ignored if not.
  std::string saturation_output = "saturated";
  /// Safety limits; default for a 7-joint arm: SafetyLimits::ForWam(DefaultWamConfig()). Required for other arms.
  std::optional<SafetyLimits> safety;
  TickHook tick_hook = nullptr;
  void* tick_hook_user = nullptr;
  bool quiet = false;  ///< do not print notes to stderr
};

class HardwareClockExecutor {
 public:
  /// Validates the diagram and the devices; allocates everything the ticks need. Throws std::invalid_argument
  /// naming the block for continuous state or witness functions (only discrete diagrams run on hardware), and
  /// naming what is missing when device blocks and devices do not match.
  HardwareClockExecutor(const System& diagram, ExecutorDevices devices, ExecutorOptions options = {});
  ~HardwareClockExecutor();
  HardwareClockExecutor(const HardwareClockExecutor&) = delete;
  HardwareClockExecutor& operator=(const HardwareClockExecutor&) = delete;

  /// Runs for duration_s (<= 0: until stopped) on a real-time thread, then returns the statistics. Throws only
  /// before the loop starts (device configuration or activation, initialization events, trace file).
  ExecutorStats Run(double duration_s);

  // --- Manual execution (tests, offline stepping): the same ticks without the clock -------------------------------
  void Start(double duration_s = 0.0);
  /// Runs the next tick now. False once the run has ended (after the safe-stop hold). Never throws or allocates.
  bool Tick() noexcept;
  ExecutorStats Finish();

  /// Asks the loop to stop (any thread, allocation-free).
  void RequestStop() noexcept;
  bool running() const { return started_; }

  const Context& context() const { return *context_; }
  Context& mutable_context() { return *context_; }
  const ExecutorOptions& options() const { return options_; }
  const SafetyMonitor* safety() const { return safety_.get(); }
  const StopLatch& stop_latch() const { return latch_; }
  /// Ticks run so far (diagram evaluated) and the current tick index (release count).
  std::int64_t ticks_run() const { return ticks_run_; }
  /// The last torque written to the arm (after saturation, or the hold torque).
  const Eigen::VectorXd& last_torque() const { return tau_; }
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  void StartImpl(double duration_s, bool activate);
  void ActivateDevices();
  bool RunTick(std::int64_t k, double period_us) noexcept;
  void TickBody(std::int64_t k) noexcept;
  void RunDiagram(std::int64_t k, double t);
  void BeginSafeStop(double t) noexcept;
  void Trigger(StopReason reason, const char* detail) noexcept;
  void LogRow(std::int64_t k, double period_us, double compute_us) noexcept;
  void PublishProgress(std::int64_t k) noexcept;
  void RealTimeLoop() noexcept;
  void WatchdogLoop() noexcept;
  void Note(std::string text);

  const System& diagram_;
  ExecutorDevices devices_;
  ExecutorOptions options_;
  std::unique_ptr<Context> context_;
  const ArmDeviceSource* arm_source_ = nullptr;
  const TactileDeviceSource* tactile_source_ = nullptr;
  const ArmTorqueSink* torque_sink_ = nullptr;
  int force_output_ = -1;
  int saturation_output_ = -1;
  std::vector<int> trace_ports_;  // output port per TraceOutput
  std::vector<int> trace_port_size_;
  std::vector<double> trace_values_;  // their latest values, one per value column
  std::vector<std::string> trace_columns_;
  std::vector<ColumnLabel> trace_labels_;
  int trace_source_columns_ = 0;
  int trace_frame_column_ = -1;  // first raw BioTac column of the row; -1: none
  std::unique_ptr<SafetyMonitor> safety_;
  std::vector<std::string> notes_;

  // Event schedule: for each periodic event, its next occurrence j and that occurrence's tick.
  std::vector<EventRef> periodic_, due_;
  std::vector<double> event_period_, event_offset_;
  std::vector<std::int64_t> next_j_, next_tick_;

  // Per-tick buffers (preallocated).
  ArmReading arm_reading_;
  TactileReading tactile_reading_;
  Eigen::VectorXd tau_, q_hold_;
  std::vector<double> row_;
  double frame_age_ms_ = 0.0, force_ = 0.0;

  // Run state.
  bool started_ = false;
  std::int64_t duration_ticks_ = 0;  // 0: unlimited
  std::int64_t next_k_ = 0;
  std::int64_t ticks_run_ = 0;
  bool stopping_ = false, done_ = false, arm_faulted_ = false;
  double stop_t_ = 0.0;
  StopLatch latch_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<std::int64_t> heartbeat_{0};
  std::atomic<bool> loop_running_{false};
  std::atomic<bool> loop_finished_{false};
  SeqLock<ExecutorProgress> progress_;
  ExecutorProgress progress_row_;    // the tick's snapshot, filled in place
  std::vector<int> progress_value_;  // index into trace_values_ of each trace output's first value
  std::atomic<bool> watchdog_quit_{false};
  TimingHistogram jitter_, compute_, controller_;
  ExecutorStats stats_;
  std::unique_ptr<TraceWriter> trace_;
  std::vector<Device*> lifecycle_;       // distinct devices, in activation order
  std::string arm_name_, tactile_name_;  // for fault details, named without allocating in a tick
  std::string activate_error_;           // Run(): why activation in the real-time thread failed
};

}  // namespace palpate
