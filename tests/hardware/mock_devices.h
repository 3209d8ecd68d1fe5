#pragma once
// Mock devices (ros2_control's mock components) and small discrete blocks for the hardware tests.

#include <time.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "hardware/arm_device.h"
#include "hardware/tactile_device.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"

namespace palpate::test {

inline double MonotonicNow() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// An arm that holds still at q (settable) and records what it is told.
class MockArm final : public ArmDevice {
 public:
  explicit MockArm(int n) : q_(Eigen::VectorXd::Zero(n)), tau_(Eigen::VectorXd::Zero(n)) {}
  std::string name() const override { return "mock_arm"; }
  void Configure() override {
    ++configures;
    set_state(DeviceState::kConfigured);
  }
  void Activate() override {
    ++activates;
    set_state(DeviceState::kActive);
  }
  void Deactivate() override {
    ++deactivates;
    set_state(DeviceState::kConfigured);
  }
  const char* fault() const noexcept override {
    return fault_at_read >= 0 && reads > fault_at_read ? "mock fault" : nullptr;
  }
  int num_joints() const override { return static_cast<int>(q_.size()); }
  bool ReadArm(ArmReading* out) noexcept override {
    ++reads;
    out->q = q_;
    out->qdot.setZero();
    return fault() == nullptr;
  }
  bool WriteTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept override {
    tau_ = tau;
    ++writes;
    return true;
  }
  void SafeStop(const char*) noexcept override { safe_stops.fetch_add(1); }
  Eigen::VectorXd q_, tau_;
  long reads = 0, writes = 0, fault_at_read = -1;
  int configures = 0, activates = 0, deactivates = 0;
  std::atomic<int> safe_stops{0};
};

/// A BioTac that makes a new frame every period from Activate() on, until stop_after_s (< 0: never stops).
class MockTactile final : public TactileDevice {
 public:
  explicit MockTactile(double period = 0.01, double stop_after_s = -1.0) : period_(period), stop_after_(stop_after_s) {}
  std::string name() const override { return "mock_biotac"; }
  void Configure() override { set_state(DeviceState::kConfigured); }
  void Activate() override {
    start_ = MonotonicNow();
    set_state(DeviceState::kActive);
  }
  void Deactivate() override { set_state(DeviceState::kConfigured); }
  const char* fault() const noexcept override { return nullptr; }
  double frame_period() const override { return period_; }
  bool ReadFrame(TactileReading* out) noexcept override {
    double age = MonotonicNow() - start_;
    if (stop_after_ >= 0.0 && age > stop_after_) age = stop_after_;
    // new_each_read: manual ticks run faster than the wall clock, so a wall-clock sensor would look stale.
    const auto seq =
        new_each_read ? static_cast<std::uint32_t>(++reads) : static_cast<std::uint32_t>(std::floor(age / period_)) + 1;
    if (!out->valid || out->frame.sequence != seq) {
      out->frame.sequence = seq;
      out->frame.t = (seq - 1) * period_;
      out->frame.pdc = static_cast<std::uint16_t>(2000 + force_counts);
      out->received_s = MonotonicNow();
      out->valid = true;
    }
    return true;
  }
  double period_, stop_after_, start_ = 0.0;
  int force_counts = 0;
  bool new_each_read = false;
  long reads = 0;
};

/// Counts its periodic updates: discrete state [count], output "count".
class Counter final : public LeafSystem {
 public:
  explicit Counter(double period, double offset = 0.0) {
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(period, offset,
                                  [](const LeafContext& c, State& s) { s.discrete()[0] = c.discrete_state()[0] + 1; });
    DeclareVectorOutputPort(
        "count", 1, [](const LeafContext& c, VectorRef y) { y = c.discrete_state(); }, Dependencies::StateOnly());
  }
};

/// A controller with the exploration controller's ports: inputs "encoders" (2n) and "frame", outputs "torque"
/// (n) and "force" (3). At 500 Hz: tau = -kp q + bias; force_z = (pdc - 2000) * 0.01 N.
class TestController final : public LeafSystem {
 public:
  TestController(int n, double kp, double bias) : n_(n) {
    enc_ = DeclareVectorInputPort("encoders", 2 * n);
    frame_ = DeclareAbstractInputPort<BioTacFrame>("frame");
    DeclareDiscreteState(Eigen::VectorXd::Zero(n + 3));
    DeclarePeriodicDiscreteUpdate(0.002, 0.0, [this, kp, bias](const LeafContext& c, State& s) {
      auto x = s.discrete();
      x.head(n_) = -kp * EvalVectorInput(c, enc_).head(n_) + Eigen::VectorXd::Constant(n_, bias);
      const BioTacFrame& f = EvalAbstractInput<BioTacFrame>(c, frame_);
      x.tail(3) << 0.0, 0.0, (static_cast<double>(f.pdc) - 2000.0) * 0.01;
    });
    DeclareVectorOutputPort(
        "torque", n, [this](const LeafContext& c, VectorRef y) { y = c.discrete_state().head(n_); },
        Dependencies::StateOnly());
    DeclareVectorOutputPort(
        "force", 3, [this](const LeafContext& c, VectorRef y) { y = c.discrete_state().tail(3); },
        Dependencies::StateOnly());
  }

 private:
  int n_, enc_, frame_;
};

/// Waits (busy, so it is real compute time) for busy_s on the ticks in [first, last] of its 1-tick update.
class Staller final : public LeafSystem {
 public:
  Staller(double period, long first, long last, double busy_s, bool sleep = false) {
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(period, 0.0, [=](const LeafContext& c, State& s) {
      const long k = static_cast<long>(c.discrete_state()[0]);
      s.discrete()[0] = k + 1;
      if (k >= first && k <= last) {
        if (sleep) {
          std::this_thread::sleep_for(std::chrono::duration<double>(busy_s));
        } else {
          const double end = MonotonicNow() + busy_s;
          while (MonotonicNow() < end) {}
        }
      }
    });
  }
};

/// Throws from its update at its n-th run.
class Thrower final : public LeafSystem {
 public:
  explicit Thrower(long at) {
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(0.002, 0.0, [at](const LeafContext& c, State& s) {
      s.discrete()[0] = c.discrete_state()[0] + 1;
      if (static_cast<long>(c.discrete_state()[0]) == at) throw std::runtime_error("thrower: boom");
    });
  }
};

}  // namespace palpate::test
