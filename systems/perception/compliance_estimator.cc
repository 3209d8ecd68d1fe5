#include "systems/perception/compliance_estimator.h"

#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

ComplianceEstimator::ComplianceEstimator(const ComplianceEstimatorConfig& config) : config_(config) {
  if (!(config.rate_hz > 0)) {
    throw std::invalid_argument(fmt::format(
        "ComplianceEstimator: rate_hz = {} must be positive (the BioTac frame rate, 100 Hz)", config.rate_hz));
  }
  if (config.capacity < 16) {
    throw std::invalid_argument(fmt::format(
        "ComplianceEstimator: capacity = {} samples is too small for a press (use at least 16; default 4096)",
        config.capacity));
  }
  frame_port_ = DeclareAbstractInputPort<BioTacFrame>("frame");
  force_port_ = DeclareVectorInputPort("force_P", 3, {"x", "y", "z"}, "force");
  indentation_port_ = DeclareVectorInputPort("indentation", 1, {}, "length");
  if (config.phase_input) phase_port_ = DeclareVectorInputPort("phase", 1);

  constexpr int n = PressFeatures::kNumColumns;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  features_ = DeclareDiscreteState<n>("features", Eigen::Matrix<double, n, 1>::Constant(kNaN));
  index_ = DeclareDiscreteState("compliance_index", kNaN);
  Buffer model;
  model.samples.resize(static_cast<std::size_t>(config.capacity));
  buffer_ = DeclareCacheEntry<Buffer>(std::move(model), nullptr);  // plain per-context storage

  DeclarePeriodicDiscreteUpdate(1.0 / config.rate_hz, 0.0,
                                [this](const LeafContext& c, State& next) { Update(c, next); });
  index_port_ = DeclareVectorOutputPort(
      "compliance_index", 1, [this](const LeafContext& c, VectorRef y) { y[0] = index_(c.discrete_state()); },
      Dependencies::All());
  features_port_ = DeclareVectorOutputPort(
      "features", n, [this](const LeafContext& c, VectorRef y) { y = features_(c.discrete_state()); },
      Dependencies::All(), PressFeatures::Names());
}

InputPort ComplianceEstimator::phase() const {
  if (phase_port_ < 0) {
    throw std::logic_error(
        "ComplianceEstimator::phase(): the block has no phase input; construct it with "
        "ComplianceEstimatorConfig::phase_input = true");
  }
  return input(phase_port_);
}

void ComplianceEstimator::Update(const LeafContext& c, State& next) const {
  const Context& root = c.root();
  Buffer& b = root.mutable_cache_value(root.leaf_index(*this), buffer_).get_mutable<Buffer>();
  const double t = c.time();
  if (t > b.last_t) {
    b.last_t = t;
    const BioTacFrame& frame = EvalAbstractInput<BioTacFrame>(c, frame_port_);
    const int capacity = static_cast<int>(b.samples.size());
    const int slot = (b.head + b.count) % capacity;
    PressSample& s = b.samples[static_cast<std::size_t>(slot)];
    s.t = t;
    s.force_normal_est_N = EvalVectorInput(c, force_port_)[2];
    s.indentation_m = EvalVectorInput(c, indentation_port_)[0];
    s.pdc = frame.pdc;
    for (int k = 0; k < BioTacFrame::kNumElectrodes; ++k) s.E[k] = frame.electrodes[k];
    s.phase = phase_port_ >= 0 ? static_cast<int>(std::lround(EvalVectorInput(c, phase_port_)[0])) : -1;
    if (b.count < capacity) {
      ++b.count;
    } else {
      b.head = (b.head + 1) % capacity;  // full: the oldest sample goes
    }
  }
  const PressFeatures f = ComputePressFeaturesRing(b.samples.data(), static_cast<int>(b.samples.size()), b.head,
                                                   b.count, config_.target_force_N, config_.features);
  std::array<double, PressFeatures::kNumColumns> values;
  f.ValuesInto(&values);
  auto xd = next.discrete();
  features_(xd) = Eigen::Map<const Eigen::Matrix<double, PressFeatures::kNumColumns, 1>>(values.data());
  index_(xd) = f.compliance_index;
}

}  // namespace palpate
