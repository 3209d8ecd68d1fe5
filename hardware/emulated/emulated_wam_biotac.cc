#include "hardware/emulated/emulated_wam_biotac.h"

#include <pthread.h>
#include <sched.h>
#include <semaphore.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "hardware/realtime_platform.h"
#include "plant/plant_biotac_sensor.h"
#include "plant/skin_contact.h"
#include "plant/wam_biotac_plant.h"
#include "systems/framework/diagram_builder.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/sensors/biotac_geometry.h"
#include "systems/sensors/biotac_sensor.h"

namespace palpate {
namespace {

double MonotonicS() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

// The simulated world: plant + sensor diagram, its simulator, and the model of the emulated WAM's own hold.
class EmulatedWamBioTac::World {
 public:
  explicit World(const EmulatedWamBioTacConfig& c) : hold_model(c.plant->arm) {
    DiagramBuilder b;
    plant = &b.AddSystem<WamBioTacPlant>("plant", *c.plant);
    // As in the exploration diagram: PAC from the fluid pressure (between knots), the (fine) skin state only at the
    // frames.
    auto& sensor = AddPlantBioTacSensor(b, *plant, c.sensor, c.pac_knot_rate_hz);
    b.ExportInput(plant->torque(), "torque");
    b.ExportOutput(plant->encoders(), "encoders");
    b.ExportOutput(sensor.frame(), "frame");
    b.ExportOutput(plant->contact_wrench_B(), "contact_wrench_B");
    b.ExportOutput(plant->contact(), "contact");          // ground truth for the trace: normal force and object normal
    b.ExportOutput(plant->biotac_pose(), "biotac_pose");  // ... and the true facet (the links' pose)
    diagram = b.Build("emulated_world");
    simulator = std::make_unique<Simulator>(*diagram, c.simulator);
    const Eigen::VectorXd q0 = c.plant->q0.size() == 7 ? c.plant->q0 : Eigen::VectorXd(WamPressingPose());
    hold_torque = plant->SetRestState(&simulator->context(), q0);
    tau = hold_torque;
    simulator->context().FixInputPort(0, tau);
    simulator->Initialize();
    for (int i = 0; i < 7; ++i) {
      kp[i] = c.plant->arm.kp[static_cast<std::size_t>(i)];
      kd[i] = c.plant->arm.kd[static_cast<std::size_t>(i)];
    }
  }
  std::unique_ptr<Diagram> diagram;
  const WamBioTacPlant* plant = nullptr;
  std::unique_ptr<Simulator> simulator;
  Eigen::VectorXd hold_torque, tau;
  DhRobotModel hold_model;
  Eigen::Matrix<double, 7, 1> kp, kd;
};

EmulatedWamBioTac::EmulatedWamBioTac(EmulatedWamBioTacConfig config) : config_(std::move(config)) {
  if (!config_.plant || !config_.plant->object)
    throw std::invalid_argument(
        "EmulatedWamBioTac: the config needs a plant config with an object to press "
        "(EmulatedWamBioTacConfig.plant->object)");
  if (!(config_.arm_period_s > 0.0)) throw std::invalid_argument("EmulatedWamBioTac: arm_period_s must be positive");
  sem_init(&command_posted_, 0, 0);
  sem_init(&published_, 0, 0);
}

EmulatedWamBioTac::~EmulatedWamBioTac() {
  Deactivate();
  sem_destroy(&command_posted_);
  sem_destroy(&published_);
}

double EmulatedWamBioTac::frame_period() const { return 22.0 / config_.sensor.pac_rate_hz; }

void EmulatedWamBioTac::Configure() {
  Deactivate();
  fault_.Reset();
  holding_.store(false);
  world_ = std::make_unique<World>(config_);
  sim0_ = world_->simulator->context().time();
  have_stop_ = false;
  last_seq_ = world_->simulator->context().EvalOutput<BioTacFrame>(1).sequence;
  Command c{};
  for (int i = 0; i < 7; ++i) c.tau[i] = world_->hold_torque[i];
  command_.Write(c);
  const auto enc = world_->simulator->context().EvalVectorOutput(0);
  Arm a{};
  for (int i = 0; i < 7; ++i) {
    a.q[i] = enc[i];
    a.qdot[i] = enc[7 + i];
  }
  arm_.Write(a);
  Frame f{world_->simulator->context().EvalOutput<BioTacFrame>(1), MonotonicS()};
  frame_.Write(f);
  set_state(DeviceState::kConfigured);
}

void EmulatedWamBioTac::Activate() {
  if (state() == DeviceState::kUnconfigured) Configure();
  if (state() == DeviceState::kActive) return;
  quit_.store(false);
  lockstep_k_ = 0;
  steps_.store(0);
  late_.store(0);
  commanded_.store(0);
  clamped_.store(0);
  step_hist_.Clear();
  max_lag_s_ = max_lag_at_ = last_lag_s_ = last_step_s_ = 0.0;
  sim0_ = world_->simulator->context().time();  // the world's time at this activation
  if (config_.lockstep) {
    set_state(DeviceState::kActive);
    return;
  }
  while (sem_trywait(&command_posted_) == 0) {}
  while (sem_trywait(&published_) == 0) {}
  thread_ = std::thread([this] { Loop(); });
  if (config_.sched_fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = config_.sched_fifo_priority;
    const int err = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &p);
    sched_note_ = err == 0 ? "" : std::string("SCHED_FIFO refused for the emulation thread: ") + std::strerror(err);
  }
  set_state(DeviceState::kActive);
}

void EmulatedWamBioTac::Deactivate() {
  quit_.store(true);
  sem_post(&command_posted_);
  if (thread_.joinable()) thread_.join();
  if (state() == DeviceState::kActive) set_state(DeviceState::kConfigured);
}

void EmulatedWamBioTac::Step(long k) {
  World& w = *world_;
  Context& ctx = w.simulator->context();
  const double T = config_.arm_period_s;
  const auto enc0 = ctx.EvalVectorOutput(0);
  const Eigen::VectorXd q = enc0.head(7), qdot = enc0.tail(7);
  if (holding_.load(std::memory_order_acquire)) {
    // The WAM's own hold: PD about where it stopped, with gravity compensation.
    if (!have_stop_) {
      q_stop_ = q;
      have_stop_ = true;
    }
    Eigen::VectorXd g(7);
    w.hold_model.SetState(q, Eigen::VectorXd::Zero(7));
    w.hold_model.CalcGravityTorques(g);
    w.tau = w.kp.cwiseProduct(q_stop_ - q) - w.kd.cwiseProduct(qdot) + g;
  } else {
    Command c;
    command_.Read(&c);
    for (int i = 0; i < 7; ++i) w.tau[i] = c.tau[i];
  }
  ctx.FixInputPort(0, w.tau);
  w.simulator->AdvanceTo(sim0_ + static_cast<double>(k) * T);
  steps_.fetch_add(1);
  sim_time_.store(ctx.time());
  const auto enc = ctx.EvalVectorOutput(0);
  Arm a{};
  a.t = ctx.time();
  for (int i = 0; i < 7; ++i) {
    a.q[i] = enc[i];
    a.qdot[i] = enc[7 + i];
  }
  arm_.Write(a);
  const BioTacFrame& f = ctx.EvalOutput<BioTacFrame>(1);
  if (f.sequence != last_seq_) {
    last_seq_ = f.sequence;
    frame_.Write(Frame{f, MonotonicS()});
  }
  const auto wr = ctx.EvalVectorOutput(2);
  Wrench wrench{};
  for (int i = 0; i < 6; ++i) wrench.w[i] = wr[i];
  wrench_.Write(wrench);
  const SkinContactResult& contact = ctx.EvalOutput<SkinContactResult>(3);
  pending_.t = ctx.time() - sim0_;
  pending_.normal_force = contact.normal_force;
  for (int i = 0; i < 3; ++i) pending_.n_W[i] = contact.contact_normal_W[i];
  const Eigen::Vector3d z_P = ctx.EvalOutput<Eigen::Isometry3d>(4).linear() * BioTacGeometry::R_BP().col(2);
  for (int i = 0; i < 3; ++i) pending_.z_P_W[i] = z_P[i];
}

void EmulatedWamBioTac::Measure(long k, double step_s, double lag_s) noexcept {
  step_hist_.Record(step_s * 1e6);
  last_step_s_ = step_s;
  last_lag_s_ = lag_s;
  if (lag_s > max_lag_s_) {
    max_lag_s_ = lag_s;
    max_lag_at_ = static_cast<double>(k) * config_.arm_period_s;
  }
  pending_.lag_ms = lag_s * 1e3;
  pending_.step_us = step_s * 1e6;
  truth_.Write(pending_);
  if (config_.max_lag_s > 0.0 && lag_s > config_.max_lag_s && !fault_.triggered()) {
    char text[StopLatch::kDetailSize];
    std::snprintf(text, sizeof(text),
                  "the emulation fell behind real time: the world's state at t = %.3f s came %.1f ms late (limit "
                  "%.1f ms; that step took %.2f ms, %ld of %ld steps late); this machine cannot emulate the world "
                  "in real time here: run with --lockstep",
                  static_cast<double>(k) * config_.arm_period_s, lag_s * 1e3, config_.max_lag_s * 1e3, step_s * 1e3,
                  late_.load(), steps_.load());
    fault_.Trigger(StopReason::kDeviceFault, text);
  }
}

namespace {

void SleepUntilS(double t) noexcept {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(t);
  ts.tv_nsec = std::min(999999999L, static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9));
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
}

}  // namespace

