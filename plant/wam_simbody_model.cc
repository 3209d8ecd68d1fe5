#include "plant/wam_simbody_model.h"

#include <stdexcept>
#include <utility>

namespace palpate {
namespace {

// Applies what the owner wrote into WamAppliedForces. Its potential energy is zero: the cable springs live outside
// Simbody and their energy is counted by WamMultibody.
class AppliedForceImpl : public SimTK::Force::Custom::Implementation {
 public:
  AppliedForceImpl(std::shared_ptr<WamAppliedForces> f, SimTK::MobilizedBodyIndex biotac)
      : f_(std::move(f)), biotac_(biotac) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override {
    if (f_->mobility.size() == mobility_forces.size()) mobility_forces += f_->mobility;
    if (biotac_.isValid() && biotac_ != SimTK::GroundIndex) body_forces[biotac_] += f_->biotac;
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  std::shared_ptr<WamAppliedForces> f_;
  SimTK::MobilizedBodyIndex biotac_;
};

SimTK::Transform DhFixedPart(const DhRow& r) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translate(Eigen::Vector3d(0, 0, r.d));
  X.translate(Eigen::Vector3d(r.a, 0, 0));
  X.rotate(Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX()));
  return ToSimTK(X);
}

}  // namespace

SimTK::Transform ToSimTK(const Eigen::Isometry3d& X) {
  SimTK::Mat33 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = X.linear()(r, c);
  const Eigen::Vector3d p = X.translation();
  return SimTK::Transform(SimTK::Rotation(R, true), SimTK::Vec3(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d ToEigen(const SimTK::Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = X.R().asMat33()(r, c);
    out.translation()[r] = X.p()[r];
  }
  return out;
}

SimTK::MassProperties ToSimTK(const RigidBodyParameters& b) {
  // Simbody wants the inertia about the body origin: parallel-axis shift from the COM.
  const Eigen::Vector3d& c = b.p_com;
  const Eigen::Matrix3d I = b.I_com + b.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  return SimTK::MassProperties(b.mass, SimTK::Vec3(c.x(), c.y(), c.z()),
                               SimTK::Inertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

WamSimbodyModel::WamSimbodyModel(const WamConfig& c)
    : matter_(system_), forces_(system_), applied_(std::make_shared<WamAppliedForces>()), gravity_(0, 0, -c.gravity) {
  SimTK::MobilizedBody parent = matter_.Ground();
  frames_.push_back({"base", SimTK::GroundIndex, SimTK::Transform()});
  for (int i = 0; i < 7; ++i) {
    if (!(c.links[i].mass > 0.0)) {
      throw std::invalid_argument("WamSimbodyModel (plant/wam_simbody_model.cc): WamConfig.links[" + std::to_string(i) +
                                  "].mass must be > 0 for a Simbody pin body");
    }
    SimTK::Body::Rigid body(ToSimTK(c.links[i]));
    SimTK::MobilizedBody::Pin pin(parent, SimTK::Transform(), body, ~DhFixedPart(c.dh[i]));
    links_.push_back(pin);
    frames_.push_back({"link" + std::to_string(i + 1), pin.getMobilizedBodyIndex(), SimTK::Transform()});
    parent = pin;
  }
  biotac_body_ = SimTK::GroundIndex;
  std::vector<std::pair<std::string, SimTK::MobilizedBodyIndex>> tool_bodies;
  for (const auto& b : WamToolBodies(c)) {
    SimTK::Body::Rigid body(ToSimTK(b.inertia));
    SimTK::MobilizedBody::Weld weld(links_.back(), ToSimTK(b.X_LB), body, SimTK::Transform());
    tool_bodies.emplace_back(b.name, weld.getMobilizedBodyIndex());
    if (b.name == "biotac") biotac_body_ = weld.getMobilizedBodyIndex();
  }
  for (const ToolFrame& f : WamToolFramesOnBodies(c)) {
    SimTK::MobilizedBodyIndex on = f.body.empty() ? links_.back().getMobilizedBodyIndex() : SimTK::MobilizedBodyIndex();
    for (const auto& [name, index] : tool_bodies)
      if (name == f.body) on = index;
    if (!on.isValid()) {
      throw std::invalid_argument("WamSimbodyModel (plant/wam_simbody_model.cc): tool frame '" + f.name +
                                  "' is on body '" + f.body + "', which is not one of the tool's bodies");
    }
    frames_.push_back({f.name, on, ToSimTK(f.X_BF)});
  }
  SimTK::Force::Gravity(forces_, matter_, SimTK::UnitVec3(-SimTK::ZAxis), c.gravity);
  SimTK::Force::Custom(forces_, new AppliedForceImpl(applied_, biotac_body_));
  state_ = system_.realizeTopology();
  applied_->mobility = SimTK::Vector(matter_.getNumMobilities(), 0.0);
  system_.realize(state_, SimTK::Stage::Position);
}

void WamSimbodyModel::CalcGravityBodyForces(SimTK::Vector_<SimTK::SpatialVec>& forces) const {
  const int nb = matter_.getNumBodies();
  if (forces.size() != nb) forces.resize(nb);
  forces[0] = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
  for (SimTK::MobilizedBodyIndex b(1); b < nb; ++b) {
    const SimTK::MobilizedBody& mobod = matter_.getMobilizedBody(b);
    const double m = mobod.getBodyMass(state_);
    const SimTK::Vec3 r = mobod.getBodyRotation(state_) * mobod.getBodyMassCenterStation(state_);
    forces[b] = SimTK::SpatialVec(r % (m * gravity_), m * gravity_);
  }
}

}  // namespace palpate
