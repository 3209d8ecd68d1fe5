#include "systems/sensors/calibration.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "systems/sensors/biotac_geometry.h"

namespace palpate {
namespace {

void RequireForces(const BioTacRecording& rec, const char* what) {
  if (!rec.has_force_ref) {
    throw std::invalid_argument(fmt::format(
        "{}: recording '{}' has no reference forces; it needs the columns Fx_ref, Fy_ref, Fz_ref (N, sensor frame)",
        what, rec.source));
  }
}

// r = N (E_rest - E) for one row.
Eigen::Vector3d Raw(const BioTacRecordingRow& row, const RecordingRest& rest) {
  ForceEstimator::ElectrodeArray drops;
  for (int i = 0; i < 19; ++i) drops[i] = rest.E_rest[i] - row.E[i];
  return ForceEstimator::WeightedNormalSum(drops);
}

}  // namespace

ForceCalibration ForceCalibrationFit::Fit(const BioTacRecording& rec, const ContactDetectionConfig& tare,
                                          ForceCalibration::Frame frame) {
  RequireForces(rec, "ForceCalibrationFit::Fit");
  const RecordingRest rest = RecordingRest::Find(rec, tare);
  const bool facet = frame == ForceCalibration::Frame::kFacet;
  const Eigen::Matrix3d R_PB = BioTacGeometry::R_BP().transpose();
  Eigen::Vector3d rf = Eigen::Vector3d::Zero(), rr = Eigen::Vector3d::Zero(), ff = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = rest.tare_end; k < rec.size(); ++k) {
    const auto& row = rec.rows[k];
    if (!row.F_ref.allFinite()) continue;
    const Eigen::Vector3d r = facet ? Eigen::Vector3d(R_PB * Raw(row, rest)) : Raw(row, rest);
    const Eigen::Vector3d F = facet ? Eigen::Vector3d(R_PB * row.F_ref) : row.F_ref;
    rf += r.cwiseProduct(F);
    rr += r.cwiseProduct(r);
    ff += F.cwiseProduct(F);
    ++n;
  }
  if (n < 3) {
    throw std::invalid_argument(fmt::format(
        "ForceCalibrationFit::Fit: recording '{}' has {} usable frames after the tare (rows {}..{}); need at least 3",
        rec.source, n, rest.tare_end, rec.size()));
  }
  ForceCalibration cal;
  cal.frame = frame;
  const char* axis = "xyz";
  for (int a = 0; a < 3; ++a) {
    if (!(rr[a] > 0)) {
      throw std::invalid_argument(fmt::format(
          "ForceCalibrationFit::Fit: recording '{}' has no electrode signal along {}_{} (N (E_rest - E) is zero); "
          "the press must load that axis",
          rec.source, axis[a], facet ? "P" : "B"));
    }
    // A reference force that is zero along an axis (a recording whose Fx_ref.. columns are all 0, say) would give
    // S = 0 there: an estimator that reads every press as no force.
    if (!(ff[a] > 0)) {
      throw std::invalid_argument(fmt::format(
          "ForceCalibrationFit::Fit: recording '{}': the reference force along {}_{} is 0 in all {} frames after the "
          "tare (Fx_ref, Fy_ref, Fz_ref): the press must load that axis and its force be recorded",
          rec.source, axis[a], facet ? "P" : "B", n));
    }
    cal.S[a] = rf[a] / rr[a];
    if (!std::isfinite(cal.S[a]) || cal.S[a] == 0) {
      throw std::invalid_argument(fmt::format(
          "ForceCalibrationFit::Fit: recording '{}': the fitted S along {}_{} is {} (the electrode signal does not "
          "follow the reference force)",
          rec.source, axis[a], facet ? "P" : "B", cal.S[a]));
    }
  }
  cal.fitted_from = rec.source;
  const CalibrationErrors e = Evaluate(rec, cal, tare);
  cal.rms_error_N = e.rms_N;
  cal.rms_error_percent = e.percent;
  return cal;
}

