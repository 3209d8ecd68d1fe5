#pragma once
// ReplayTactileDevice: a TactileDevice that plays a BioTac recording CSV (systems/sensors/biotac_recording.h:
// t_s, E1..E19, PDC, PAC, TDC, TAC) at its real rate: a row becomes the latest frame once CLOCK_MONOTONIC time
// since Activate() reaches its time since the first row. Each row is one frame, numbered 1, 2, ... The recording
// keeps PAC at the frame rate, so all 22 PAC samples of a frame carry the row's PAC. At the end it stops
// producing frames (the stale-sensor check then stops the run) unless loop is set.
//
// Paced by reads (ReplayOptions::read_period_s > 0): the replay's clock is not the wall clock but advances by
// read_period_s at every ReadFrame after the first, as a loop that reads once per tick of that period sees time.
// A lockstep deploy, whose ticks run as fast as its world allows, so plays the recording in the controller's time.

#include <atomic>
#include <string>
#include <vector>

#include "hardware/tactile_device.h"
#include "systems/sensors/biotac_recording.h"

namespace palpate {

struct ReplayOptions {
  bool loop = false;
  double speed = 1.0;  ///< playback rate (1: real time)
  /// > 0: the replay's clock advances this much per ReadFrame call (s) instead of with the wall clock.
  double read_period_s = 0.0;
};

class ReplayTactileDevice final : public TactileDevice {
 public:
  /// Reads the file (throws std::runtime_error from BioTacRecording::Read naming file, line and column).
  explicit ReplayTactileDevice(const std::string& csv_path, ReplayOptions options = {});
  explicit ReplayTactileDevice(BioTacRecording recording, ReplayOptions options = {});

  std::string name() const override { return "replay:" + source_; }
  void Configure() override;
  void Activate() override;
  void Deactivate() override;
  const char* fault() const noexcept override { return nullptr; }

  /// The median spacing of the recording's rows (s).
  double frame_period() const override { return frame_period_; }
  bool ReadFrame(TactileReading* out) noexcept override;

  int num_frames() const { return static_cast<int>(frames_.size()); }
  /// Frames delivered so far (rows whose time has come, over all loops).
  long frames_played() const { return played_; }

 private:
  void Prepare(const BioTacRecording& recording);

  std::string source_;
  ReplayOptions options_;
  std::vector<BioTacFrame> frames_;
  std::vector<double> offsets_;  // row time - first row time (s)
  double frame_period_ = 0.01;
  double start_s_ = 0.0;
  long next_ = 0;  // index (over all loops) of the next row to deliver
  long played_ = 0;
  long reads_ = 0;  // ReadFrame calls since Activate (paced by reads)
};

}  // namespace palpate
