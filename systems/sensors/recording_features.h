#pragma once
// Features of one press in a BioTac recording: tare, contact onset, PDC rise, electrode drops and the E17 ratio.

#include <array>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "systems/sensors/biotac_recording.h"

namespace palpate {

/// How a recording is tared and where its contact starts.
struct ContactDetectionConfig {
  double baseline_s = 0.5;         ///< PDC resting mean and sigma from the frames of the first baseline_s seconds
  double pdc_sigmas = 10.0;        ///< contact when PDC > mean + max(pdc_sigmas x sigma, pdc_min_counts) ...
  double pdc_min_counts = 5.0;     ///< (PDC often sits on one count at rest, sigma 0: the floor keeps noise out)
  int consecutive_frames = 3;      ///< ... for this many frames in a row; the onset is the first of them
  double guard_s = 0.1;            ///< frames closer than this before the onset are left out of the tare
  double centroid_min_drop = 5.0;  ///< counts; smaller drops are noise and do not weigh in the centroid
};

/// The resting state of a recording: E_rest is the mean of the frames before contact (all frames from the start
/// to onset - guard_s; the baseline window if the contact starts inside it; every frame if there is no contact).
struct RecordingRest {
  std::array<double, 19> E_rest{};
  double pdc_rest = 0.0, pdc_sigma = 0.0;
  int tare_end = 0;  ///< rows [0, tare_end) were averaged
  bool contact_detected = false;
  int onset_index = -1;
  double contact_onset_s = 0.0;

  /// Throws std::invalid_argument naming the recording if it has no rows.
  static RecordingRest Find(const BioTacRecording& rec, const ContactDetectionConfig& config = {});
};

/// What `palpate features` prints for a recording (the seed paper's compliance cues, Figures 10-11): the tare and
/// onset, the PDC rise and the time of its maximum over the whole recording, the electrode drops E_rest - E at that
/// maximum (positive = compressed), the ratio of the E17 drop to the mean E7-E10 drop (the envelopment of soft
/// objects), and the contact centroid: electrode positions weighted by their compressive drops (drops above
/// centroid_min_drop only; public code weights by squared changes, the linear weight is less dominated by the one
/// most compressed electrode).
struct RecordingFeatures {
  RecordingRest rest;
  double pdc_max = 0.0, pdc_rise = 0.0, t_pdc_max = 0.0;
  int pdc_max_index = 0;
  std::array<double, 19> drop_at_pdc_max{};
  std::array<double, 4> drop_E7_E10{};
  double drop_E17 = 0.0, mean_drop_E7_E10 = 0.0;
  double e17_ratio = 0.0;       ///< drop_E17 / mean_drop_E7_E10 (NaN if the facet did not drop)
  bool centroid_valid = false;  ///< false if no electrode dropped by centroid_min_drop
  Eigen::Vector3d centroid_B = Eigen::Vector3d::Zero();  ///< m, sensor frame B
  Eigen::Vector3d centroid_P = Eigen::Vector3d::Zero();  ///< m, facet frame P

  static RecordingFeatures Extract(const BioTacRecording& rec, const ContactDetectionConfig& config = {});
};

/// JSON of the features (ADL hook for nlohmann::json j = features). Lengths in mm in the JSON, as
/// electrodes.csv, with the unit in the key.
void to_json(nlohmann::json& j, const RecordingFeatures& f);

}  // namespace palpate
