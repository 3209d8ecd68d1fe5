#pragma once
// DhRobotModel: the allocation-free Eigen RobotModel of a serial arm given by standard-DH rows and link inertias
// (the WAM by default). Every quantity is computed in the world frame W with spatial vectors about W's origin
// (Featherstone's world-frame formulation), so the recursions need no frame changes:
//   forward kinematics       X_Wi = X_W(i-1) Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
//   motion subspace          S_i = [z_(i-1); p_(i-1) x z_(i-1)]
//   mass matrix (composite rigid bodies)   M_ij = S_i^T Ic_max(i,j) S_j,  Ic_k = sum_(l >= k) I_l
//   bias / gravity torques (recursive Newton-Euler, base accelerating at -g)
// All storage is sized in the constructor; SetState and every query allocate nothing.
//
// Reflected drive inertias: added to M's diagonal only when Options::include_reflected_inertia is set. Default
// OFF: the model then is the rigid link dynamics that KDL and Simbody compute from the same parameters (the tests
// compare them). A controller running on the real WAM, or on the plant with its cable drives, should turn it on:
// below the drive modes the rotors move with the links and add 0.205 ... 0.0003 kg m^2 to each joint.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/robot/robot_model.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {

/// A serial chain of revolute joints: standard DH rows, one rigid body per link (in its DH frame), named frames
/// fixed to links, gravity, and optional reflected drive inertias.
struct DhChainDescription {
  std::vector<DhRow> dh;
  std::vector<RigidBodyParameters> links;
  std::vector<FixedFrame> frames;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.805);
  std::vector<double> reflected_inertia;  ///< empty or one per joint
};

/// The WAM of `config` as a DH chain: the hand, finger and BioTac bodies lumped into link 7 (they are welded to
/// it) and the tool frames "hand", "finger_tip", "biotac", "facet" on link 7.
DhChainDescription MakeWamChainDescription(const WamConfig& config);

struct DhRobotModelOptions {
  bool include_reflected_inertia = false;  ///< add the reflected drive inertias to M's diagonal
};

class DhRobotModel final : public RobotModel {
 public:
  using Options = DhRobotModelOptions;
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;

  /// Throws std::invalid_argument if the description is inconsistent (sizes, frame links, duplicate names).
  explicit DhRobotModel(const DhChainDescription& chain, const Options& options);
  explicit DhRobotModel(const DhChainDescription& chain) : DhRobotModel(chain, Options{}) {}
  explicit DhRobotModel(const WamConfig& config, const Options& options = Options{})
      : DhRobotModel(MakeWamChainDescription(config), options) {}

  int num_joints() const override { return n_; }
  int num_frames() const override { return static_cast<int>(names_.size()); }
  int FrameIndex(const std::string& name) const override;
  const std::string& FrameName(int frame) const override { return names_.at(frame); }

  void SetState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) override;
  Eigen::Isometry3d CalcFramePose(int frame) const override;
  void CalcFrameJacobian(int frame, Eigen::Ref<Eigen::MatrixXd> J) const override;
  void CalcFrameBiasAcceleration(int frame, Eigen::Ref<Eigen::VectorXd> Jdot_v) const override;
  void CalcMassMatrix(Eigen::Ref<Eigen::MatrixXd> M) const override;
  void CalcBiasTorques(Eigen::Ref<Eigen::VectorXd> h) const override;
  void CalcGravityTorques(Eigen::Ref<Eigen::VectorXd> g) const override;

  /// Inverse dynamics tau = M vdot + h at the current state (recursive Newton-Euler). Allocation-free.
  void CalcInverseDynamics(const Eigen::Ref<const Eigen::VectorXd>& vdot, Eigen::Ref<Eigen::VectorXd> tau) const;

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Options& options() const { return options_; }

 private:
  // RNEA with the given accelerations (nullptr: zero), velocity terms on/off, gravity on/off.
  void Rnea(const double* vdot, bool with_velocity, bool with_gravity, Eigen::Ref<Eigen::VectorXd> tau) const;
  void CheckFrame(int frame) const;

  int n_ = 0;
  Options options_;
  std::vector<DhRow> dh_;
  std::vector<Matrix6d> I_body_;  // spatial inertia of each link about its own frame origin, in its frame
  std::vector<std::string> names_;
  std::vector<int> frame_link_;          // link of each frame (0 = base)
  std::vector<Eigen::Isometry3d> X_LF_;  // frame pose in its link frame
  Eigen::Vector3d gravity_W_;
  Eigen::VectorXd reflected_;
  // State-dependent, filled by SetState.
  Eigen::VectorXd q_, v_;
  std::vector<Eigen::Isometry3d> X_W_;  // X_Wi, i = 0..n
  std::vector<Vector6d> S_;             // joint motion subspaces in W
  std::vector<Vector6d> V_;             // link spatial velocities in W (about W's origin)
  std::vector<Matrix6d> I_W_;           // link spatial inertias in W (about W's origin)
  // Scratch for the const queries.
  mutable std::vector<Vector6d> a_, f_;
  mutable std::vector<Matrix6d> Ic_;
};

}  // namespace palpate
