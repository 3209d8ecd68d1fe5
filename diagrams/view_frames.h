#pragma once
// The frames `palpate view` draws a simulated press from (view.json beside trace.csv), and the arm's body poses it
// draws every frame with.
//
// trace.csv holds what the robot and the sensor saw; the 3D page also needs what only the simulation knows: the
// BioTac's true pose (the links' side, which the wrist cables' stretch moves by millimetres away from what the
// encoders say), the object, and the skin's load. MakeViewFrames takes the press's trace rows (at most max_rate_hz
// of them per simulated second) and, for each, solves the plant's own skin contact (the sensor's mesh, the
// scenario's object) again at the recorded true pose with the fingertip at rest and the skin unsheared: the
// patches' contact pressures and the object's indentation under each. What it leaves out is the object's damping
// (zero at rest) and friction's tangential share; the model's normal force is written next to the trace's true
// normal force so the page shows how closely the recomputation agrees. The arm's link angles are not in the trace:
// they are the encoders' angles moved by the least change (damped least squares) that puts the DH model's BioTac
// frame at its true pose, i.e. the encoders corrected by the cable stretch.
//
// view.json: {"format": "palpate view frames 1", "mesh": {...}, "object": {...}, "frames": [{"t", "q", "X_WB",
// "patches": [[index, pressure kPa, object indentation um], ...], "F_model_N"}]} (docs/viewer.md).

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "diagrams/exploration_diagram.h"
#include "systems/robot/dh_robot_model.h"

namespace palpate {

inline constexpr const char* kViewFramesFormat = "palpate view frames 1";

/// The viewer's frames of a simulated press (see the file comment). Allocates; run after the press.
nlohmann::json MakeViewFrames(const ExplorationDiagram& e, const std::vector<TraceRow>& rows,
                              double max_rate_hz = 60.0);
/// Writes MakeViewFrames(...) to path. Throws std::runtime_error naming the path if it cannot be written.
void WriteViewFrames(const ExplorationDiagram& e, const std::vector<TraceRow>& rows, const std::string& path);

/// The bodies the viewer draws, each with its pose in W at link angles q: the base, links 1..7 (their DH frames),
/// the palm "hand", the finger's "finger_inner" and "finger_distal" links and the "biotac" frame B.
struct ArmBodies {
  explicit ArmBodies(const WamConfig& config);
  std::vector<std::string> names;
  /// Poses of every body at q (names' order).
  std::vector<Eigen::Isometry3d> Poses(const Eigen::Matrix<double, 7, 1>& q);

 private:
  DhRobotModel model_;
  std::vector<Eigen::Isometry3d> X_7body_;  // the hand bodies in link 7's frame
  int biotac_frame_ = -1;
};

/// Every row's time index kept so that at most max_rate_hz rows fall in a second (the first row, then each row at
/// least 1 / max_rate_hz after the last kept one).
std::vector<int> SubsampleRows(const std::vector<double>& t, double max_rate_hz);

}  // namespace palpate
