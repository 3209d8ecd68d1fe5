#include "plant/wam_biotac_plant.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/context.h"

namespace palpate {

// Per-context scratch: the context's own Simbody system, the contact workspace and the last evaluation. Copying it
// (when a context is created) builds a fresh WamMultibody, so no two contexts share mutable Simbody state.
struct WamBioTacPlant::Evaluation {
  Evaluation() = default;
  Evaluation(const WamConfig& arm, const WamMultibodyOptions& options, const SkinContact& dynamics,
             const SkinContact& fine)
      : arm_config(arm),
        multibody_options(options),
        multibody(std::make_shared<WamMultibody>(arm, options)),
        workspace(dynamics.MakeWorkspace()),
        fine_workspace(fine.MakeWorkspace()) {
    skin.Resize(dynamics.shared_mesh());
    fine_skin.Resize(fine.shared_mesh());
  }
  Evaluation(const Evaluation& other)
      : arm_config(other.arm_config),
        multibody_options(other.multibody_options),
        multibody(other.multibody ? std::make_shared<WamMultibody>(other.arm_config, other.multibody_options)
                                  : nullptr),
        workspace(other.workspace),
        fine_workspace(other.fine_workspace),
        skin(other.skin),
        fine_skin(other.fine_skin),
        result(other.result),
        fine_result(other.fine_result) {}
  Evaluation& operator=(const Evaluation& other) {
    if (this != &other) {
      Evaluation copy(other);
      std::swap(*this, copy);
    }
    return *this;
  }
  Evaluation(Evaluation&&) = default;
  Evaluation& operator=(Evaluation&&) = default;