void EmulatedWamBioTac::Loop() noexcept {
  try {
    const double T = config_.arm_period_s;
    double wall0 = MonotonicS();
    bool anchored = false;
    for (long k = 1; !quit_.load(std::memory_order_acquire); ++k) {
      // Step k advances the world from (k - 1) T to k T, which stand for the wall times wall0 + (k - 1) T and
      // wall0 + k T.
      double due = wall0 + static_cast<double>(k) * T;
      if (config_.sync_to_commands) {
        // The WAM applies a torque when it arrives: step on the first command posted from a quarter period before
        // the step's wall time on (so the state of k T is ready well before the tick that reads it; a controller
        // faster than the arm period has its earlier commands merged); after only earlier ones, at that wall
        // time; without any, half a period after it (the drives hold the last command; the world keeps time with
        // the wall clock).
        bool early = false, on_time = false;
        while (!quit_.load(std::memory_order_acquire)) {
          if (!realtime::WaitPostedUntil(&command_posted_, early ? due : due + 0.5 * T, /*take_all=*/true)) break;
          const double now = MonotonicS();
          if (!anchored) {
            // The first command: lock the world's clock to the controller's loop, whatever the start-up took.
            anchored = true;
            wall0 = now - static_cast<double>(k) * T;
            due = now;
          }
          if (now >= due - 0.25 * T) {
            on_time = true;
            break;
          }
          early = true;
        }
        if (quit_.load(std::memory_order_acquire)) break;
        if (on_time || early) commanded_.fetch_add(1);
      } else {
        // Free-running: sleep until the wall time this step emulates (absolute: no drift).
        if (MonotonicS() < due) SleepUntilS(due);
      }
      const double t0 = MonotonicS();
      if (t0 > due + T) late_.fetch_add(1);  // the period after this step's had begun: running late
      Step(k);
      const double t1 = MonotonicS();
      // The state of world time k T stands for wall time due; it is published at t1.
      Measure(k, t1 - t0, t1 - due);
      sem_post(&published_);  // after Measure: the state's truth (and a lag fault) is out with it
    }
  } catch (const std::exception& e) {
    char text[StopLatch::kDetailSize];
    std::snprintf(text, sizeof(text), "the emulation failed: %s", e.what());
    fault_.Trigger(StopReason::kDeviceFault, text);
    sem_post(&published_);  // wake a waiter at once: ReadArm now says why
  }
}

