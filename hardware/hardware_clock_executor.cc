#include "hardware/hardware_clock_executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "hardware/arm_device_source.h"
#include "hardware/arm_torque_sink.h"
#include "hardware/realtime_platform.h"
#include "hardware/tactile_device_source.h"
#include "systems/framework/compiled_model.h"
#include "systems/framework/leaf_system.h"
#include "systems/sensors/biotac_recording.h"

namespace palpate {
namespace {

using realtime::MonotonicNs;
using realtime::StopSignals;

// "Say so once": each platform refusal is printed once per process.
std::atomic<bool> g_said_fifo{false}, g_said_mlock{false};

}  // namespace

OverrunPolicy ParseOverrunPolicy(const std::string& name) {
  if (name == "skip") return OverrunPolicy::kSkip;
  if (name == "catch_up") return OverrunPolicy::kCatchUp;
  if (name == "stop") return OverrunPolicy::kStop;
  throw std::invalid_argument(fmt::format("unknown overrun policy '{}': use skip, catch_up or stop", name));
}

HardwareClockExecutor::HardwareClockExecutor(const System& diagram, ExecutorDevices devices, ExecutorOptions options)
    : diagram_(diagram), devices_(devices), options_(std::move(options)) {
  if (!(options_.period_s >= 1e-4 && options_.period_s <= 1.0))
    throw std::invalid_argument(
        fmt::format("HardwareClockExecutor: period_s = {} s; use a period between 0.1 ms and 1 s "
                    "(default 2 ms)",
                    options_.period_s));
  if (options_.trace_every < 1) throw std::invalid_argument("HardwareClockExecutor: trace_every must be >= 1");
  context_ = diagram.CreateDefaultContext();
  const CompiledModel& m = context_->model();
  for (const LeafSlot& s : m.leaves) {
    if (s.xc_size > 0)
      throw std::invalid_argument(fmt::format(
          "HardwareClockExecutor: block '{}' has continuous state ({} states); only purely discrete diagrams run on "
          "the hardware clock (discretize the block, or run the diagram with the Simulator)",
          s.path, s.xc_size));
    if (!s.system->witnesses().empty())
      throw std::invalid_argument(fmt::format(
          "HardwareClockExecutor: block '{}' declares witness function '{}'; the hardware clock cannot localize zero "
          "crossings (use a periodic discrete update that tests the condition instead)",
          s.path, s.system->witnesses().front().name));
    auto take = [&](auto* found, auto*& slot, const char* what) {
      if (found == nullptr) return;
      if (slot != nullptr)
        throw std::invalid_argument(
            fmt::format("HardwareClockExecutor: the diagram has two {} blocks ('{}' and "
                        "another); use one",
                        what, s.path));
      slot = found;
    };
    take(dynamic_cast<const ArmDeviceSource*>(s.system), arm_source_, "ArmDeviceSource");
    take(dynamic_cast<const TactileDeviceSource*>(s.system), tactile_source_, "TactileDeviceSource");
    take(dynamic_cast<const ArmTorqueSink*>(s.system), torque_sink_, "ArmTorqueSink");
  }
  ArmDevice* arm = devices_.arm;
  if ((arm_source_ != nullptr || torque_sink_ != nullptr) && arm == nullptr)
    throw std::invalid_argument(
        "HardwareClockExecutor: the diagram has arm device blocks but no ArmDevice was given "
        "(ExecutorDevices.arm)");
  if (arm != nullptr && (arm_source_ == nullptr || torque_sink_ == nullptr))
    throw std::invalid_argument(
        "HardwareClockExecutor: an ArmDevice was given but the diagram lacks an "
        "ArmDeviceSource and an ArmTorqueSink (build it with BuildDeploymentDiagram)");
  if (tactile_source_ != nullptr && devices_.tactile == nullptr)
    throw std::invalid_argument(
        "HardwareClockExecutor: the diagram has a TactileDeviceSource but no TactileDevice was "
        "given (ExecutorDevices.tactile)");
  const int n = arm ? arm->num_joints() : 0;
  if (arm != nullptr) {
    if (arm_source_->num_joints() != n || torque_sink_->num_joints() != n)
      throw std::invalid_argument(
          fmt::format("HardwareClockExecutor: the arm device '{}' has {} joints but the "
                      "diagram's device blocks have {} and {}",
                      arm->name(), n, arm_source_->num_joints(), torque_sink_->num_joints()));
    SafetyLimits limits;
    if (options_.safety)
      limits = *options_.safety;
    else if (n == 7)
      limits = SafetyLimits::ForWam(DefaultWamConfig());
    else
      throw std::invalid_argument(
          fmt::format("HardwareClockExecutor: give ExecutorOptions.safety for the {}-joint "
                      "arm '{}' (defaults exist only for the 7-joint WAM)",
                      n, arm->name()));
    if (limits.torque_limit.size() != n)
      throw std::invalid_argument(fmt::format("HardwareClockExecutor: SafetyLimits has {} torque limits for {} joints",
                                              limits.torque_limit.size(), n));
    if (devices_.tactile == nullptr) limits.require_tactile = false;
    safety_ = std::make_unique<SafetyMonitor>(limits, devices_.tactile ? devices_.tactile->frame_period() : 0.01);
  } else if (devices_.tactile != nullptr) {
    SafetyLimits limits = options_.safety ? *options_.safety : SafetyLimits::Uniform(1, 1.0, 0.0, 0.0);
    safety_ = std::make_unique<SafetyMonitor>(limits, devices_.tactile->frame_period());
  }
  if (!options_.force_output.empty()) {
    for (int i = 0; i < diagram.num_output_ports(); ++i)
      if (diagram.output_description(i).name == options_.force_output) force_output_ = i;
    if (force_output_ < 0)
      throw std::invalid_argument(
          fmt::format("HardwareClockExecutor: ExecutorOptions.force_output '{}' is not an "
                      "output port of '{}'",
                      options_.force_output, diagram.name()));
    const PortDescription& d = diagram.output_description(force_output_);
    if (d.kind != PortKind::kVector || (d.size != 1 && d.size != 3))
      throw std::invalid_argument(
          fmt::format("HardwareClockExecutor: force output '{}' is {}; it must be a vector "
                      "of size 3 (a force) or 1 (its magnitude)",
                      d.name, d.Describe()));
  }

  if (!options_.saturation_output.empty() && arm != nullptr) {
    for (int i = 0; i < diagram.num_output_ports(); ++i) {
      const PortDescription& d = diagram.output_description(i);
      if (d.name == options_.saturation_output && d.kind == PortKind::kVector && d.size == n) saturation_output_ = i;
    }
  }

  // Event schedule, and the rounding note.
  const double T = options_.period_s;
  periodic_ = m.periodic_events;
  for (const EventRef& e : periodic_) {
    const EventDeclaration& ev = m.leaves[e.leaf].system->events()[e.event];
    event_period_.push_back(ev.period);
    event_offset_.push_back(ev.offset);
    if (!(ev.period > 0.0))
      throw std::invalid_argument(fmt::format("HardwareClockExecutor: block '{}' has a periodic event with period {}",
                                              m.leaves[e.leaf].path, ev.period));
    const double r = ev.period / T, ro = ev.offset / T;
    if (std::abs(r - std::round(r)) > 1e-9 * std::max(1.0, r) ||
        std::abs(ro - std::round(ro)) > 1e-9 * std::max(1.0, ro))
      Note(fmt::format(
          "block '{}': event period {} s / offset {} s is not a multiple of the {} s tick; its "
          "occurrences are rounded to the nearest tick{}",
          m.leaves[e.leaf].path, ev.period, ev.offset, T, ev.period < T ? " and it runs at most once per tick" : ""));
  }
  next_j_.assign(periodic_.size(), 0);
  next_tick_.assign(periodic_.size(), 0);
  due_.resize(periodic_.size() + m.per_step_events.size());

  arm_reading_.q = Eigen::VectorXd::Zero(n);
  arm_reading_.qdot = Eigen::VectorXd::Zero(n);
  tau_ = Eigen::VectorXd::Zero(n);
  q_hold_ = Eigen::VectorXd::Zero(n);

  // Trace columns: the executor's, the traced outputs, the trace source's.
  trace_columns_ = {"t_s", "tick", "period_us", "compute_us", "stopping", "frame_seq", "frame_age_ms", "force_N"};
  for (int i = 1; i <= n; ++i) trace_columns_.push_back(fmt::format("q{}", i));
  for (int i = 1; i <= n; ++i) trace_columns_.push_back(fmt::format("qdot{}", i));
  for (int i = 1; i <= n; ++i) trace_columns_.push_back(fmt::format("tau{}", i));
  trace_labels_.assign(trace_columns_.size(), nullptr);
  for (const TraceOutput& t : options_.trace_outputs) {
    int port = -1;
    for (int i = 0; i < diagram.num_output_ports(); ++i)
      if (diagram.output_description(i).name == t.port) port = i;
    if (port < 0)
      throw std::invalid_argument(
          fmt::format("HardwareClockExecutor: ExecutorOptions.trace_outputs '{}' is not an "
                      "output port of '{}'",
                      t.port, diagram.name()));
    const PortDescription& d = diagram.output_description(port);
    if (d.kind != PortKind::kVector)
      throw std::invalid_argument(
          fmt::format("HardwareClockExecutor: trace output '{}' is {}; only vector outputs "
                      "can be traced",
                      t.port, d.Describe()));
    if (t.label != nullptr && d.size != 1)
      throw std::invalid_argument(
          fmt::format("HardwareClockExecutor: trace output '{}' has a label but {} values; "
                      "labels are for size-1 outputs",
                      t.port, d.size));
    trace_ports_.push_back(port);
    trace_port_size_.push_back(d.size);
    progress_value_.push_back(static_cast<int>(trace_columns_.size()) - (8 + 3 * n));
    for (int i = 0; i < d.size; ++i) {
      trace_columns_.push_back(d.size == 1 ? t.port : fmt::format("{}_{}", t.port, i + 1));
      trace_labels_.push_back(nullptr);
    }
    if (t.label != nullptr) {
      trace_columns_.push_back(t.port + "_name");
      trace_labels_.push_back(t.label);
    }
  }
  trace_values_.assign(trace_columns_.size() - static_cast<std::size_t>(8 + 3 * n), std::nan(""));
  if (devices_.trace_source != nullptr) {
    std::vector<std::string> extra = devices_.trace_source->trace_columns();
    trace_source_columns_ = static_cast<int>(extra.size());
    for (auto& c : extra) {
      trace_columns_.push_back(std::move(c));
      trace_labels_.push_back(nullptr);
    }
  }
  if (devices_.tactile != nullptr && options_.trace_frame) {
    trace_frame_column_ = static_cast<int>(trace_columns_.size());
    for (const std::string& c : BioTacRecording::RequiredColumns())
      if (c != "t_s") {
        trace_columns_.push_back(c);
        trace_labels_.push_back(nullptr);
      }
  }
  if (progress_value_.size() > static_cast<std::size_t>(ExecutorProgress::kMaxOutputs))
    progress_value_.resize(static_cast<std::size_t>(ExecutorProgress::kMaxOutputs));
  if (!options_.trace_csv_path.empty() && static_cast<int>(trace_columns_.size()) > TraceWriter::kMaxColumns)
    throw std::invalid_argument(
        fmt::format("HardwareClockExecutor: the trace would have {} columns, at most {} are "
                    "supported (trace fewer outputs)",
                    trace_columns_.size(), TraceWriter::kMaxColumns));
  row_.assign(trace_columns_.size(), 0.0);

  if (arm != nullptr) arm_name_ = arm->name();
  if (devices_.tactile != nullptr) tactile_name_ = devices_.tactile->name();
  if (arm != nullptr) lifecycle_.push_back(arm);
  if (devices_.tactile != nullptr) {
    Device* d = devices_.tactile;
    if (arm == nullptr || d != static_cast<Device*>(arm)) lifecycle_.push_back(d);
  }
}

HardwareClockExecutor::~HardwareClockExecutor() {
  if (started_) {
    try {
      Finish();
    } catch (...) {}
  }
}

void HardwareClockExecutor::Note(std::string text) {
  for (const auto& n : notes_)
    if (n == text) return;
  if (!options_.quiet) std::fprintf(stderr, "palpate hardware: %s\n", text.c_str());
  notes_.push_back(std::move(text));
}

void HardwareClockExecutor::Start(double duration_s) { StartImpl(duration_s, /*activate=*/true); }

void HardwareClockExecutor::ActivateDevices() {
  std::size_t up = 0;
  try {
    for (Device* d : lifecycle_) {
      d->Activate();
      ++up;
    }
  } catch (...) {
    for (std::size_t i = 0; i < up; ++i) lifecycle_[i]->Deactivate();
    throw;
  }
}

void HardwareClockExecutor::StartImpl(double duration_s, bool activate) {
  if (started_) throw std::logic_error("HardwareClockExecutor::Start: already started; call Finish() first");
  const double T = options_.period_s;
  duration_ticks_ = duration_s > 0.0 ? std::max<std::int64_t>(1, std::llround(duration_s / T)) : 0;
  next_k_ = 0;
  ticks_run_ = 0;
  stopping_ = done_ = arm_faulted_ = false;
  stop_requested_.store(false);
  latch_.Reset();
  jitter_.Clear();
  compute_.Clear();
  controller_.Clear();
  stats_ = ExecutorStats{};
  stats_.period_s = T;
  // A signal recorded while a caller's own StopSignals are installed is for this run (it came during set-up).
  if (!StopSignals::Installed()) StopSignals::Clear();

  // Devices: configure each once, then activate them (here for manual ticks; Run() activates them in its
  // real-time thread just before the first release); on failure deactivate what was brought up.
  std::size_t up = 0;
  try {
    for (Device* d : lifecycle_) {
      d->Configure();
      ++up;
    }
    if (activate) ActivateDevices();
  } catch (...) {
    for (std::size_t i = 0; i < up; ++i) lifecycle_[i]->Deactivate();
    throw;
  }

  context_->SetTime(0.0);
  context_->RunInitializationEvents();
  for (std::size_t i = 0; i < periodic_.size(); ++i) {
    next_j_[i] = 0;
    next_tick_[i] = std::llround(event_offset_[i] / T);
  }
  if (safety_) safety_->Reset(0.0);

  std::fill(trace_values_.begin(), trace_values_.end(), std::nan(""));
  if (!options_.trace_csv_path.empty())
    trace_ = std::make_unique<TraceWriter>(options_.trace_csv_path, trace_columns_, 8192, trace_labels_);
  started_ = true;
}

void HardwareClockExecutor::RequestStop() noexcept { stop_requested_.store(true, std::memory_order_release); }

void HardwareClockExecutor::Trigger(StopReason reason, const char* detail) noexcept { latch_.Trigger(reason, detail); }

void HardwareClockExecutor::BeginSafeStop(double t) noexcept {
  if (stopping_) return;
  stopping_ = true;
  stop_t_ = t;
  q_hold_ = arm_reading_.q;
  // Without an arm (or with a dead one) there is nothing to hold.
  if (devices_.arm == nullptr || arm_faulted_) done_ = true;
}

void HardwareClockExecutor::RunDiagram(std::int64_t k, double t) {
  Context& c = *context_;
  if (arm_source_) arm_source_->SetReading(c, arm_reading_);
  if (tactile_source_) tactile_source_->SetFrame(c, tactile_reading_.frame);
  c.SetTime(t);
  int n = 0;
  const double T = options_.period_s;
  for (std::size_t i = 0; i < periodic_.size(); ++i) {
    if (next_tick_[i] > k) continue;
    due_[static_cast<std::size_t>(n++)] = periodic_[i];
    // Advance past this tick (several occurrences within one tick collapse into this one).
    do {
      ++next_j_[i];
      next_tick_[i] = std::llround((event_offset_[i] + static_cast<double>(next_j_[i]) * event_period_[i]) / T);
    } while (next_tick_[i] <= k);
  }
  for (const EventRef& e : c.model().per_step_events) due_[static_cast<std::size_t>(n++)] = e;
  if (n > 0) {
    c.RunUpdates(due_.data(), n);
    c.RunPublishes(due_.data(), n);
    const CompiledModel& m = c.model();
    for (int i = 0; i < n; ++i) {
      const EventRef& e = due_[static_cast<std::size_t>(i)];
      if (m.leaves[e.leaf].system->events()[e.event].action == EventAction::kPublish)
        ++stats_.publishes;
      else
        ++stats_.discrete_updates;
    }
  }
  if (torque_sink_) tau_ = torque_sink_->EvalTorque(c);
  if (force_output_ >= 0) {
    auto f = c.EvalVectorOutput(force_output_);
    force_ = f.size() == 3 ? f.norm() : f[0];
  }
  std::size_t j = 0;
  for (std::size_t i = 0; i < trace_ports_.size(); ++i) {
    auto y = c.EvalVectorOutput(trace_ports_[i]);
    for (int e = 0; e < trace_port_size_[i]; ++e) trace_values_[j++] = y[e];
    if (options_.trace_outputs[i].label != nullptr) trace_values_[j++] = y[0];  // the name column
  }
}

void HardwareClockExecutor::TickBody(std::int64_t k) noexcept {
  const double t = static_cast<double>(k) * options_.period_s;
  try {
    if (!stopping_) {
      if (const int sig = StopSignals::Received()) {
        char text[64];
        std::snprintf(text, sizeof(text), "%s received",
                      sig == SIGINT    ? "SIGINT"
                      : sig == SIGTERM ? "SIGTERM"
                                       : "signal");
        Trigger(StopReason::kSignal, text);
      }
      if (stop_requested_.load(std::memory_order_acquire)) Trigger(StopReason::kRequested, "RequestStop()");
    }
    // Read the devices, and check what they read before any block sees it (SafetyMonitor's device values).
    if (devices_.arm != nullptr) {
      if (!devices_.arm->ReadArm(&arm_reading_)) {
        arm_faulted_ = true;
        Trigger(StopReason::kDeviceFault, devices_.arm->fault() ? devices_.arm->fault() : "arm device fault");
      } else if (safety_->CheckArmReading(arm_name_.c_str(), arm_reading_) != StopReason::kNone) {
        // The executor's hold would close its loop on the same readings: the arm holds on its own at once.
        arm_faulted_ = true;
        Trigger(StopReason::kDeviceFault, safety_->detail());
      }
    }
    if (devices_.tactile != nullptr) {
      if (!devices_.tactile->ReadFrame(&tactile_reading_))
        Trigger(StopReason::kDeviceFault,
                devices_.tactile->fault() ? devices_.tactile->fault() : "tactile device fault");
      else if (safety_->CheckTactileReading(tactile_name_.c_str(), tactile_reading_) != StopReason::kNone)
        Trigger(StopReason::kDeviceFault, safety_->detail());
      frame_age_ms_ = tactile_reading_.valid
                          ? (static_cast<double>(MonotonicNs()) * 1e-9 - tactile_reading_.received_s) * 1e3
                          : -1.0;
    }
    if (!stopping_ && latch_.triggered()) BeginSafeStop(t);
    if (stopping_ && arm_faulted_) done_ = true;  // a dead arm, or one whose readings cannot be held on

    if (!stopping_) {
      const std::int64_t c0 = MonotonicNs();
      RunDiagram(k, t);
      ++ticks_run_;
      if (safety_) {
        StopReason r = StopReason::kNone;
        if (devices_.arm != nullptr) {
          const double* flags =
              saturation_output_ >= 0 ? context_->EvalVectorOutput(saturation_output_).data() : nullptr;
          r = safety_->CheckAndSaturateTorque(t, tau_, flags);
        }
        if (r == StopReason::kNone && force_output_ >= 0) r = safety_->CheckForce(force_);
        if (r == StopReason::kNone && devices_.tactile != nullptr) r = safety_->CheckFrame(t, tactile_reading_);
        if (r != StopReason::kNone) {
          Trigger(r, safety_->detail());
          BeginSafeStop(t);
        }
      }
      controller_.Record(static_cast<double>(MonotonicNs() - c0) * 1e-3);
      if (!stopping_ && duration_ticks_ > 0 && k + 1 >= duration_ticks_) {
        char text[64];
        std::snprintf(text, sizeof(text), "%lld ticks", static_cast<long long>(duration_ticks_));
        Trigger(StopReason::kDurationElapsed, text);
        BeginSafeStop(t + options_.period_s);
      }
    }
    if (stopping_ && !done_) {
      // Zero force command, hold position: the controller is cut off.
      safety_->CalcHoldTorque(q_hold_, arm_reading_.q, arm_reading_.qdot, devices_.gravity_model, tau_);
      ++stats_.hold_ticks;
      if (t - stop_t_ >= options_.hold_s - 1e-12) done_ = true;
    }
    if (devices_.arm != nullptr && !arm_faulted_ && !devices_.arm->WriteTorque(tau_)) {
      arm_faulted_ = true;
      Trigger(StopReason::kDeviceFault, devices_.arm->fault() ? devices_.arm->fault() : "arm device write fault");
      BeginSafeStop(t);
      done_ = true;
    }
    if (done_ && devices_.arm != nullptr) devices_.arm->SafeStop(StopReasonName(latch_.reason()));
  } catch (const std::exception& e) {
    Trigger(StopReason::kTickException, e.what());
    tau_.setZero();
    BeginSafeStop(t);
  } catch (...) {
    Trigger(StopReason::kTickException, "unknown exception out of a block");
    tau_.setZero();
    BeginSafeStop(t);
  }
}

void HardwareClockExecutor::LogRow(std::int64_t k, double period_us, double compute_us) noexcept {
  if (!trace_ || (k % options_.trace_every) != 0) return;
  double* r = row_.data();
  r[0] = static_cast<double>(k) * options_.period_s;
  r[1] = static_cast<double>(k);
  r[2] = period_us;
  r[3] = compute_us;
  r[4] = stopping_ ? 1.0 : 0.0;
  r[5] = devices_.tactile && tactile_reading_.valid ? static_cast<double>(tactile_reading_.frame.sequence) : -1.0;
  r[6] = frame_age_ms_;
  r[7] = force_output_ >= 0 ? force_ : std::nan("");
  const int n = static_cast<int>(tau_.size());
  for (int i = 0; i < n; ++i) {
    r[8 + i] = arm_reading_.q[i];
    r[8 + n + i] = arm_reading_.qdot[i];
    r[8 + 2 * n + i] = tau_[i];
  }
  double* extra = r + 8 + 3 * n;
  for (std::size_t i = 0; i < trace_values_.size(); ++i) *extra++ = trace_values_[i];
  if (devices_.trace_source != nullptr) devices_.trace_source->FillTraceRow(extra);
  if (trace_frame_column_ >= 0) {
    double* raw = r + trace_frame_column_;
    const BioTacFrame& f = tactile_reading_.frame;
    const bool valid = tactile_reading_.valid;
    for (int e = 0; e < BioTacFrame::kNumElectrodes; ++e)
      *raw++ = valid ? static_cast<double>(f.electrodes[static_cast<std::size_t>(e)]) : std::nan("");
    *raw++ = valid ? static_cast<double>(f.pdc) : std::nan("");
    *raw++ = valid ? static_cast<double>(f.pac[0]) : std::nan("");
    *raw++ = valid ? static_cast<double>(f.tdc) : std::nan("");
    *raw++ = valid ? static_cast<double>(f.tac) : std::nan("");
  }
  trace_->Push(r);
}

void HardwareClockExecutor::PublishProgress(std::int64_t k) noexcept {
  ExecutorProgress& p = progress_row_;
  p.t_s = static_cast<double>(k) * options_.period_s;
  p.tick = k;
  p.duration_s = static_cast<double>(duration_ticks_) * options_.period_s;
  p.force_N = force_output_ >= 0 ? force_ : std::nan("");
  p.stopping = stopping_;
  p.num_outputs = static_cast<int>(progress_value_.size());
  for (std::size_t i = 0; i < progress_value_.size(); ++i)
    p.outputs[i] = trace_values_[static_cast<std::size_t>(progress_value_[i])];
  progress_.Write(p);
}

bool HardwareClockExecutor::RunTick(std::int64_t k, double period_us) noexcept {
  if (options_.tick_hook) options_.tick_hook(options_.tick_hook_user, 0);
  const std::int64_t t0 = MonotonicNs();
  TickBody(k);
  ++stats_.ticks_executed;
  const double compute_us = static_cast<double>(MonotonicNs() - t0) * 1e-3;
  compute_.Record(compute_us);
  LogRow(k, period_us, compute_us);
  if (options_.progress) PublishProgress(k);
  if (options_.tick_hook) options_.tick_hook(options_.tick_hook_user, 1);
  return !done_;
}

bool HardwareClockExecutor::Tick() noexcept {
  if (!started_ || done_) return false;
  const bool go = RunTick(next_k_, 0.0);
  ++next_k_;
  return go;
}

void HardwareClockExecutor::RealTimeLoop() noexcept {
  // Platform requests: try, and where refused say so once and go on (notes are written before the first tick).
  if (options_.lock_memory) {
    const std::string why = realtime::TryLockMemory();
    stats_.memory_locked = why.empty();
    if (!why.empty()) {
      const std::string text = fmt::format("mlockall refused ({}): memory may page", why);
      if (!g_said_mlock.exchange(true) && !options_.quiet) std::fprintf(stderr, "palpate hardware: %s\n", text.c_str());
      notes_.push_back(text);
    }
  }
  // Activate the devices only now: after mlockall, which faults in the whole address space and can stall a
  // device's threads for several milliseconds (it held up the emulated world's first step by ~11 ms), and just
  // before the first release, so a device that starts streaming (the emulated world's clock, a driver's) does not
  // run ahead of the loop by the set-up time (~18 ms). Before SCHED_FIFO, so threads a device starts do not
  // inherit the loop's priority (the emulated world sets its own).
  try {
    ActivateDevices();
  } catch (const std::exception& e) { activate_error_ = e.what(); } catch (...) {
    activate_error_ = "unknown exception";
  }
  if (!activate_error_.empty()) {
    done_ = true;
    if (stats_.memory_locked) realtime::UnlockMemory();
    return;
  }
  if (options_.sched_fifo_priority > 0) {
    const std::string why = realtime::TrySchedFifo(options_.sched_fifo_priority);
    stats_.sched_fifo = why.empty();
    if (!why.empty()) {
      const std::string text = fmt::format("SCHED_FIFO priority {} refused ({}): the loop runs at normal priority",
                                           options_.sched_fifo_priority, why);
      if (!g_said_fifo.exchange(true) && !options_.quiet) std::fprintf(stderr, "palpate hardware: %s\n", text.c_str());
      notes_.push_back(text);
    }
  }
  {  // Pre-fault the stack the ticks will use.
    volatile char stack[64 * 1024];
    for (std::size_t i = 0; i < sizeof(stack); i += 4096) stack[i] = 0;
  }
  const std::int64_t T = std::llround(options_.period_s * 1e9);
  const std::int64_t start = MonotonicNs() + T;
  std::int64_t k = 0, prev_wake = 0;
  loop_running_.store(true, std::memory_order_release);
  for (;;) {
    realtime::SleepUntilNs(start + k * T);
    const std::int64_t wake = MonotonicNs();
    heartbeat_.fetch_add(1, std::memory_order_release);
    double period_us = 0.0;
    if (prev_wake != 0) {
      period_us = static_cast<double>(wake - prev_wake) * 1e-3;
      jitter_.Record(std::abs(period_us - static_cast<double>(T) * 1e-3));
    }
    prev_wake = wake;
    next_k_ = k;
    if (!RunTick(k, period_us)) break;
    const std::int64_t end = MonotonicNs();
    std::int64_t next = k + 1;
    if (end > start + next * T) {
      ++stats_.overruns;
      // Releases r_(k+1) .. r_last passed while this tick ran.
      const std::int64_t last = (end - start) / T;
      const std::int64_t passed = last - k;
      stats_.missed_deadlines += passed;
      switch (options_.overrun_policy) {
        case OverrunPolicy::kSkip:
          stats_.skipped_ticks += passed;
          next = last + 1;
          if (!stopping_ && duration_ticks_ > 0 && next >= duration_ticks_) {
            Trigger(StopReason::kDurationElapsed, "duration reached (ticks skipped)");
            BeginSafeStop(static_cast<double>(next) * options_.period_s);
          }
          break;
        case OverrunPolicy::kCatchUp:
          break;  // the next releases are in the past: their ticks run back to back
        case OverrunPolicy::kStop:
          if (!stopping_) {
            char text[96];
            std::snprintf(text, sizeof(text), "tick %lld ran %.1f us, past the next release (policy stop)",
                          static_cast<long long>(k), static_cast<double>(end - wake) * 1e-3);
            Trigger(StopReason::kOverrun, text);
          }
          break;
      }
    }
    k = next;
  }
  next_k_ = k + 1;
  loop_running_.store(false, std::memory_order_release);
  if (stats_.memory_locked) realtime::UnlockMemory();
}

void HardwareClockExecutor::WatchdogLoop() noexcept {
  const auto timeout = std::chrono::duration<double>(options_.watchdog_timeout_s);
  const auto poll = std::chrono::duration<double>(std::min(options_.watchdog_timeout_s / 5.0, 0.005));
  std::int64_t last_beat = -1;
  auto last_change = std::chrono::steady_clock::now();
  while (!watchdog_quit_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(poll);
    const auto now = std::chrono::steady_clock::now();
    if (!loop_running_.load(std::memory_order_acquire)) {
      last_change = now;
      continue;
    }
    const std::int64_t beat = heartbeat_.load(std::memory_order_acquire);
    if (beat != last_beat) {
      last_beat = beat;
      last_change = now;
      continue;
    }
    if (now - last_change > timeout) {
      char text[128];
      std::snprintf(text, sizeof(text), "the loop stalled: no tick started for %.1f ms (watchdog timeout %.1f ms)",
                    std::chrono::duration<double>(now - last_change).count() * 1e3, options_.watchdog_timeout_s * 1e3);
      latch_.Trigger(StopReason::kWatchdog, text);
      // The loop may be stuck for good: tell the arm to hold on its own now.
      if (devices_.arm != nullptr) devices_.arm->SafeStop("watchdog");
      return;
    }
  }
}

ExecutorStats HardwareClockExecutor::Run(double duration_s) {
  StartImpl(duration_s, /*activate=*/false);
  activate_error_.clear();
  if (options_.handle_signals) StopSignals::Install();
  const auto wall0 = std::chrono::steady_clock::now();
  watchdog_quit_.store(false);
  heartbeat_.store(0);
  std::thread watchdog;
  if (options_.watchdog_timeout_s > 0.0) watchdog = std::thread([this] { WatchdogLoop(); });
  loop_finished_.store(false);
  progress_.Clear();
  std::thread rt([this] {
    RealTimeLoop();
    loop_finished_.store(true, std::memory_order_release);
  });
  if (options_.progress) {
    // The non-real-time side: wake every progress period (in short sleeps, so that the end of the run is seen
    // soon), copy the latest snapshot and report it.
    const auto period = std::chrono::duration<double>(std::max(options_.progress_period_s, 0.01));
    auto next = std::chrono::steady_clock::now() + period;
    while (!loop_finished_.load(std::memory_order_acquire)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (std::chrono::steady_clock::now() < next) continue;
      next += period;
      ExecutorProgress p;
      if (!progress_.Read(&p)) continue;
      try {
        options_.progress(p);
      } catch (...) { break; }  // a failing report must not end the run: the loop goes on without reports
    }
  }
  rt.join();
  watchdog_quit_.store(true, std::memory_order_release);
  if (watchdog.joinable()) watchdog.join();
  stats_.run_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  StopSignals::Restore();
  if (!activate_error_.empty()) {
    const std::string why = activate_error_;
    latch_.Trigger(StopReason::kDeviceFault, "device activation failed");
    Finish();
    throw std::runtime_error("HardwareClockExecutor: activating the devices failed: " + why);
  }
  return Finish();
}

ExecutorStats HardwareClockExecutor::Finish() {
  if (!started_) throw std::logic_error("HardwareClockExecutor::Finish: not started");
  started_ = false;
  if (!latch_.triggered()) latch_.Trigger(StopReason::kRequested, "Finish() before the run ended");
  if (devices_.arm != nullptr && !done_) devices_.arm->SafeStop(StopReasonName(latch_.reason()));
  for (auto it = lifecycle_.rbegin(); it != lifecycle_.rend(); ++it) (*it)->Deactivate();
  if (trace_) {
    trace_->Stop();
    stats_.log_rows_written = trace_->rows_written();
    stats_.log_rows_dropped = trace_->rows_dropped();
    trace_.reset();
  }
  stats_.ticks = ticks_run_;
  stats_.jitter = jitter_.Summary();
  stats_.tick_compute = compute_.Summary();
  stats_.controller_compute = controller_.Summary();
  stats_.stop_reason = latch_.reason();
  stats_.stop_detail = latch_.detail();
  for (const auto& n : notes_)
    if (std::find(stats_.notes.begin(), stats_.notes.end(), n) == stats_.notes.end()) stats_.notes.push_back(n);
  return stats_;
}

}  // namespace palpate
