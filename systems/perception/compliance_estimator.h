#pragma once
// The press features and the compliance index as a block, so that a diagram estimates compliance online.

#include <vector>

#include "systems/framework/leaf_system.h"
#include "systems/perception/press_features.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate {

struct ComplianceEstimatorConfig {
  double rate_hz = 100.0;        ///< the BioTac's frame rate
  int capacity = 4096;           ///< samples kept (41 s at 100 Hz: a whole press with its approach)
  double target_force_N = 10.0;  ///< the press's target (the feature bands are fractions of it)
  bool phase_input = false;      ///< declare a "phase" input (the supervisor's); otherwise phases are unknown (-1)
  PressFeatureOptions features;
};

/// Running press features and compliance index (compliance_index.h), computed online as the press goes.
///
///   frame (BioTacFrame) ---------+
///   force_P (3, N, facet frame) -+--> ComplianceEstimator --> compliance_index (1; NaN until measurable)
///   indentation (1, m, encoders) +      (discrete, rate_hz) --> features (PressFeatures::kNumColumns, Names() order)
///   [phase (1)] -----------------+
///
/// Every 1/rate_hz it appends the sample (t, force_P.z, indentation, PDC, E1..E19, phase) to a ring buffer of the
/// last `capacity` samples and recomputes ComputePressFeaturesRing over it; the outputs hold the result (discrete
/// state) until the next update. Before contact, and for features not yet measurable (hysteresis before the
/// unloading, for example), the values are NaN. The ring buffer lives in per-context storage (not state, so it is
/// not copied at every update), preallocated when the context is made: the update allocates nothing. A repeated
/// update at the same time does not append twice.
class ComplianceEstimator final : public LeafSystem {
 public:
  /// Throws std::invalid_argument for rate_hz <= 0 or capacity < 16.
  explicit ComplianceEstimator(const ComplianceEstimatorConfig& config = {});

  InputPort frame() const { return input(frame_port_); }
  InputPort force_P() const { return input(force_port_); }
  InputPort indentation() const { return input(indentation_port_); }
  /// Throws std::logic_error if the block was made without phase_input.
  InputPort phase() const;
  OutputPort compliance_index() const { return output(index_port_); }
  OutputPort features() const { return output(features_port_); }

  const ComplianceEstimatorConfig& config() const { return config_; }

  /// The ring buffer (per context).
  struct Buffer {
    std::vector<PressSample> samples;
    int head = 0, count = 0;
    double last_t = -1e300;
  };

 private:
  void Update(const LeafContext& c, State& next) const;

  ComplianceEstimatorConfig config_;
  int frame_port_ = -1, force_port_ = -1, indentation_port_ = -1, phase_port_ = -1;
  int index_port_ = -1, features_port_ = -1;
  DiscreteStateSlot<PressFeatures::kNumColumns> features_;  ///< the press features in Names() order
  DiscreteStateSlot<1> index_;                              ///< the compliance index (also the features' last)
  int buffer_ = -1;                                         ///< cache entry: the per-context ring buffer
};

}  // namespace palpate
