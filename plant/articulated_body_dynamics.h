#pragma once
// ArticulatedBodyDynamics: an allocation-free recursive multibody solver for a tree of pin joints with welded
// bodies, compiled from a WamSimbodyModel at construction. Simbody stays the model's source of truth: the bodies,
// their mobilizers, the inboard and outboard frames X_PF and X_BM, the mass properties and the gravity vector are
// all read from its SimbodyMatterSubsystem and force subsystem; nothing is taken from the WamConfig a second time.
// docs/fast_dynamics.md describes the algorithms and how they are checked against Simbody.
//
// What it computes for a state (q, u), in the conventions of Simbody (spatial vectors [angular; linear], forces at
// a frame's origin, everything expressed in Ground W):
//   - the forward dynamics udot of the mobility forces tau and one spatial force on a frame (articulated-body
//     algorithm, or the mass matrix and its Cholesky factor: two schemes that give the same udot);
//   - the mass matrix M(q) (composite-rigid-body algorithm);
//   - the bias forces h(q, u) = C(q, u) u + g(q), the mobility forces that hold udot = 0 against the velocity
//     products and gravity (recursive Newton-Euler);
//   - the pose, velocity and 6 x n Jacobian of any named frame of the model.
//
// Compilation: each Pin mobilizer becomes a joint of the recursion (its axis the common z of F and M, so that
// X_PB(q) = X_PF Rz(q) X_BM^-1), and each Weld body is folded into the nearest jointed ancestor: its mass
// properties join that body's spatial inertia and its frames are re-expressed on that body. A mobilizer of another
// type, a force element other than the uniform gravity and the owner's applied-force channel, or a body with
// prescribed motion or constraints is refused with an error that names it. The constructor then checks the
// compiled tables against Simbody at a test configuration (body poses and the mass matrix) and throws if they
// differ.
//
// The recursion works in Ground coordinates about W's origin (the "spatial" form): the bodies' inertias are
// rotated into W once per configuration, after which no coordinate transforms between bodies are needed in either
// pass. All workspaces are sized at construction; no method below allocates.
//
// Not thread-safe: one object per thread (it caches the last configuration).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace palpate {

class WamSimbodyModel;

class ArticulatedBodyDynamics {
 public:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  /// The most joints a compiled model may have (the workspaces are fixed-size).
  static constexpr int kMaxDofs = 7;
  using VectorNd = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;
  using MatrixNd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, kMaxDofs>;
  using Matrix6Nd = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDofs>;

  /// Compiles the recursion from `model`'s matter and force subsystems (at its state's instance values).
  explicit ArticulatedBodyDynamics(const WamSimbodyModel& model);
  ~ArticulatedBodyDynamics();
  ArticulatedBodyDynamics(const ArticulatedBodyDynamics&) = default;
  ArticulatedBodyDynamics& operator=(const ArticulatedBodyDynamics&) = default;

  int num_dofs() const { return n_; }
  /// The frames of the model (WamSimbodyModel::frames(), in its order), addressable by index.
  int num_frames() const { return static_cast<int>(frames_.size()); }
  const std::string& frame_name(int frame) const;
  /// The index of the named frame; throws std::invalid_argument naming the frame and listing those that exist.
  int FrameIndex(const std::string& name) const;
  /// The gravity vector read from the model (m/s^2, in W).
  const Eigen::Vector3d& gravity() const { return gravity_; }

  /// Sets the configuration and rates; every Calc below is of this state. The kinematics (poses, joint axes,
  /// velocities, inertias in W) are computed here, once. q and u have num_dofs() entries.
  void SetState(const double* q, const double* u);

  /// X_WF of a frame, V_WF = [w; v] of its origin, and its Jacobian J (6 x n, V_WF = J u).
  Eigen::Isometry3d CalcFramePose(int frame) const;
  Vector6d CalcFrameVelocity(int frame) const;
  void CalcFrameJacobian(int frame, Matrix6Nd* J) const;

  /// udot from the mobility forces tau (n) and a spatial force F_Fo_W = [torque; force] applied to the body of
  /// `frame` at the frame's origin, in W (frame < 0: none). Articulated-body algorithm, O(n).
  void CalcForwardDynamics(const double* tau, int frame, const Vector6d& F_Fo_W, double* udot);
  /// The same udot from the mass matrix and the bias forces: M udot = tau + J_F^T F - h (Cholesky of M).
  void CalcForwardDynamicsCrb(const double* tau, int frame, const Vector6d& F_Fo_W, double* udot);
  /// M(q), n x n (composite-rigid-body algorithm).
  void CalcMassMatrix(MatrixNd* M);
  /// h(q, u) = C(q, u) u + g(q): the mobility forces that give udot = 0 with nothing else applied.
  void CalcBiasForces(VectorNd* h);
  /// Kinetic energy of the bodies (J).
  double CalcKineticEnergy() const;
  /// Gravity potential energy of the bodies (J), zero with every centre of mass at W's origin level.
  double CalcGravityPotentialEnergy() const;

 private:
  // One rigid group: a jointed body and the bodies welded to it, as one spatial inertia in its body frame.
  struct Body {
    int parent = -1;                                     // index of the parent group, -1: Ground
    Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();  // joint frame F in the parent group's frame
    Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_MB = Eigen::Matrix3d::Identity();  // body frame in the joint's moving frame M
    Eigen::Vector3d p_MB = Eigen::Vector3d::Zero();
    double mass = 0.0;
    Eigen::Vector3d com_B = Eigen::Vector3d::Zero();    // centre of mass in B
    Eigen::Matrix3d I_com_B = Eigen::Matrix3d::Zero();  // inertia about the centre of mass, in B
  };
  struct Frame {
    std::string name;
    int body = -1;  // group index, -1: Ground
    Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
  };
  // Per-configuration kinematics, in W.
  struct Kinematics {
    Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
    Vector6d S = Vector6d::Zero();     // joint motion subspace about W's origin
    Vector6d v = Vector6d::Zero();     // body spatial velocity about W's origin
    Vector6d c = Vector6d::Zero();     // velocity-product acceleration S' u
    Matrix6d I = Matrix6d::Zero();     // spatial inertia about W's origin
    Vector6d Iv = Vector6d::Zero();    // I v
    Vector6d bias = Vector6d::Zero();  // v x* (I v)
  };
  // Workspaces of the recursions.
  struct Work {
    Matrix6d IA = Matrix6d::Zero();
    Vector6d pA = Vector6d::Zero();
    Vector6d U = Vector6d::Zero();
    double D = 0.0, uu = 0.0;
    Vector6d a = Vector6d::Zero();
    Vector6d f = Vector6d::Zero();
  };

  // Adds the applied spatial force on `frame` (at its origin, in W) into per-body forces about W's origin.
  Vector6d ForceAboutOrigin(int frame, const Vector6d& F_Fo_W) const;
  void CheckAgainstSimbody(const WamSimbodyModel& model);

  int n_ = 0;
  std::vector<Body> bodies_;
  std::vector<Frame> frames_;
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  std::vector<Kinematics> kin_;
  std::vector<Work> work_;
  VectorNd u_;
  MatrixNd M_;
  VectorNd h_;
  Eigen::LLT<MatrixNd> llt_;
};

}  // namespace palpate
