#pragma once
// WamSimbodyModel: the Simbody system of the WAM arm with its tool bodies, built from a WamConfig. INTERNAL to
// plant/ (it includes Simbody): WamMultibody and SimbodyRobotModel hold one behind their pimpl.
//
// Topology: Ground -> 7 Pin mobilizers following standard DH (X_PF = identity on DH frame i-1, X_BM the inverse of
// Tz(d) Tx(a) Rx(alpha), so X_P,B = Rz(q) Tz(d) Tx(a) Rx(alpha)); bodies in their DH link frames with the
// libbarrett inertias; "hand", "finger_inner", "finger_distal", "biotac" welded to link 7 (the finger's joints are
// fixed). Gravity g along -z of Ground. One Force::Custom applies the generalized forces and the BioTac spatial force
// that the owner writes into applied_forces() before realizing Dynamics.

#include <memory>
#include <string>
#include <vector>

#include <Simbody.h>

#include "systems/robot/wam_parameters.h"

namespace palpate {

/// The forces the owner of a WamSimbodyModel applies: joint (mobility) forces and a spatial force on the BioTac
/// body at its origin, in Ground.
struct WamAppliedForces {
  SimTK::Vector mobility;                                    ///< one per joint (N m)
  SimTK::SpatialVec biotac{SimTK::Vec3(0), SimTK::Vec3(0)};  ///< [torque; force] at B's origin, in Ground
};

class WamSimbodyModel {
 public:
  struct Frame {
    std::string name;
    SimTK::MobilizedBodyIndex body;
    SimTK::Transform X_BF;
  };

  explicit WamSimbodyModel(const WamConfig& config);
  WamSimbodyModel(const WamSimbodyModel&) = delete;
  WamSimbodyModel& operator=(const WamSimbodyModel&) = delete;

  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::GeneralForceSubsystem& forces() const { return forces_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::State& state() { return state_; }
  const SimTK::State& state() const { return state_; }
  WamAppliedForces& applied_forces() { return *applied_; }
  const std::vector<Frame>& frames() const { return frames_; }
  /// The BioTac body (Ground if the config has no hand).
  SimTK::MobilizedBodyIndex biotac_body() const { return biotac_body_; }
  const SimTK::MobilizedBody& link(int i) const { return links_.at(static_cast<std::size_t>(i)); }

  /// Body forces of gravity on every body (at the body origins, in Ground), for the current state (>= Position).
  void CalcGravityBodyForces(SimTK::Vector_<SimTK::SpatialVec>& forces) const;

 private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::shared_ptr<WamAppliedForces> applied_;
  std::vector<SimTK::MobilizedBody> links_;
  std::vector<Frame> frames_;
  SimTK::MobilizedBodyIndex biotac_body_;
  SimTK::Vec3 gravity_;
  SimTK::State state_;
};

/// Eigen <-> SimTK conversions used in plant/.
SimTK::Transform ToSimTK(const Eigen::Isometry3d& X);
Eigen::Isometry3d ToEigen(const SimTK::Transform& X);
SimTK::MassProperties ToSimTK(const RigidBodyParameters& b);

}  // namespace palpate
