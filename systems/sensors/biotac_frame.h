#pragma once
// One BioTac frame, as the sensor reports it: raw 12-bit counts (0..4095). Electrodes are named E1..E19 (1-based);
// electrodes[0] is E1. Counts FALL as the skin is pressed toward the core (impedance rises).

#include <array>
#include <cstdint>

namespace palpate {

struct BioTacFrame {
  static constexpr int kNumElectrodes = 19;
  static constexpr int kPacPerFrame = 22;  ///< PAC is sampled 22 times per 100 Hz frame (2200 Hz)

  double t = 0.0;                                          ///< timestamp of the frame (s)
  std::uint32_t sequence = 0;                              ///< frame counter, increments by one per frame
  std::array<std::uint16_t, kNumElectrodes> electrodes{};  ///< E1..E19
  std::uint16_t pdc = 0;                                   ///< low-pass fluid pressure
  std::array<std::uint16_t, kPacPerFrame> pac{};           ///< high-pass fluid pressure, oldest first
  std::uint16_t tdc = 0;                                   ///< core temperature (thermistor behind E10)
  std::uint16_t tac = 0;                                   ///< thermal flux (about the derivative of TDC)

  /// E_k with k = 1..19, as the paper names them.
  std::uint16_t E(int k) const { return electrodes[static_cast<std::size_t>(k - 1)]; }
};

}  // namespace palpate
