#pragma once
// A simplified plant for the controllers' closed-loop tests, built from the framework's blocks: a rigid arm (any
// RobotModel, integrated by the palpate Simulator) whose facet frame P touches a tilted plane through a spring,
// and a BioTac-like electrode model.
//
//   [ torque (7) ] -> RigidArmContactPlant -> [ encoders (q; qdot, 14), frame (BioTacFrame), force (3, F_P) ]
//
//   M(q) vdot = tau - h(q, v) - b v + J_P^T [0; f],   f = (k d + c ddot)^+ n_s   (d: depth of P's origin)
// The contact force acts at the facet centre only, so it has no aligning moment: turning the facet normal to the
// surface is the orientation servo's job alone. The plane is frictionless.
// Electrodes: E7..E10 sit in the facet plane at their electrodes.csv offsets from the E7-E10 centroid (E8/E9 at
// -/+1.95 mm along x_P; E7/E10 at +/-3 mm along y_P, chosen) and read rest - gain x (their own depth, if > 0),
// rounded to counts; the others stay at rest. PDC = rest + pdc_per_N x |f|. force = the force the fingertip applies
// to the object, in P (ForceEstimate's convention), i.e. an ideal force estimator. Optional electrode noise and
// 100 Hz frames (sample and hold).

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/framework/leaf_system.h"
#include "systems/robot/robot_model.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate::test {

struct ContactPlaneConfig {
  Eigen::Vector3d point = Eigen::Vector3d(0.5, 0.0, -0.22);  ///< a point of the plane (W)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();         ///< out of the object (W)
  double stiffness = 2000.0;                                 ///< N/m (skin + soft object)
  double damping = 20.0;                                     ///< N s/m
  double electrode_rest = 3000.0;                            ///< counts
  double electrode_gain = 1.0e5;                             ///< counts per m of depth (100 counts/mm)
  double pdc_rest = 2000.0, pdc_per_N = 10.0;
  int electrode_noise_counts = 0;  ///< uniform integer noise in [-n, n] on E7..E10 (deterministic in time)
  double frame_period = 0.0;       ///< > 0: frames are sampled and held at this period (the BioTac: 0.01 s)
  Eigen::Matrix<double, 7, 1> joint_damping =
      (Eigen::Matrix<double, 7, 1>() << 1.65, 2.36, 0.81, 0.60, 0.14, 0.13, 0.056).finished();  // Sousa 2014
};

class RigidArmContactPlant final : public LeafSystem {
 public:
  using V7 = Eigen::Matrix<double, 7, 1>;
  RigidArmContactPlant(std::shared_ptr<RobotModel> model, const ContactPlaneConfig& plane, const V7& q0)
      : model_(std::move(model)), plane_(plane) {
    plane_.normal.normalize();
    facet_ = model_->FrameIndex("facet");
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(14);
    x0.head<7>() = q0;
    in_tau_ = DeclareVectorInputPort("torque", 7, {}, "joint_torque");
    DeclareContinuousState(x0, Dependencies::AllInputs());
    DeclareVectorOutputPort(
        "encoders", 14, [](const LeafContext& c, VectorRef y) { y = c.continuous_state(); }, Dependencies::None());
    BioTacFrame model_frame;
    if (plane_.frame_period > 0) {
      // Sample and hold, like the sensor's 100 Hz frames; the first sample is at t = 0.
      DeclareAbstractState<BioTacFrame>(model_frame);
      DeclarePeriodicDiscreteUpdate(plane_.frame_period, 0.0, [this](const LeafContext& c, State& next) {
        BioTacFrame& f = next.abstract<BioTacFrame>(0);
        const std::uint32_t seq = f.sequence;
        CalcFrame(c, &f);
        f.sequence = seq + 1;
      });
      DeclareAbstractOutputPort<BioTacFrame>(
          "frame", model_frame, [](const LeafContext& c, BioTacFrame* f) { *f = c.abstract_state<BioTacFrame>(0); },
          Dependencies::StateOnly());
    } else {
      DeclareAbstractOutputPort<BioTacFrame>(
          "frame", model_frame, [this](const LeafContext& c, BioTacFrame* f) { CalcFrame(c, f); },
          Dependencies::None());
    }
    DeclareVectorOutputPort(
        "force", 3,
        [this](const LeafContext& c, VectorRef y) {
          Eigen::Isometry3d X;
          const Eigen::Vector3d f = ContactForce(c, &X);
          y = X.rotation().transpose() * (-f);
        },
        Dependencies::None());
  }

