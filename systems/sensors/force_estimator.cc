#include "systems/sensors/force_estimator.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "systems/sensors/biotac_geometry.h"

namespace palpate {
namespace {

constexpr const char* kFormat = "palpate.force_calibration";
constexpr int kVersion = 1;

Eigen::Vector3d ReadVector3(const nlohmann::json& j, const char* field, const std::string& path, bool required) {
  if (!j.contains(field)) {
    if (required) {
      throw std::runtime_error(fmt::format(
          "calibration file '{}': missing field '{}' (an array of 3 numbers, e.g. \"{}\": [0.003, 0.003, 0.003])", path,
          field, field));
    }
    return Eigen::Vector3d::Constant(ForceCalibration::kNaN);
  }
  const auto& a = j.at(field);
  if (!a.is_array() || a.size() != 3) {
    throw std::runtime_error(
        fmt::format("calibration file '{}': field '{}' must be an array of 3 numbers, got {}", path, field, a.dump()));
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!a[i].is_number()) {
      throw std::runtime_error(
          fmt::format("calibration file '{}': field '{}'[{}] must be a number, got {}", path, field, i, a[i].dump()));
    }
    v[i] = a[i].get<double>();
  }
  return v;
}

std::string ReadString(const nlohmann::json& j, const char* field, const std::string& path) {
  if (!j.contains(field)) return {};
  if (!j.at(field).is_string()) {
    throw std::runtime_error(
        fmt::format("calibration file '{}': field '{}' must be a string, got {}", path, field, j.at(field).dump()));
  }
  return j.at(field).get<std::string>();
}

nlohmann::json VectorJson(const Eigen::Vector3d& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

}  // namespace

ForceCalibration ForceCalibration::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("calibration file '{}': cannot open it for reading", path));
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(
        fmt::format("calibration file '{}': not valid JSON (at byte {}): {}", path, e.byte, e.what()));
  }
  if (!j.is_object()) throw std::runtime_error(fmt::format("calibration file '{}': top level must be an object", path));
  if (j.contains("format") && j.at("format") != kFormat) {
    throw std::runtime_error(fmt::format("calibration file '{}': field 'format' is {}, expected \"{}\"", path,
                                         j.at("format").dump(), kFormat));
  }
  if (j.contains("version") && (!j.at("version").is_number_integer() || j.at("version").get<int>() != kVersion)) {
    throw std::runtime_error(fmt::format("calibration file '{}': field 'version' is {}, this program reads version {}",
                                         path, j.at("version").dump(), kVersion));
  }
  ForceCalibration c;
  c.S = ReadVector3(j, "S", path, true);
  if (!c.S.allFinite()) {
    throw std::runtime_error(fmt::format("calibration file '{}': field 'S' must be finite", path));
  }
  if (j.contains("frame")) {
    const auto& f = j.at("frame");
    if (f == "B") {
      c.frame = ForceCalibration::Frame::kSensor;
    } else if (f == "P") {
      c.frame = ForceCalibration::Frame::kFacet;
    } else {
      throw std::runtime_error(fmt::format(
          "calibration file '{}': field 'frame' is {}, expected \"B\" (sensor frame) or \"P\" (facet frame)", path,
          f.dump()));
    }
  }
  c.rms_error_N = ReadVector3(j, "rms_error_N", path, false);
  c.rms_error_percent = ReadVector3(j, "rms_error_percent", path, false);
  c.sensor_id = ReadString(j, "sensor_id", path);
  c.fitted_from = ReadString(j, "fitted_from", path);
  c.notes = ReadString(j, "notes", path);
  const bool has_knee = j.contains("pdc_knee_counts"), has_scale = j.contains("pdc_scale_N_per_count");
  if (has_knee != has_scale) {
    throw std::runtime_error(fmt::format(
        "calibration file '{}': fields 'pdc_knee_counts' and 'pdc_scale_N_per_count' go together (the PDC fusion); "
        "found only '{}'",
        path, has_knee ? "pdc_knee_counts" : "pdc_scale_N_per_count"));
  }
  if (has_knee) {
    for (const char* field : {"pdc_knee_counts", "pdc_scale_N_per_count"}) {
      const auto& v = j.at(field);
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0) {
        throw std::runtime_error(fmt::format("calibration file '{}': field '{}' must be a finite number >= 0, got {}",
                                             path, field, v.dump()));
      }
    }
    c.pdc_knee = j.at("pdc_knee_counts").get<double>();
    c.pdc_scale = j.at("pdc_scale_N_per_count").get<double>();
  }
  return c;
}

void ForceCalibration::Save(const std::string& path) const {
  if (!valid()) throw std::runtime_error(fmt::format("ForceCalibration::Save('{}'): S is not set (NaN)", path));
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["S"] = VectorJson(S);
  const bool facet = frame == Frame::kFacet;
  j["frame"] = facet ? "P" : "B";
  j["units"] = facet
                   ? "N per count; F_P = diag(S) R_PB N (E_rest - E), the force the fingertip applies to the "
                     "object, facet frame P (F_B = R_BP F_P)"
                   : "N per count; F = diag(S) N (E_rest - E), the force the fingertip applies to the object, frame B";
  j["sensor_id"] = sensor_id;
  j["fitted_from"] = fitted_from;
  j["notes"] = notes;
  if (rms_error_N.allFinite()) j["rms_error_N"] = VectorJson(rms_error_N);
  if (rms_error_percent.allFinite()) j["rms_error_percent"] = VectorJson(rms_error_percent);
  if (has_pdc_fusion()) {
    j["pdc_knee_counts"] = pdc_knee;
    j["pdc_scale_N_per_count"] = pdc_scale;
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("calibration file '{}': cannot open it for writing", path));
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(fmt::format("calibration file '{}': write failed", path));
}