bool EmulatedWamBioTac::WaitPublished(double until_s) noexcept {
  return realtime::WaitPostedUntil(&published_, until_s, /*take_all=*/true);
}

bool EmulatedWamBioTac::ReadArm(ArmReading* out) noexcept {
  if (fault_.triggered()) return false;
  if (config_.lockstep && state() == DeviceState::kActive) {
    try {
      const double t0 = MonotonicS();
      Step(++lockstep_k_);
      Measure(lockstep_k_, MonotonicS() - t0, 0.0);  // no wall clock to lag behind
    } catch (const std::exception& e) {
      char text[StopLatch::kDetailSize];
      std::snprintf(text, sizeof(text), "the emulation failed: %s", e.what());
      fault_.Trigger(StopReason::kDeviceFault, text);
      return false;
    }
  }
  Arm a;
  if (!arm_.Read(&a)) return false;
  out->t = a.t;
  for (int i = 0; i < 7; ++i) {
    out->q[i] = a.q[i];
    out->qdot[i] = a.qdot[i];
  }
  return true;
}

bool EmulatedWamBioTac::WriteTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept {
  if (fault_.triggered()) return false;
  Command c;
  bool clamped = false;
  for (int i = 0; i < 7; ++i) {
    // As the WAM's own safety: a command that is not a number is a fault (the arm then holds), a finite one is
    // limited to the joint's continuous torque.
    if (!std::isfinite(tau[i])) {
      char text[128];
      std::snprintf(text, sizeof(text), "torque command tau%d = %g is not finite: refused (the arm holds)", i + 1,
                    tau[i]);
      fault_.Trigger(StopReason::kDeviceFault, text);
      holding_.store(true, std::memory_order_release);
      sem_post(&command_posted_);
      return false;
    }
    const double limit = config_.plant->arm.continuous_torque[static_cast<std::size_t>(i)];
    c.tau[i] = std::clamp(tau[i], -limit, limit);
    clamped = clamped || c.tau[i] != tau[i];
  }
  if (clamped) clamped_.fetch_add(1, std::memory_order_relaxed);
  command_.Write(c);
  sem_post(&command_posted_);  // async-signal-safe, never blocks or allocates
  return true;
}