  /// The contact force on the robot (W) at the state of c; X: the facet pose.
  Eigen::Vector3d ContactForce(const LeafContext& c, Eigen::Isometry3d* X) const {
    const auto x = c.continuous_state();
    Eigen::Matrix<double, 6, 7> J;
    model_->SetState(x.head<7>(), x.tail<7>());
    *X = model_->CalcFramePose(facet_);
    model_->CalcFrameJacobian(facet_, J);
    const double depth = -plane_.normal.dot(X->translation() - plane_.point);
    if (depth <= 0) return Eigen::Vector3d::Zero();
    const double depth_rate = -plane_.normal.dot((J * x.tail<7>()).tail<3>());
    return std::max(0.0, plane_.stiffness * depth + plane_.damping * depth_rate) * plane_.normal;
  }
  const ContactPlaneConfig& plane() const { return plane_; }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, VectorRef xdot) const override {
    const auto x = c.continuous_state();
    const V7 v = x.tail<7>();
    Eigen::Isometry3d X;
    const Eigen::Vector3d f = ContactForce(c, &X);  // also sets the model's state
    Eigen::Matrix<double, 6, 7> J;
    Eigen::Matrix<double, 7, 7> M;
    V7 h;
    model_->CalcFrameJacobian(facet_, J);
    model_->CalcMassMatrix(M);
    model_->CalcBiasTorques(h);
    const V7 rhs =
        V7(EvalVectorInput(c, in_tau_)) - h - plane_.joint_damping.cwiseProduct(v) + J.bottomRows<3>().transpose() * f;
    xdot.head<7>() = v;
    xdot.tail<7>() = M.ldlt().solve(rhs);
  }

  void CalcFrame(const LeafContext& c, BioTacFrame* frame) const {
    Eigen::Isometry3d X;
    const Eigen::Vector3d f = ContactForce(c, &X);
    frame->t = c.time();
    frame->electrodes.fill(static_cast<std::uint16_t>(plane_.electrode_rest));
    const std::array<Eigen::Vector3d, 4> r_P = {Eigen::Vector3d(0, 3.0e-3, 0), Eigen::Vector3d(-1.95e-3, 0, 0),
                                                Eigen::Vector3d(1.95e-3, 0, 0), Eigen::Vector3d(0, -3.0e-3, 0)};
    for (int i = 0; i < 4; ++i) {  // E7, E8, E9, E10
      const double depth = std::max(0.0, -plane_.normal.dot(X * r_P[i] - plane_.point));
      double counts = plane_.electrode_rest - plane_.electrode_gain * depth;
      if (plane_.electrode_noise_counts > 0) {
        // A hash of the time and the electrode: the same frame for the same time (dense-output evaluations agree).
        std::uint64_t h = static_cast<std::uint64_t>(std::llround(c.time() * 1e6)) * 6364136223846793005ULL +
                          static_cast<std::uint64_t>(i) * 1442695040888963407ULL;
        h ^= h >> 29;
        h *= 0xbf58476d1ce4e5b9ULL;
        h ^= h >> 32;
        const int span = 2 * plane_.electrode_noise_counts + 1;
        counts +=
            static_cast<double>(static_cast<int>(h % static_cast<std::uint64_t>(span)) - plane_.electrode_noise_counts);
      }
      counts = std::clamp(counts, 0.0, 4095.0);
      frame->electrodes[6 + i] = static_cast<std::uint16_t>(std::lround(counts));
    }
    frame->pdc = static_cast<std::uint16_t>(std::lround(plane_.pdc_rest + plane_.pdc_per_N * f.norm()));
  }

  std::shared_ptr<RobotModel> model_;
  ContactPlaneConfig plane_;
  int facet_ = -1;
  int in_tau_ = -1;
};

}  // namespace palpate::test