  WamConfig arm_config;
  WamMultibodyOptions multibody_options;
  std::shared_ptr<WamMultibody> multibody;
  SkinContactWorkspace workspace, fine_workspace;
  // The continuous state this evaluation is of (valid once evaluated), and whether fine_skin is of it too.
  std::array<double, WamBioTacPlant::kNumStates> x{};
  bool valid = false, fine_valid = false;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Vector6d V_WB = Vector6d::Zero();
  SkinState skin, fine_skin;
  SkinContactResult result, fine_result;
};

WamBioTacPlant::WamBioTacPlant(WamBioTacPlantConfig config) : config_(std::move(config)) {
  if (!config_.object)
    throw std::invalid_argument("WamBioTacPlant: the config has no object to press (set config.object)");
  Eigen::VectorXd q0 = config_.q0.size() ? config_.q0 : Eigen::VectorXd(WamPressingPose());
  if (q0.size() != 7)
    throw std::invalid_argument(fmt::format("WamBioTacPlant: q0 has {} entries, the WAM has 7 joints", q0.size()));
  if (config_.dynamics_patches < 0)
    throw std::invalid_argument(
        fmt::format("WamBioTacPlant: dynamics_patches = {} must be >= 0 (0: the mechanics use the sensor's mesh)",
                    config_.dynamics_patches));
  BioTacCoreGeometry core;
  mesh_ = core.MakeSkinMesh(config_.mesh);
  contact_ = std::make_shared<SkinContact>(mesh_, config_.contact);
  dynamics_contact_ = contact_;
  if (config_.dynamics_patches > 0 && config_.dynamics_patches < config_.mesh.num_patches) {
    SkinMeshOptions coarse = config_.mesh;
    coarse.num_patches = config_.dynamics_patches;
    dynamics_contact_ = std::make_shared<SkinContact>(core.MakeSkinMesh(coarse), config_.contact);
  }

  Evaluation scratch(config_.arm, config_.multibody, *dynamics_contact_, *contact_);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(kNumStates);
  hold_torque_.resize(7);
  scratch.multibody->MakeRestState(q0, x0.data(), hold_torque_);

  torque_ = DeclareVectorInputPort("torque", 7, {}, "joint_torque");
  DeclareContinuousState(x0, Dependencies::AllInputs());
  encoders_ = DeclareVectorOutputPort(
      "encoders", 14,
      [](const LeafContext& c, VectorRef y) {
        const auto x = c.continuous_state();
        y.head<7>() = x.segment<7>(kDriveAnglesAt);
        y.tail<7>() = x.segment<7>(kDriveRatesAt);
      },
      Dependencies::None(), {}, "joint_encoders");
  link_angles_ = DeclareVectorOutputPort(
      "link_angles", 7, [](const LeafContext& c, VectorRef y) { y = c.continuous_state().head<7>(); },
      Dependencies::None(), {}, "joint_angle");
  pose_ = DeclareAbstractOutputPort<Eigen::Isometry3d>(
      "biotac_pose", Eigen::Isometry3d::Identity(),
      [this](const LeafContext& c, Eigen::Isometry3d* X) { *X = Evaluate(c).X_WB; }, Dependencies::None());
  velocity_ = DeclareVectorOutputPort(
      "biotac_velocity", 6, [this](const LeafContext& c, VectorRef y) { y = Evaluate(c).V_WB; }, Dependencies::None());
  SkinState skin_model;
  skin_model.Resize(mesh_);
  skin_ = DeclareAbstractOutputPort<SkinState>(
      "skin_state", skin_model, [this](const LeafContext& c, SkinState* s) { *s = EvaluateSkin(c); },
      Dependencies::None());
  wrench_ = DeclareVectorOutputPort("contact_wrench_B", 6,
                                    [this](const LeafContext& c, VectorRef y) {
                                      const Evaluation& e = Evaluate(c);
                                      const Eigen::Matrix3d R_BW = e.X_WB.linear().transpose();
                                      y.head<3>() = R_BW * e.result.F_B_W.head<3>();
                                      y.tail<3>() = R_BW * e.result.F_B_W.tail<3>();
                                    },
                                    Dependencies::None(), {"tx", "ty", "tz", "fx", "fy", "fz"});
  indentation_ = DeclareVectorOutputPort("object_indentation", 2,
                                         [this](const LeafContext& c, VectorRef y) {
                                           const Evaluation& e = Evaluate(c);
                                           y << e.result.max_indentation, e.result.mean_indentation;
                                         },
                                         Dependencies::None(), {"max", "mean"});
  contact_out_ = DeclareAbstractOutputPort<SkinContactResult>(
      "contact", SkinContactResult{}, [this](const LeafContext& c, SkinContactResult* r) { *r = Evaluate(c).result; },
      Dependencies::None());
  pressure_ = DeclareVectorOutputPort(
      "fluid_pressure", 1, [this](const LeafContext& c, VectorRef y) { y[0] = Evaluate(c).result.fluid_pressure; },
      Dependencies::None());
  pressure_rate_ = DeclareVectorOutputPort(
      "fluid_pressure_rate", 1,
      [this](const LeafContext& c, VectorRef y) { y[0] = Evaluate(c).result.fluid_pressure_rate; },
      Dependencies::None());
  scratch_ = DeclareCacheEntry<Evaluation>(std::move(scratch), nullptr);
}

WamBioTacPlant::~WamBioTacPlant() = default;

WamBioTacPlant::Evaluation& WamBioTacPlant::Scratch(const LeafContext& context) const {
  const Context& root = context.root();
  return root.mutable_cache_value(root.leaf_index(*this), scratch_).get_mutable<Evaluation>();
}

const WamBioTacPlant::Evaluation& WamBioTacPlant::Evaluate(const LeafContext& context) const {
  Evaluation& e = Scratch(context);
  const auto x = context.continuous_state();
  // Keyed on the values: at a controller tick the torque input changes but the state does not, and the first
  // right-hand side after the restart is at the state of the last one (the FSAL stage).
  if (e.valid && std::memcmp(e.x.data(), x.data(), sizeof(double) * kNumStates) == 0) return e;
  std::copy(x.data(), x.data() + kNumStates, e.x.begin());
  e.valid = true;
  e.fine_valid = false;
  e.multibody->CalcBioTacKinematics(x.data(), &e.X_WB, &e.V_WB);  // one realization of Simbody's state
  const Eigen::Vector3d shear = x.segment<3>(kShearAt);
  dynamics_contact_->Evaluate(e.X_WB, e.V_WB, *config_.object, shear, &e.workspace, &e.skin, &e.result);
  return e;
}

const SkinState& WamBioTacPlant::EvaluateSkin(const LeafContext& context) const {
  Evaluate(context);
  Evaluation& e = Scratch(context);
  if (dynamics_contact_ == contact_) return e.skin;
  if (!e.fine_valid) {
    const Eigen::Vector3d shear(e.x[kShearAt], e.x[kShearAt + 1], e.x[kShearAt + 2]);
    contact_->Evaluate(e.X_WB, e.V_WB, *config_.object, shear, &e.fine_workspace, &e.fine_skin, &e.fine_result);
    e.fine_valid = true;
  }
  return e.fine_skin;
}

void WamBioTacPlant::DoCalcTimeDerivatives(const LeafContext& context, VectorRef xdot) const {
  const Evaluation& e = Evaluate(context);
  const auto x = context.continuous_state();
  const auto tau = EvalVectorInput(context, torque_);
  e.multibody->CalcDerivatives(x.data(), tau, e.result.F_B_W, xdot.data());
  xdot.segment<3>(kShearAt) = contact_->CalcShearRate(e.X_WB, e.V_WB, x.segment<3>(kShearAt), e.result);
}

Eigen::VectorXd WamBioTacPlant::SetRestState(Context* context, const Eigen::VectorXd& q) const {
  Evaluation& e = context->mutable_cache_value(context->leaf_index(*this), scratch_).get_mutable<Evaluation>();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumStates);
  Eigen::VectorXd hold(7);
  e.multibody->MakeRestState(q, x.data(), hold);
  context->get_mutable_continuous_state(*this) = x;
  e.workspace.Reset();
  e.fine_workspace.Reset();
  e.valid = e.fine_valid = false;
  return hold;
}

double WamBioTacPlant::CalcArmEnergy(const LeafContext& context) const {
  Evaluation& e = Scratch(context);
  return e.multibody->CalcTotalEnergy(context.continuous_state().data());
}

}  // namespace palpate
