#include "systems/sensors/recording_features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "systems/sensors/biotac_geometry.h"

namespace palpate {

RecordingRest RecordingRest::Find(const BioTacRecording& rec, const ContactDetectionConfig& config) {
  if (rec.rows.empty()) { throw std::invalid_argument(fmt::format("recording '{}' has no rows to tare", rec.source)); }
  RecordingRest r;
  const double t0 = rec.rows.front().t;
  int baseline_end = 0;
  while (baseline_end < rec.size() && rec.rows[baseline_end].t < t0 + config.baseline_s) ++baseline_end;
  baseline_end = std::max(baseline_end, 1);

  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < baseline_end; ++k) {
    sum += rec.rows[k].pdc;
    sum2 += rec.rows[k].pdc * rec.rows[k].pdc;
  }
  r.pdc_rest = sum / baseline_end;
  r.pdc_sigma = std::sqrt(std::max(0.0, sum2 / baseline_end - r.pdc_rest * r.pdc_rest));
  const double threshold = r.pdc_rest + std::max(config.pdc_sigmas * r.pdc_sigma, config.pdc_min_counts);

  int run = 0;
  for (int k = 0; k < rec.size(); ++k) {
    run = rec.rows[k].pdc > threshold ? run + 1 : 0;
    if (run >= std::max(1, config.consecutive_frames)) {
      r.onset_index = k - run + 1;
      r.contact_detected = true;
      r.contact_onset_s = rec.rows[r.onset_index].t;
      break;
    }
  }

  if (!r.contact_detected) {
    r.tare_end = rec.size();
  } else {
    int end = r.onset_index;
    while (end > 0 && rec.rows[end - 1].t > r.contact_onset_s - config.guard_s) --end;
    r.tare_end = end >= baseline_end ? end : std::min(baseline_end, std::max(r.onset_index, 1));
  }
  r.E_rest.fill(0.0);
  for (int k = 0; k < r.tare_end; ++k) {
    for (int i = 0; i < 19; ++i) r.E_rest[i] += rec.rows[k].E[i];
  }
  for (double& e : r.E_rest) e /= r.tare_end;
  return r;
}

RecordingFeatures RecordingFeatures::Extract(const BioTacRecording& rec, const ContactDetectionConfig& config) {
  RecordingFeatures f;
  f.rest = RecordingRest::Find(rec, config);
  f.pdc_max = -1.0;
  for (int k = 0; k < rec.size(); ++k) {
    if (rec.rows[k].pdc > f.pdc_max) {
      f.pdc_max = rec.rows[k].pdc;
      f.pdc_max_index = k;
    }
  }
  const BioTacRecordingRow& at = rec.rows[f.pdc_max_index];
  f.t_pdc_max = at.t;
  f.pdc_rise = f.pdc_max - f.rest.pdc_rest;
  for (int i = 0; i < 19; ++i) f.drop_at_pdc_max[i] = f.rest.E_rest[i] - at.E[i];
  f.mean_drop_E7_E10 = 0.0;
  for (int k = 0; k < 4; ++k) {
    f.drop_E7_E10[k] = f.drop_at_pdc_max[BioTacGeometry::Index(7 + k)];
    f.mean_drop_E7_E10 += 0.25 * f.drop_E7_E10[k];
  }
  f.drop_E17 = f.drop_at_pdc_max[BioTacGeometry::Index(17)];
  f.e17_ratio = f.mean_drop_E7_E10 > 0 ? f.drop_E17 / f.mean_drop_E7_E10 : std::numeric_limits<double>::quiet_NaN();

  double wsum = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < 19; ++i) {
    const double w = f.drop_at_pdc_max[i];
    if (w < config.centroid_min_drop) continue;  // only compressive drops above the noise
    c += w * BioTacGeometry::electrode_position(i);
    wsum += w;
  }
  if (wsum > 0) {
    f.centroid_valid = true;
    f.centroid_B = c / wsum;
    f.centroid_P = BioTacGeometry::X_BP().inverse() * f.centroid_B;
  }
  return f;
}

void to_json(nlohmann::json& j, const RecordingFeatures& f) {
  const auto mm = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v[0] * 1e3, v[1] * 1e3, v[2] * 1e3}); };
  const auto nan_to_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json rest;
  for (int i = 0; i < 19; ++i) rest[BioTacGeometry::ElectrodeName(i)] = f.rest.E_rest[i];
  rest["PDC"] = f.rest.pdc_rest;
  nlohmann::json drops;
  for (int i = 0; i < 19; ++i) drops[BioTacGeometry::ElectrodeName(i)] = f.drop_at_pdc_max[i];
  j = nlohmann::json{
      {"resting_values", rest},
      {"pdc_sigma", f.rest.pdc_sigma},
      {"tare_frames", f.rest.tare_end},
      {"contact_detected", f.rest.contact_detected},
      {"contact_onset_s", f.rest.contact_detected ? nlohmann::json(f.rest.contact_onset_s) : nlohmann::json(nullptr)},
      {"pdc_max", f.pdc_max},
      {"pdc_rise", f.pdc_rise},
      {"t_pdc_max_s", f.t_pdc_max},
      {"drops_at_pdc_max", drops},
      {"drop_E7_E10", f.drop_E7_E10},
      {"mean_drop_E7_E10", f.mean_drop_E7_E10},
      {"drop_E17", f.drop_E17},
      {"e17_ratio", nan_to_null(f.e17_ratio)},
      {"centroid_valid", f.centroid_valid},
      {"centroid_B_mm", f.centroid_valid ? mm(f.centroid_B) : nlohmann::json(nullptr)},
      {"centroid_P_mm", f.centroid_valid ? mm(f.centroid_P) : nlohmann::json(nullptr)},
  };
}

}  // namespace palpate
