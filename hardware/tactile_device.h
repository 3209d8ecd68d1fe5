#pragma once
// TactileDevice: a BioTac as the real-time loop sees it: the latest frame, its sequence number and when it
// arrived. The sequence number is the sensor's own (BioTacFrame::sequence); a frame is new when it changes.

#include "hardware/device.h"
#include "systems/sensors/biotac_frame.h"

namespace palpate {

struct TactileReading {
  BioTacFrame frame;      ///< the latest frame (frame.t: the sensor's timestamp; frame.sequence: its counter)
  double received_s = 0;  ///< CLOCK_MONOTONIC time (s) at which the device got it
  bool valid = false;     ///< false until the first frame arrived
};

class TactileDevice : public virtual Device {
 public:
  /// Nominal frame period (s): 0.01 for the BioTac's 100 Hz frames. The safety monitor's stale-frame limit is a
  /// multiple of it.
  virtual double frame_period() const = 0;
  /// Copies the latest frame into *out. False on a fault (see fault()). Allocation-free, non-blocking.
  virtual bool ReadFrame(TactileReading* out) noexcept = 0;
};

}  // namespace palpate