ForceEstimator::ForceEstimator(const ForceEstimatorConfig& config) : config_(config) {
  if (!config.calibration.valid()) {
    throw std::invalid_argument(
        "ForceEstimator: config.calibration.S is not set; load a calibration (ForceCalibration::Load) or set S "
        "(newtons per count)");
  }
  if (config.tare_frames < 1) {
    throw std::invalid_argument(fmt::format("ForceEstimator: tare_frames = {} must be at least 1", config.tare_frames));
  }
  if (!(config.contact_pdc_sigmas >= 0) || !(config.contact_pdc_min_counts > 0)) {
    throw std::invalid_argument(
        fmt::format("ForceEstimator: contact_pdc_sigmas = {} must be >= 0 and contact_pdc_min_counts = {} > 0",
                    config.contact_pdc_sigmas, config.contact_pdc_min_counts));
  }
}

Eigen::Vector3d ForceEstimator::WeightedNormalSum(const ElectrodeArray& drops) {
  return BioTacGeometry::N() * Eigen::Map<const Eigen::Matrix<double, kNumElectrodes, 1>>(drops.data());
}

Eigen::Vector3d ForceEstimator::ForceFromWeightedSum_B(const Eigen::Vector3d& weighted_normal_sum_B,
                                                       const Eigen::Vector3d& S, ForceCalibration::Frame frame) {
  if (frame == ForceCalibration::Frame::kSensor) return S.cwiseProduct(weighted_normal_sum_B);
  const Eigen::Matrix3d R_BP = BioTacGeometry::R_BP();
  return R_BP * S.cwiseProduct(R_BP.transpose() * weighted_normal_sum_B);
}

Eigen::Vector3d ForceEstimator::ForceFromDrops_B(const ElectrodeArray& drops) const {
  return ForceFromWeightedSum_B(WeightedNormalSum(drops), config_.calibration.S, config_.calibration.frame);
}

Eigen::Vector3d ForceEstimator::WithPdcFusion_B(const ForceCalibration& calibration, const Eigen::Vector3d& F_B,
                                                double pdc_rise) {
  if (!calibration.has_pdc_fusion()) return F_B;
  const double excess = std::max(0.0, pdc_rise - calibration.pdc_knee);
  return F_B + BioTacGeometry::R_BP().col(2) * (calibration.pdc_scale * excess);  // along z_P
}

Eigen::Vector3d ForceEstimator::ToFacetFrame(const Eigen::Vector3d& v_B) {
  return BioTacGeometry::X_BP().linear().transpose() * v_B;
}

double ForceEstimator::contact_threshold() const {
  return pdc_rest_ + std::max(config_.contact_pdc_sigmas * pdc_sigma_, config_.contact_pdc_min_counts);
}

void ForceEstimator::Retare() {
  tare_count_ = 0;
  e_sum_.fill(0.0);
  pdc_sum_ = pdc_sum2_ = 0.0;
  estimate_ = ForceEstimate{};
}

void ForceEstimator::SetRest(const ElectrodeArray& electrode_rest, double pdc_rest, double pdc_sigma) {
  e_rest_ = electrode_rest;
  pdc_rest_ = pdc_rest;
  pdc_sigma_ = pdc_sigma;
  tare_count_ = config_.tare_frames;
  estimate_ = ForceEstimate{};
  estimate_.tared = true;
}

const ForceEstimate& ForceEstimator::Update(const BioTacFrame& frame) {
  if (tare_count_ < config_.tare_frames) {
    for (int i = 0; i < kNumElectrodes; ++i) e_sum_[i] += frame.electrodes[i];
    pdc_sum_ += frame.pdc;
    pdc_sum2_ += static_cast<double>(frame.pdc) * frame.pdc;
    ++tare_count_;
    if (tare_count_ == config_.tare_frames) {
      const double n = tare_count_;
      for (int i = 0; i < kNumElectrodes; ++i) e_rest_[i] = e_sum_[i] / n;
      pdc_rest_ = pdc_sum_ / n;
      pdc_sigma_ = std::sqrt(std::max(0.0, pdc_sum2_ / n - pdc_rest_ * pdc_rest_));
      estimate_.tared = true;
    }
    estimate_.F_B.setZero();
    estimate_.F_P.setZero();
    estimate_.in_contact = false;
    return estimate_;
  }
  estimate_ = Evaluate(frame);
  return estimate_;
}

ForceEstimate ForceEstimator::Evaluate(const BioTacFrame& frame) const {
  ForceEstimate e;
  e.tared = tare_count_ >= config_.tare_frames;
  if (!e.tared) return e;
  ElectrodeArray drops;
  for (int i = 0; i < kNumElectrodes; ++i) drops[i] = e_rest_[i] - frame.electrodes[i];
  e.F_B = WithPdcFusion_B(config_.calibration, ForceFromDrops_B(drops), frame.pdc - pdc_rest_);
  e.F_P = ToFacetFrame(e.F_B);
  e.in_contact = frame.pdc > contact_threshold();
  return e;
}

}  // namespace palpate
