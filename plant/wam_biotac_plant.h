#pragma once
// WamBioTacPlant: the continuous plant of the exploration diagram (docs/architecture.md, "Data flow"): the Simbody WAM
// with cable drives, the BH-280 finger and the BioTac body (WamMultibody), pressing a compliant object of a pose
// the controllers are not told, through the distributed skin contact (SkinContact).
//
//              +------------------+
//   torque --->|                  |---> encoders           (14: drive-side angles, rates)
//   (7, N m)   |  WamBioTacPlant  |---> link_angles        (7)
//              |                  |---> biotac_pose        (Eigen::Isometry3d, X_WB)
//              |                  |---> biotac_velocity    (6: V_WB = [w; v] in W)
//              |                  |---> skin_state         (SkinState: the sensor model's input)
//              |                  |---> contact_wrench_B   (6: [torque; force] on the BioTac about B, in B: truth)
//              |                  |---> object_indentation (2: max, projected-area mean; m: truth)
//              |                  |---> contact            (SkinContactResult: the whole contact summary, truth)
//              |                  |---> fluid_pressure     (1: Pa, for the sensor's 2200 Hz PAC samples)
//              |                  |---> fluid_pressure_rate (1: Pa/s, for the sensor's pressure knots)
//              +------------------+
//
// Continuous state (31): WamMultibody's 28 [q u theta_m omega_m] then the skin shear state (3, frame B).
// The torque commands act on the drives; the encoders read the drive side. One evaluation of the contact per
// continuous state is shared by the derivatives and every output (a per-context cache, keyed on the state's values
// so that a change of the torque input or of other blocks' state does not solve the same contact again; it also
// owns that context's Simbody system, so contexts in different threads never share one).
//
// Two meshes (dynamics_patches > 0): the mechanics (derivatives, contact wrench, fluid pressure, the truth
// outputs) use a coarse skin mesh, evaluated at every right-hand side; skin_state, which only the sensor reads
// (at its 100 Hz frames when it takes fluid_pressure separately), is solved on the fine mesh at the same pose and
// shear. The coarse mesh integrates the same skin law over 3 x 3 quadrature points per patch, so its force and
// volume differ from the fine mesh's by about 1% (WamBioTacPlantTest.CoarseDynamicsMeshMatchesTheFineMesh); the
// sensor's per-patch compressions keep the fine mesh's resolution under the electrodes.

#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plant/biotac_core_geometry.h"
#include "plant/compliant_object.h"
#include "plant/skin_contact.h"
#include "plant/wam_multibody.h"
#include "systems/framework/leaf_system.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {

struct WamBioTacPlantConfig {
  WamConfig arm = DefaultWamConfig();
  WamMultibodyOptions multibody;
  SkinMeshOptions mesh;  ///< the skin the sensor sees (skin_state)
  /// > 0 and below mesh.num_patches: the mechanics use a coarser mesh of about this many patches (file comment).
  int dynamics_patches = 0;
  SkinContactOptions contact;
  /// The object pressed; required. Its pose X_WO is the world's secret.
  std::shared_ptr<const CompliantObject> object;
  /// Initial link angles (rad); empty: the arm's pressing pose. The arm starts at rest there, drives holding it
  /// against gravity.
  Eigen::VectorXd q0;
};

class WamBioTacPlant final : public LeafSystem {
 public:
  static constexpr int kNumStates = WamMultibody::kNumStates + SkinContact::kShearStateSize;

  explicit WamBioTacPlant(WamBioTacPlantConfig config);
  ~WamBioTacPlant() override;

  const WamBioTacPlantConfig& config() const { return config_; }
  const CompliantObject& object() const { return *config_.object; }
  /// The contact of the sensor's mesh (skin_state).
  const SkinContact& skin_contact() const { return *contact_; }
  /// The contact the mechanics use (the same object as skin_contact() with one mesh).
  const SkinContact& dynamics_contact() const { return *dynamics_contact_; }
  const std::shared_ptr<const SkinMesh>& skin_mesh() const { return mesh_; }
  /// The drive torques that hold the initial state at rest (gravity), for a controller's first command.
  const Eigen::VectorXd& initial_hold_torque() const { return hold_torque_; }

  const VectorInputPort& torque_port() const { return torque_; }
  const VectorOutputPort& encoders_port() const { return encoders_; }
  const VectorOutputPort& link_angles_port() const { return link_angles_; }
  const AbstractOutputPort<Eigen::Isometry3d>& biotac_pose_port() const { return pose_; }
  const VectorOutputPort& biotac_velocity_port() const { return velocity_; }
  const AbstractOutputPort<SkinState>& skin_state_port() const { return skin_; }
  const VectorOutputPort& contact_wrench_B_port() const { return wrench_; }
  const VectorOutputPort& object_indentation_port() const { return indentation_; }
  const AbstractOutputPort<SkinContactResult>& contact_port() const { return contact_out_; }
  const VectorOutputPort& fluid_pressure_port() const { return pressure_; }
  const VectorOutputPort& fluid_pressure_rate_port() const { return pressure_rate_; }
  // The same ports under their older names, for code not yet moved to the *_port() accessors.
  InputPort torque() const { return torque_; }
  OutputPort encoders() const { return encoders_; }
  OutputPort link_angles() const { return link_angles_; }
  OutputPort biotac_pose() const { return pose_; }
  OutputPort biotac_velocity() const { return velocity_; }
  OutputPort skin_state() const { return skin_; }
  OutputPort contact_wrench_B() const { return wrench_; }
  OutputPort object_indentation() const { return indentation_; }
  OutputPort contact() const { return contact_out_; }
  OutputPort fluid_pressure() const { return pressure_; }
  OutputPort fluid_pressure_rate() const { return pressure_rate_; }

  /// Puts the plant at rest at link angles q (drives wound up against gravity) in `context` (a root context that
  /// contains this plant); returns the holding drive torques.
  Eigen::VectorXd SetRestState(Context* context, const Eigen::VectorXd& q) const;

  /// The energy of the arm (kinetic + gravity + cable springs) at the context's state (J).
  double CalcArmEnergy(const LeafContext& context) const;

  /// Everything one evaluation computes; per context (see the file comment).
  struct Evaluation;

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const override;
  const Evaluation& Evaluate(const LeafContext& context) const;
  // This context's cache entry (mutable: it is scratch, see the file comment).
  Evaluation& Scratch(const LeafContext& context) const;
  // Evaluate() plus the fine mesh's skin state (the same as Evaluate()'s with one mesh).
  const SkinState& EvaluateSkin(const LeafContext& context) const;

  // Where the parts of the continuous state start: WamMultibody's [q u theta_m omega_m] (its layout, 7 each), then
  // the skin shear (3).
  static constexpr int kDriveAnglesAt = 2 * WamMultibody::kNumJoints;
  static constexpr int kDriveRatesAt = 3 * WamMultibody::kNumJoints;
  static constexpr int kShearAt = WamMultibody::kNumStates;

  WamBioTacPlantConfig config_;
  std::shared_ptr<const SkinMesh> mesh_;
  std::shared_ptr<const SkinContact> contact_, dynamics_contact_;
  Eigen::VectorXd hold_torque_;
  VectorInputPort torque_;
  VectorOutputPort encoders_, link_angles_, velocity_, wrench_, indentation_, pressure_, pressure_rate_;
  AbstractOutputPort<Eigen::Isometry3d> pose_;
  AbstractOutputPort<SkinState> skin_;
  AbstractOutputPort<SkinContactResult> contact_out_;
  int scratch_ = -1;
};

}  // namespace palpate
