// `palpate calibrate` and `palpate features`: the force estimator's calibration and the compliance features, on
// real or simulated BioTac recordings (a simulated press's trace.csv is a recording too).
#include <cmath>
#include <cstdio>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "examples/palpate/commands.h"
#include "systems/common/text_parse.h"
#include "systems/perception/press_features.h"
#include "systems/perception/recording_press_samples.h"
#include "systems/sensors/biotac_recording.h"
#include "systems/sensors/calibration.h"
#include "systems/sensors/recording_features.h"

namespace palpate {
namespace {

struct CalibrateOptions {
  std::string recording, evaluate, pad, out;
};
struct FeaturesOptions {
  std::string recording;
  std::string target_force;  ///< text, parsed strictly when given
  CLI::Option* target_force_given = nullptr;
};

void PrintErrors(const char* label, const CalibrationErrors& e) {
  fmt::print("  {:<10} rms error  x {:.3f} N ({:.1f}%)  y {:.3f} N ({:.1f}%)  z {:.3f} N ({:.1f}%)  over {} frames\n",
             label, e.rms_N.x(), e.percent.x(), e.rms_N.y(), e.percent.y(), e.rms_N.z(), e.percent.z(), e.frames);
}

int Calibrate(const CalibrateOptions& o) {
  const BioTacRecording a = BioTacRecording::Read(o.recording);
  ForceCalibration cal = ForceCalibrationFit::Fit(a);
  const CalibrationErrors on_a = ForceCalibrationFit::Evaluate(a, cal);
  fmt::print("palpate calibrate: S = ({:.5g}, {:.5g}, {:.5g}) fitted on {}\n", cal.S.x(), cal.S.y(), cal.S.z(),
             o.recording);
  PrintErrors("fit", on_a);
  cal.rms_error_N = on_a.rms_N;
  cal.rms_error_percent = on_a.percent;
  cal.fitted_from = o.recording;
  if (!o.pad.empty()) {
    cal = ForceCalibrationFit::FitPdcFusion(cal, a, BioTacRecording::Read(o.pad));
    fmt::print("  PDC fusion: knee {:.0f} counts above rest, scale {:.4g} N per count (fitted on {})\n", cal.pdc_knee,
               cal.pdc_scale, o.pad);
    cal.notes = "PDC fusion fitted on " + o.pad;
  }
  if (!o.evaluate.empty()) {
    const BioTacRecording b = BioTacRecording::Read(o.evaluate);
    const CalibrationErrors on_b = ForceCalibrationFit::Evaluate(b, cal);
    PrintErrors("evaluate", on_b);
    cal.rms_error_N = on_b.rms_N;
    cal.rms_error_percent = on_b.percent;
    cal.notes += (cal.notes.empty() ? "" : "; ") + std::string("rms errors are those on ") + o.evaluate;
  }
  cal.Save(o.out);
  fmt::print("wrote {}\n", o.out);
  return 0;
}

int Features(const FeaturesOptions& o) {
  const BioTacRecording rec = BioTacRecording::Read(o.recording);
  nlohmann::json j = RecordingFeatures::Extract(rec);
  j["recording"] = o.recording;
  // The press features and the compliance index (systems/perception). A palpate trace (a press's or a deploy's
  // trace.csv) carries the estimated force, the encoders' indentation and the phase, so it gets the same features
  // and index as summary.json and a sweep's row give that press; a recording without them gets the features of PDC
  // and electrodes only, and the recording compliance index, another quantity, instead of the index.
  double target = 0;
  std::string target_from = "--target-force";
  if (o.target_force_given->count() > 0) {
    try {
      target = ParseDouble(o.target_force, "--target-force", ValueRange::Positive());
    } catch (const ParseError& e) { throw CommandLineError(e.what()); }
  } else {
    target = TargetForceFromTrace(rec);
    target_from = "the largest F_des_Pz of the trace";
    if (!std::isfinite(target)) {
      target = 0;
      target_from = "none: the recording has no F_des_Pz column (give --target-force for the force features)";
    }
  }
  const PressFeatures pf = ComputePressFeatures(PressSamplesFromRecording(rec, true), target);
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json pj;
  const std::vector<double> values = pf.Values();
  for (std::size_t i = 0; i < values.size(); ++i) pj[PressFeatures::Names()[i]] = number(values[i]);
  j["press_features"] = pj;
  j["target_force_N"] = target > 0 ? nlohmann::json(target) : nlohmann::json();
  j["target_force_from"] = target_from;
  j["compliance_index"] = number(pf.compliance_index);
  j["recording_compliance_index"] = number(pf.recording_compliance_index);
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void RegisterRecordingCommands(CLI::App& app, CommandRegistry* registry) {
  static CalibrateOptions calibrate;
  auto* cal = app.add_subcommand("calibrate",
                                 "fit the force estimator's Sx, Sy, Sz on a recording with Fx_ref.. "
                                 "columns; report RMS errors; write the calibration JSON");
  cal->add_option("--recording", calibrate.recording, "recording CSV (.csv or .csv.gz) with reference forces")
      ->required()
      ->check(CLI::ExistingFile);
  cal->add_option("--evaluate", calibrate.evaluate, "a second recording to evaluate the fit on")
      ->check(CLI::ExistingFile);
  cal->add_option("--pad-recording", calibrate.pad,
                  "a recording of presses into a soft pad on the plate: adds the PDC fusion (the knee from "
                  "--recording, which must be on the rigid plate)")
      ->check(CLI::ExistingFile);
  cal->add_option("--out", calibrate.out, "calibration JSON to write")->required();
  registry->Add(cal, [] { return Calibrate(calibrate); });

  static FeaturesOptions features;
  auto* feat = app.add_subcommand("features",
                                  "print the tare, contact onset, PDC, E7-E10 and E17 features of a "
                                  "recording, its press features and compliance index, as JSON");
  feat->add_option("--recording", features.recording, "recording CSV (.csv or .csv.gz)")
      ->required()
      ->check(CLI::ExistingFile);
  features.target_force_given = feat->add_option(
      "--target-force", features.target_force,
      "the force the press held (N, > 0), for the bands of the force features; default: the largest F_des_Pz of a "
      "palpate trace, none for a recording without that column");
  registry->Add(feat, [] { return Features(features); });
}

}  // namespace palpate
