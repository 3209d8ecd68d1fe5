#include "hardware/deploy_trace.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "systems/controllers/exploration_supervisor.h"
#include "systems/robot/dh_robot_model.h"
#include "systems/robot/wam_parameters.h"

namespace palpate {

const std::vector<double>* DeployTrace::get(const std::string& name) const {
  auto it = columns.find(name);
  return it == columns.end() ? nullptr : &it->second;
}

DeployTrace ReadDeployTrace(const std::string& path) {
  DeployTrace t;
  std::ifstream in(path);
  std::string header, line;
  if (!std::getline(in, header)) return t;
  std::vector<std::vector<double>*> cols;
  std::stringstream hs(header);
  for (std::string name; std::getline(hs, name, ',');) cols.push_back(&t.columns[name]);
  while (std::getline(in, line)) {
    std::size_t c = 0, pos = 0;
    for (; c < cols.size() && pos <= line.size(); ++c) {
      const std::size_t comma = std::min(line.find(',', pos), line.size());
      const std::string field = line.substr(pos, comma - pos);
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      cols[c]->push_back(end != field.c_str() ? v : std::nan(""));
      pos = comma + 1;
    }
    for (; c < cols.size(); ++c) cols[c]->push_back(std::nan(""));
    ++t.rows;
  }
  return t;
}

DeployPress AnalyzeDeployTrace(const DeployTrace& trace, double target_force_N) {
  DeployPress p;
  const auto* t = trace.get("t_s");
  const auto* f = trace.get("force_N");
  const auto* stopping = trace.get("stopping");
  if (t == nullptr || f == nullptr || trace.rows == 0) return p;
  const auto* phase = trace.get("phase");
  const auto* reason = trace.get("stop_reason");
  const std::size_t n = trace.rows;
  // Rows where the diagram ran (the safe stop's rows repeat the last phase).
  auto ran = [&](std::size_t i) { return stopping == nullptr || (*stopping)[i] == 0.0; };
  std::size_t last = n - 1;
  while (last > 0 && !ran(last)) --last;
  if (phase != nullptr && std::isfinite((*phase)[last])) {
    p.final_phase = PhaseName((*phase)[last]);
    if (reason != nullptr) p.supervisor_stop_reason = StopReasonName((*reason)[last]);
    for (std::size_t i = 0; i < n; ++i)
      if ((*phase)[i] >= 1.5 && (*phase)[i] <= 3.5) {
        p.contact_time_s = (*t)[i];
        break;
      }
  }
  std::size_t begin = 0, end = 0;  // [begin, end]
  bool found = false;
  if (phase != nullptr) {
    auto in_hold = [&](std::size_t i) { return ran(i) && std::abs((*phase)[i] - 3.0) < 0.5; };
    for (std::size_t i = n; i-- > 0;)
      if (in_hold(i)) {
        end = i;
        found = true;
        break;
      }
    if (found) {
      begin = end;
      while (begin > 0 && in_hold(begin - 1) && (*t)[end] - (*t)[begin - 1] <= 1.0 + 1e-9) --begin;
      p.hold_from = "hold_phase";
    }
  }
  if (!found) {
    double best = 0.0, sum = 0.0;
    std::size_t b = 0;
    for (std::size_t e = 0; e < n; ++e) {
      sum += (*f)[e];
      while ((*t)[e] - (*t)[b] > 1.0) sum -= (*f)[b++];
      const double mean = sum / static_cast<double>(e - b + 1);
      if ((*t)[e] - (*t)[b] >= 0.99 && mean > best) {
        best = mean;
        begin = b;
        end = e;
        found = true;
      }
    }
    if (found) p.hold_from = "plateau";
  }
  if (!found) return p;
  p.window_start_s = (*t)[begin];
  p.window_s = (*t)[end] - (*t)[begin];
  const double count = static_cast<double>(end - begin + 1);
  for (std::size_t i = begin; i <= end; ++i) p.normal_force_est_N += (*f)[i] / count;
  p.reached_target = std::abs(p.normal_force_est_N - target_force_N) <= 0.5;

  const auto* f_true = trace.get("true_normal_force_N");
  const auto* nx = trace.get("true_normal_W_x");
  const auto* ny = trace.get("true_normal_W_y");
  const auto* nz = trace.get("true_normal_W_z");
  std::vector<const std::vector<double>*> q(7);
  bool have_q = true;
  for (int i = 0; i < 7; ++i) {
    q[static_cast<std::size_t>(i)] = trace.get(fmt::format("q{}", i + 1));
    have_q = have_q && q[static_cast<std::size_t>(i)] != nullptr;
  }
  const auto* zx = trace.get("true_facet_z_W_x");
  const auto* zy = trace.get("true_facet_z_W_y");
  const auto* zz = trace.get("true_facet_z_W_z");
  if (f_true == nullptr || nx == nullptr || ny == nullptr || nz == nullptr || zx == nullptr || zy == nullptr ||
      zz == nullptr || !have_q)
    return p;
  p.has_truth = true;
  DhRobotModel model(DefaultWamConfig());  // the controller's model (BuildControllerForDeployment)
  const int facet = model.FrameIndex("facet");
  Eigen::VectorXd qi(7);
  // The tilt error is that of the facet against the object's normal where they touch: rows out of contact (a press
  // that stopped before or during its hold) have no object normal (the contact reports +z_W) and are left out; a
  // window with no contact at all has no tilt error (NaN, null in summary.json).
  constexpr double kInContactN = 0.05;
  int touching = 0;
  double tilt = 0.0, tilt_encoders = 0.0;
  for (std::size_t i = begin; i <= end; ++i) {
    p.normal_force_true_N += (*f_true)[i] / count;
    if (!((*f_true)[i] > kInContactN)) continue;
    for (int k = 0; k < 7; ++k) qi[k] = (*q[static_cast<std::size_t>(k)])[i];
    model.SetState(qi, Eigen::VectorXd::Zero(7));
    const Eigen::Vector3d z_P_encoders = model.CalcFramePose(facet).linear().col(2);
    const Eigen::Vector3d z_P_true = Eigen::Vector3d((*zx)[i], (*zy)[i], (*zz)[i]).normalized();
    const Eigen::Vector3d n_W = Eigen::Vector3d((*nx)[i], (*ny)[i], (*nz)[i]).normalized();
    tilt += std::acos(std::clamp(-z_P_true.dot(n_W), -1.0, 1.0)) * 180.0 / M_PI;
    tilt_encoders += std::acos(std::clamp(-z_P_encoders.dot(n_W), -1.0, 1.0)) * 180.0 / M_PI;
    ++touching;
  }
  p.facet_tilt_error_deg = touching > 0 ? tilt / touching : std::numeric_limits<double>::quiet_NaN();
  p.facet_tilt_error_encoders_deg = touching > 0 ? tilt_encoders / touching : std::numeric_limits<double>::quiet_NaN();
  return p;
}

}  // namespace palpate