void EmulatedWamBioTac::SafeStop(const char*) noexcept { holding_.store(true, std::memory_order_release); }

bool EmulatedWamBioTac::ReadFrame(TactileReading* out) noexcept {
  if (fault_.triggered()) return false;
  Frame f;
  if (frame_.Read(&f)) {
    out->frame = f.frame;
    out->received_s = f.received_s;
    out->valid = true;
  }
  return true;
}

Eigen::Matrix<double, 6, 1> EmulatedWamBioTac::contact_wrench_B() const {
  Wrench w{};
  wrench_.Read(&w);
  return Eigen::Map<const Eigen::Matrix<double, 6, 1>>(w.w);
}

}  // namespace palpate

namespace palpate {

EmulationStats EmulatedWamBioTac::stats() const {
  EmulationStats s;
  s.lockstep = config_.lockstep;
  s.steps = steps_.load();
  s.late_steps = late_.load();
  s.commanded_steps = commanded_.load();
  s.clamped_commands = clamped_.load();
  s.max_lag_ms = max_lag_s_ * 1e3;
  s.max_lag_at_s = max_lag_at_;
  s.final_lag_ms = last_lag_s_ * 1e3;
  s.sim_time_s = world_ ? sim_time_.load() - sim0_ : 0.0;
  s.step_compute = step_hist_.Summary();
  return s;
}

std::vector<std::string> EmulatedWamBioTac::trace_columns() const {
  return {"emu_t_s",         "emu_lag_ms",      "emu_step_us",      "true_normal_force_N", "true_normal_W_x",
          "true_normal_W_y", "true_normal_W_z", "true_facet_z_W_x", "true_facet_z_W_y",    "true_facet_z_W_z"};
}

void EmulatedWamBioTac::FillTraceRow(double* out) const noexcept {
  Truth t;
  if (!truth_.Read(&t)) t = Truth{};
  out[0] = t.t;
  out[1] = t.lag_ms;
  out[2] = t.step_us;
  out[3] = t.normal_force;
  for (int i = 0; i < 3; ++i) out[4 + i] = t.n_W[i];
  for (int i = 0; i < 3; ++i) out[7 + i] = t.z_P_W[i];
}

}  // namespace palpate