CalibrationErrors ForceCalibrationFit::Evaluate(const BioTacRecording& rec, const ForceCalibration& calibration,
                                                const ContactDetectionConfig& tare) {
  RequireForces(rec, "ForceCalibrationFit::Evaluate");
  if (!calibration.valid()) { throw std::invalid_argument("ForceCalibrationFit::Evaluate: calibration S is not set"); }
  const RecordingRest rest = RecordingRest::Find(rec, tare);
  CalibrationErrors e;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  for (int k = rest.tare_end; k < rec.size(); ++k) {
    const auto& row = rec.rows[k];
    if (!row.F_ref.allFinite()) continue;
    const Eigen::Vector3d F_B = ForceEstimator::WithPdcFusion_B(
        calibration, ForceEstimator::ForceFromWeightedSum_B(Raw(row, rest), calibration.S, calibration.frame),
        row.pdc - rest.pdc_rest);
    const Eigen::Vector3d err = F_B - row.F_ref;
    sq += err.cwiseProduct(err);
    lo = lo.cwiseMin(row.F_ref);
    hi = hi.cwiseMax(row.F_ref);
    ++e.frames;
  }
  if (e.frames == 0) {
    throw std::invalid_argument(
        fmt::format("ForceCalibrationFit::Evaluate: recording '{}' has no frames after the tare", rec.source));
  }
  e.rms_N = (sq / e.frames).cwiseSqrt();
  e.range_N = hi - lo;
  if (!(e.range_N.maxCoeff() > 0)) {
    throw std::invalid_argument(fmt::format(
        "ForceCalibrationFit::Evaluate: recording '{}': the reference force is {} N in all {} frames after the tare "
        "(Fx_ref, Fy_ref, Fz_ref never change): nothing to evaluate against",
        rec.source, fmt::join(lo.data(), lo.data() + 3, ", "), e.frames));
  }
  for (int a = 0; a < 3; ++a) {
    e.percent[a] = e.range_N[a] > 0 ? 100.0 * e.rms_N[a] / e.range_N[a] : std::numeric_limits<double>::quiet_NaN();
  }
  return e;
}

ForceCalibration ForceCalibrationFit::FitPdcFusion(ForceCalibration calibration, const BioTacRecording& rigid,
                                                   const BioTacRecording& pad, const ContactDetectionConfig& tare) {
  RequireForces(rigid, "ForceCalibrationFit::FitPdcFusion (rigid plate)");
  RequireForces(pad, "ForceCalibrationFit::FitPdcFusion (soft pad)");
  if (!calibration.valid()) throw std::invalid_argument("ForceCalibrationFit::FitPdcFusion: calibration S is not set");
  const RecordingRest rigid_rest = RecordingRest::Find(rigid, tare);
  double knee = 0.0;
  for (int k = rigid_rest.tare_end; k < rigid.size(); ++k)
    knee = std::max(knee, rigid.rows[k].pdc - rigid_rest.pdc_rest);
  const RecordingRest pad_rest = RecordingRest::Find(pad, tare);
  double sxx = 0.0, sxr = 0.0;
  int n = 0;
  for (int k = pad_rest.tare_end; k < pad.size(); ++k) {
    const auto& row = pad.rows[k];
    if (!row.F_ref.allFinite()) continue;
    const double x = row.pdc - pad_rest.pdc_rest - knee;
    if (x <= 0.0) continue;
    const Eigen::Vector3d F_B =
        ForceEstimator::ForceFromWeightedSum_B(Raw(row, pad_rest), calibration.S, calibration.frame);
    const double missed = ForceEstimator::ToFacetFrame(row.F_ref).z() - ForceEstimator::ToFacetFrame(F_B).z();
    sxx += x * x;
    sxr += x * missed;
    ++n;
  }
  if (n < 10 || !(sxx > 0)) {
    throw std::invalid_argument(fmt::format(
        "ForceCalibrationFit::FitPdcFusion: in '{}' the PDC rises beyond the rigid plate's largest rise ({:.0f} "
        "counts, '{}') in only {} frames; press the pad harder or use a softer pad",
        pad.source, knee, rigid.source, n));
  }
  calibration.pdc_knee = knee;
  calibration.pdc_scale = std::max(0.0, sxr / sxx);
  return calibration;
}

}  // namespace palpate
