#include "systems/sensors/biotac_geometry.h"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {
namespace {

// Source: shared/data/biotac/electrodes.csv rows 1-19 (the first 19 rows; VARIANT/SUPERSEDED rows not used),
// identical in github:balakumar-s/biotac_force_net biotac_pos.py@aace778d and clear-nus/biotac_driver
// biotac_logger_v2.py@06b57264, commonly attributed to the SynTouch BioTac Product Manual. Given there in mm;
// converted to m by kMm below. Columns: x, y, z (mm), nx, ny, nz.
constexpr double kTable[BioTacGeometry::kNumElectrodes][6] = {
    {0.993, -4.855, -1.116, 0.196, -0.956, -0.22},  // E1
    {-2.7, -3.513, -3.67, 0, -0.692, -0.722},       // E2
    {-6.2, -3.513, -3.67, 0, -0.692, -0.722},       // E3
    {-8.0, -4.956, -1.116, 0, -0.976, -0.22},       // E4
    {-10.5, -3.513, -3.67, 0, -0.692, -0.722},      // E5
    {-13.4, -4.956, -1.116, 0, -0.976, -0.22},      // E6
    {4.763, 0.0, -2.33, 0.5, 0, -0.866},            // E7
    {3.031, -1.95, -3.33, 0.5, 0, -0.866},          // E8
    {3.031, 1.95, -3.33, 0.5, 0, -0.866},           // E9
    {1.299, 0.0, -4.33, 0.5, 0, -0.866},            // E10
    {0.993, 4.855, -1.116, 0.196, 0.956, -0.22},    // E11
    {-2.7, 3.513, -3.67, 0, 0.692, -0.722},         // E12
    {-6.2, 3.513, -3.67, 0, 0.692, -0.722},         // E13
    {-8.0, 4.956, -1.116, 0, 0.976, -0.22},         // E14
    {-10.5, 3.513, -3.67, 0, 0.692, -0.722},        // E15
    {-13.4, 4.956, -1.116, 0, 0.976, -0.22},        // E16
    {-2.8, 0.0, -5.08, 0, 0, -1},                   // E17
    {-9.8, 0.0, -5.08, 0, 0, -1},                   // E18
    {-13.6, 0.0, -5.08, 0, 0, -1},                  // E19
};
constexpr double kMm = 1e-3;

struct Tables {
  BioTacGeometry::ElectrodeMatrix positions;
  BioTacGeometry::ElectrodeMatrix normals;
  Eigen::Isometry3d X_BP = Eigen::Isometry3d::Identity();

  Tables() {
    for (int i = 0; i < BioTacGeometry::kNumElectrodes; ++i) {
      positions.col(i) = Eigen::Vector3d(kTable[i][0], kTable[i][1], kTable[i][2]) * kMm;
      // The table's normals are rounded to 3 digits; renormalize so N's columns are exactly unit.
      normals.col(i) = Eigen::Vector3d(kTable[i][3], kTable[i][4], kTable[i][5]).normalized();
    }
    // Facet frame: origin at the E7..E10 centroid, z along their common normal, y from E10 to E7.
    const Eigen::Vector3d origin = positions.block<3, 4>(0, 6).rowwise().mean();
    const Eigen::Vector3d z = normals.col(6);
    Eigen::Vector3d y = positions.col(6) - positions.col(9);
    y = (y - y.dot(z) * z).normalized();
    const Eigen::Vector3d x = y.cross(z);
    Eigen::Matrix3d R;
    R.col(0) = x;
    R.col(1) = y;
    R.col(2) = z;
    X_BP.linear() = R;
    X_BP.translation() = origin;
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

Eigen::Vector3d BioTacGeometry::electrode_position(int index) { return tables().positions.col(index); }
Eigen::Vector3d BioTacGeometry::electrode_normal(int index) { return tables().normals.col(index); }
const BioTacGeometry::ElectrodeMatrix& BioTacGeometry::positions() { return tables().positions; }
const BioTacGeometry::ElectrodeMatrix& BioTacGeometry::N() { return tables().normals; }
const Eigen::Isometry3d& BioTacGeometry::X_BP() { return tables().X_BP; }

std::string BioTacGeometry::ElectrodeName(int index) {
  if (index < 0 || index >= kNumElectrodes) {
    throw std::out_of_range(
        fmt::format("BioTacGeometry::ElectrodeName: index {} is not an electrode index (0..18 for E1..E19)", index));
  }
  return fmt::format("E{}", index + 1);
}

int BioTacGeometry::ElectrodeIndex(const std::string& name) {
  const auto bad = [&]() {
    return std::invalid_argument(
        fmt::format("BioTacGeometry::ElectrodeIndex: '{}' is not an electrode name; use E1..E19", name));
  };
  if (name.size() < 2 || name.size() > 3 || std::toupper(static_cast<unsigned char>(name[0])) != 'E') throw bad();
  int k = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) throw bad();
    k = 10 * k + (name[i] - '0');
  }
  if (k < 1 || k > kNumElectrodes) throw bad();
  return k - 1;
}

}  // namespace palpate
