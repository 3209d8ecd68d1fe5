#include "diagrams/view_frames.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/robot/inverse_kinematics.h"
#include "systems/sensors/biotac_geometry.h"

namespace palpate {
namespace {

// Rounded so that the JSON stays compact: positions to 0.1 um, unit quantities to 1e-6.
double Round(double v, double scale) { return std::round(v * scale) / scale; }

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {Round(p.x(), 1e7), Round(p.y(), 1e7), Round(p.z(), 1e7), Round(q.w(), 1e6),
          Round(q.x(), 1e6), Round(q.y(), 1e6), Round(q.z(), 1e6)};
}

nlohmann::json ObjectJson(const CompliantObject& o) {
  nlohmann::json j;
  j["shape"] = o.shape_name();
  j["material"] = o.material().name;
  j["X_WO"] = PoseJson(o.X_WO());
  j["stiffness_Pa_per_m"] = o.foundation_stiffness();
  if (const auto* lump = dynamic_cast<const SlabWithBuriedLump*>(&o)) {
    j["kind"] = "lump";
    j["thickness_m"] = lump->thickness();
    j["lump_radius_m"] = lump->lump_radius();
    j["lump_depth_m"] = lump->lump_depth();
  } else if (const auto* slab = dynamic_cast<const CompliantSlab*>(&o)) {
    j["kind"] = "slab";
    j["thickness_m"] = slab->thickness();
  } else if (const auto* sphere = dynamic_cast<const CompliantSphere*>(&o)) {
    j["kind"] = "sphere";
    j["radius_m"] = sphere->radius();
  } else if (const auto* cylinder = dynamic_cast<const CompliantCylinder*>(&o)) {
    j["kind"] = "cylinder";
    j["radius_m"] = cylinder->radius();
  } else {
    j["kind"] = "unknown";
  }
  return j;
}

}  // namespace

std::vector<int> SubsampleRows(const std::vector<double>& t, double max_rate_hz) {
  std::vector<int> kept;
  const double period = 1.0 / max_rate_hz;
  for (int i = 0; i < static_cast<int>(t.size()); ++i)
    if (kept.empty() || t[i] - t[kept.back()] >= period - 1e-9) kept.push_back(i);
  return kept;
}

ArmBodies::ArmBodies(const WamConfig& config) : model_(config) {
  names = {"base", "link1", "link2", "link3", "link4", "link5", "link6", "link7"};
  for (const WeldedBody& b : WamToolBodies(config)) {
    names.push_back(b.name);
    X_7body_.push_back(b.X_LB);
  }
  biotac_frame_ = model_.FrameIndex("biotac");
}

std::vector<Eigen::Isometry3d> ArmBodies::Poses(const Eigen::Matrix<double, 7, 1>& q) {
  model_.SetState(q, Eigen::Matrix<double, 7, 1>::Zero());
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= 7; ++i) poses.push_back(model_.CalcFramePose(i));
  for (const Eigen::Isometry3d& X_7B : X_7body_) poses.push_back(poses[7] * X_7B);
  return poses;
}

nlohmann::json MakeViewFrames(const ExplorationDiagram& e, const std::vector<TraceRow>& rows, double max_rate_hz) {
  const WamBioTacPlant& plant = *e.plant;
  const SkinContact& contact = plant.skin_contact();
  const SkinMesh& mesh = contact.mesh();
  const CompliantObject& object = plant.object();

  nlohmann::json j;
  j["format"] = kViewFramesFormat;
  nlohmann::json& m = j["mesh"];
  m["patches"] = mesh.num_patches();
  nlohmann::json pos = nlohmann::json::array(), nrm = nlohmann::json::array();
  for (int i = 0; i < mesh.num_patches(); ++i)
    for (int k = 0; k < 3; ++k) {
      pos.push_back(Round(mesh.position(k, i), 1e7));
      nrm.push_back(Round(mesh.normal(k, i), 1e4));
    }
  m["position_B_m"] = std::move(pos);
  m["normal_B"] = std::move(nrm);
  m["skin_offset_m"] = mesh.fluid_gap + mesh.skin_thickness;
  j["object"] = ObjectJson(object);

  DhRobotModel model(plant.config().arm);
  const int biotac = model.FrameIndex("biotac");
  IkOptions ik;
  ik.nullspace_gain = 0.0;  // the least change from the encoders' angles
  ik.max_iterations = 100;
  ik.tolerance = 1e-10;
  SkinContactWorkspace ws = contact.MakeWorkspace();
  SkinState skin;
  skin.Resize(contact.shared_mesh());
  SkinContactResult result;
  std::vector<double> t;
  for (const TraceRow& r : rows) t.push_back(r.t);
  nlohmann::json frames = nlohmann::json::array();
  Eigen::VectorXd seed;
  for (int i : SubsampleRows(t, max_rate_hz)) {
    const TraceRow& r = rows[i];
    nlohmann::json f;
    f["t"] = Round(r.t, 1e4);
    seed = r.q;
    const IkResult q = SolveInverseKinematics(model, biotac, r.X_WB, seed, ik);
    nlohmann::json qj = nlohmann::json::array();
    for (int k = 0; k < 7; ++k) qj.push_back(Round(q.q[k], 1e7));
    f["q"] = std::move(qj);
    f["ik_error_m"] = Round(q.position_error, 1e9);
    f["X_WB"] = PoseJson(r.X_WB);
    contact.Evaluate(r.X_WB, Vector6d::Zero(), object, Eigen::Vector3d::Zero(), &ws, &skin, &result);
    nlohmann::json patches = nlohmann::json::array();
    for (int p = 0; p < mesh.num_patches(); ++p) {
      const double pressure = skin.contact_pressure[p];
      if (pressure <= 0) continue;
      // The object's indentation under the patch: its pressure over the foundation's local stiffness.
      const Eigen::Vector3d q_W =
          r.X_WB * (mesh.position.col(p) + (mesh.fluid_gap + mesh.skin_thickness) * mesh.normal.col(p));
      const ObjectContactPoint cp = object.CalcContactPoint(object.X_WO().inverse() * q_W);
      const double w = cp.stiffness > 0 ? pressure / cp.stiffness : 0.0;
      patches.push_back({p, Round(pressure * 1e-3, 100), Round(w * 1e6, 10)});
    }
    f["patches"] = std::move(patches);
    f["F_model_N"] = Round(result.normal_force, 1e4);
    frames.push_back(std::move(f));
  }
  j["frames"] = std::move(frames);
  return j;
}

void WriteViewFrames(const ExplorationDiagram& e, const std::vector<TraceRow>& rows, const std::string& path) {
  const nlohmann::json j = MakeViewFrames(e, rows);
  std::ofstream out(path);
  out << j.dump() << "\n";
  if (!out) throw std::runtime_error(fmt::format("cannot write the viewer's frames '{}'", path));
}

}  // namespace palpate
