#include "hardware/replay_tactile_device.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {
namespace {

double MonotonicS() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::uint16_t Count(double v) { return static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 4095L)); }

}  // namespace

ReplayTactileDevice::ReplayTactileDevice(const std::string& csv_path, ReplayOptions options)
    : ReplayTactileDevice(BioTacRecording::Read(csv_path), options) {}

ReplayTactileDevice::ReplayTactileDevice(BioTacRecording recording, ReplayOptions options)
    : source_(recording.source.empty() ? std::string("memory") : recording.source), options_(options) {
  if (!(options_.speed > 0.0)) throw std::invalid_argument("ReplayTactileDevice: speed must be positive");
  if (!(options_.read_period_s >= 0.0) || !std::isfinite(options_.read_period_s))
    throw std::invalid_argument("ReplayTactileDevice: read_period_s must be >= 0 and finite");
  Prepare(recording);
}

void ReplayTactileDevice::Prepare(const BioTacRecording& rec) {
  if (rec.size() < 2)
    throw std::runtime_error(
        fmt::format("ReplayTactileDevice: recording '{}' has {} rows; at least 2 are needed", source_, rec.size()));
  const double t0 = rec.rows.front().t;
  std::vector<double> gaps;
  for (int i = 0; i < rec.size(); ++i) {
    const BioTacRecordingRow& r = rec.rows[static_cast<std::size_t>(i)];
    BioTacFrame f;
    f.t = r.t;
    f.sequence = static_cast<std::uint32_t>(i + 1);
    for (int e = 0; e < BioTacFrame::kNumElectrodes; ++e)
      f.electrodes[static_cast<std::size_t>(e)] = Count(r.E[static_cast<std::size_t>(e)]);
    f.pdc = Count(r.pdc);
    f.pac.fill(Count(r.pac));
    f.tdc = Count(r.tdc);
    f.tac = Count(r.tac);
    frames_.push_back(f);
    offsets_.push_back(r.t - t0);
    if (i > 0) gaps.push_back(r.t - rec.rows[static_cast<std::size_t>(i - 1)].t);
  }
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
  frame_period_ = gaps[gaps.size() / 2] / options_.speed;
}

void ReplayTactileDevice::Configure() { set_state(DeviceState::kConfigured); }

void ReplayTactileDevice::Activate() {
  if (state() == DeviceState::kUnconfigured) Configure();
  start_s_ = MonotonicS();
  next_ = 0;
  played_ = 0;
  reads_ = 0;
  set_state(DeviceState::kActive);
}

void ReplayTactileDevice::Deactivate() {
  if (state() == DeviceState::kActive) set_state(DeviceState::kConfigured);
}

bool ReplayTactileDevice::ReadFrame(TactileReading* out) noexcept {
  const long n = static_cast<long>(frames_.size());
  // One loop lasts the recording plus one frame period (the last row is shown for one period before row 1).
  const double loop_s = offsets_.back() + frame_period_ * options_.speed;
  const double elapsed = (options_.read_period_s > 0.0 ? static_cast<double>(reads_++) * options_.read_period_s
                                                       : MonotonicS() - start_s_) *
                         options_.speed;
  long latest = -1;
  for (;;) {
    if (!options_.loop && next_ >= n) break;
    const long lap = next_ / n;
    const double due = static_cast<double>(lap) * loop_s + offsets_[static_cast<std::size_t>(next_ % n)];
    if (due > elapsed + 1e-9) break;  // a nanosecond's slack: k read periods reach the k-th row exactly
    latest = next_++;
    ++played_;
  }
  if (latest >= 0) {
    out->frame = frames_[static_cast<std::size_t>(latest % n)];
    // Over loops the sequence keeps counting, as a live sensor's would.
    out->frame.sequence = static_cast<std::uint32_t>(latest + 1);
    out->received_s = MonotonicS();
    out->valid = true;
  }
  return true;
}

}  // namespace palpate
