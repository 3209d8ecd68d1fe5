// Where the orientation servo (systems/controllers/orientation_servo.h) balances its electrode pairs, measured on the
// real skin contact (plant/skin_contact.h) and sensor model (systems/sensors/biotac_sensor_model.h): the facet,
// turned by a few degrees about x_P or y_P, pressed quasi-statically to 10 N into each of the five materials. The
// servo stops turning where its pair difference crosses zero (the "null"); a null away from 0 deg is a tilt error the
// servo cannot see. Raw changes from rest (Table 1 as printed) put the roll null ~2.5 deg from flat on the rubbers,
// because the electrodes' resting counts (their gains) differ by up to 16%; the servo's per-electrode normalization
// and balance (OrientationServoConfig::normalize_by_rest, roll_balance) bring every null within 1.5 deg.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plant/biotac_core_geometry.h"
#include "plant/compliant_object.h"
#include "plant/materials.h"
#include "plant/skin_contact.h"
#include "systems/controllers/orientation_servo.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/robot/wam_parameters.h"
#include "systems/sensors/biotac_sensor_model.h"

namespace palpate {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kForce = 10.0;  // N, the press's target

struct PairChanges {
  double dE[4];    // E7..E10 minus rest (counts; negative under compression)
  double rest[4];  // resting counts of E7..E10
};

class TiltedPress {
 public:
  TiltedPress() : mesh_(core_.MakeSkinMesh()), contact_(mesh_), ws_(contact_.MakeWorkspace()), sensor_({}, mesh_) {
    skin_.Resize(mesh_);
    AluminumPlate far;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0, 0, 0.1);  // well above the surface
    contact_.Evaluate(X, Vector6d::Zero(), far, Eigen::Vector3d::Zero(), &ws_, &skin_, &result_);
    sensor_.ElectrodeValues(skin_, &rest_);
  }

  // The facet facing down (R_WB = Ry(30 deg)), turned by angle_deg about the world axis (x_W = y_P, y_W = x_P),
  // pushed into the surface z = 0 until the normal force is kForce.
  PairChanges At(const CompliantObject& object, const Eigen::Vector3d& axis_W, double angle_deg) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle_deg * kPi / 180, axis_W).matrix() *
                              Eigen::AngleAxisd(kPi / 6, Eigen::Vector3d::UnitY()).matrix();
    const auto pose = [&](double depth) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R;
      const Eigen::Vector3d p_P = R * Eigen::Vector3d(3.031e-3, 0, -3.330e-3);
      X.translation() = Eigen::Vector3d(-p_P.x(), -p_P.y(), core_.layer_thickness() - depth - p_P.z());
      return X;
    };
    double lo = 0.0, hi = 25e-3;
    for (int i = 0; i < 45; ++i) {
      const double mid = 0.5 * (lo + hi);
      contact_.Evaluate(pose(mid), Vector6d::Zero(), object, Eigen::Vector3d::Zero(), &ws_, &skin_, &result_);
      (result_.normal_force < kForce ? lo : hi) = mid;
    }
    contact_.Evaluate(pose(0.5 * (lo + hi)), Vector6d::Zero(), object, Eigen::Vector3d::Zero(), &ws_, &skin_, &result_);
    EXPECT_NEAR(result_.normal_force, kForce, 0.01);
    std::array<double, 19> E;
    sensor_.ElectrodeValues(skin_, &E);
    PairChanges p;
    for (int k = 0; k < 4; ++k) {
      p.dE[k] = E[6 + k] - rest_[6 + k];
      p.rest[k] = rest_[6 + k];
    }
    return p;
  }

 private:
  BioTacCoreGeometry core_;
  std::shared_ptr<const SkinMesh> mesh_;
  SkinContact contact_;
  SkinContactWorkspace ws_;
  BioTacSensorModel sensor_;
  SkinState skin_;
  SkinContactResult result_;
  std::array<double, 19> rest_{};
};

// The angle (deg) where the pair difference changes sign, interpolated linearly; NaN if it does not within the range.
double Null(const std::vector<double>& angles, const std::vector<double>& diffs) {
  for (std::size_t i = 0; i + 1 < angles.size(); ++i) {
    if ((diffs[i] <= 0 && diffs[i + 1] >= 0) || (diffs[i] >= 0 && diffs[i + 1] <= 0)) {
      if (diffs[i] == diffs[i + 1]) return angles[i];
      return angles[i] + (angles[i + 1] - angles[i]) * (-diffs[i]) / (diffs[i + 1] - diffs[i]);
    }
  }
  return std::nan("");
}

struct Nulls {
  double pitch, roll;
};

Nulls FindNulls(TiltedPress& press, const CompliantObject& object, const OrientationServo& servo) {
  const std::vector<double> angles = {-4, -2, -1, 0, 1, 2, 4};
  const auto& cfg = servo.config();
  std::vector<double> pitch, roll;
  for (double a : angles) {
    // Turning about y_W (= x_P) tilts the facet along y_P: E7 vs E10 differ (roll); about x_W (= y_P): E8 vs E9.
    const PairChanges r = press.At(object, Eigen::Vector3d::UnitY(), a);
    roll.push_back(servo.PairDifference(r.dE[0], r.rest[0], r.dE[3], r.rest[3], cfg.roll_balance));
    const PairChanges p = press.At(object, Eigen::Vector3d::UnitX(), a);
    pitch.push_back(servo.PairDifference(p.dE[1], p.rest[1], p.dE[2], p.rest[2], cfg.pitch_balance));
  }
  return {Null(angles, pitch), Null(angles, roll)};
}

std::unique_ptr<CompliantObject> MakeSlab(const std::string& name) {
  if (name == "aluminum") return std::make_unique<AluminumPlate>();
  return std::make_unique<CompliantSlab>(MaterialByName(name));
}

TEST(ServoNullTest, NormalizedBalancedPairsBalanceWithin1p5DegreesOfFlatOnAllFiveMaterials) {
  TiltedPress press;
  auto robot = std::make_shared<DhRobotModel>(DefaultWamConfig());
  OrientationServo servo(OrientationServoConfig{}, robot);
  OrientationServoConfig raw_config;
  raw_config.normalize_by_rest = false;
  raw_config.roll_balance = 1.0;
  OrientationServo raw(raw_config, robot);
  double worst_raw_roll = 0.0;
  for (const char* name : {"aluminum", "neoprene_50a", "polyurethane_30a", "polyurethane_50oo", "polyurethane_30oo"}) {
    const auto slab = MakeSlab(name);
    const Nulls n = FindNulls(press, *slab, servo);
    const Nulls r = FindNulls(press, *slab, raw);
    std::printf("%-18s null pitch %+5.2f roll %+5.2f deg (raw changes: pitch %+5.2f roll %+5.2f)\n", name, n.pitch,
                n.roll, r.pitch, r.roll);
    EXPECT_LT(std::abs(n.pitch), 1.5) << name;
    EXPECT_LT(std::abs(n.roll), 1.5) << name;
    if (std::isfinite(r.roll)) worst_raw_roll = std::max(worst_raw_roll, std::abs(r.roll));
  }
  // What the normalization is for: raw changes leave a roll null more than 2 deg from flat on some material.
  EXPECT_GT(worst_raw_roll, 2.0);
}

}  // namespace
}  // namespace palpate
