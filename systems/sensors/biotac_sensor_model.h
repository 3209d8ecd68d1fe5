#pragma once
// The BioTac sensor model: from the plant's skin deformation (SkinState) to the raw 12-bit counts of a BioTacFrame.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "systems/sensors/biotac_frame.h"
#include "systems/sensors/skin_state.h"

namespace palpate {

/// Parameters of BioTacSensorModel. Resting levels and noise sigmas are the ones measured on real BioTac recordings
/// (the penn-bolt set); the ~2 mm sensing footprint is docs/skin-model.md's; where no measured number exists the
/// default is a stated approximation (see each comment).
struct BioTacSensorModelConfig {
  std::uint64_t seed = 1;  ///< picks the per-sensor resting values and the noise sequence

  // Electrodes.
  double footprint_radius = 2.0e-3;  ///< Gaussian kernel scale of the patches an electrode senses (m)
  double footprint_cutoff = 2.5;     ///< patches farther than cutoff x radius are ignored
  /// Share of the electrode's measured impedance that is the fluid layer's at rest; the rest is series impedance
  /// (electrode, core path, reference). 1 makes counts linear in the fluid layer's conductance; smaller values keep
  /// counts nearly flat for small compressions and drop sharply as the gap closes (impedance ~ 1/gap).
  /// Approximation, chosen (with the asperity values below) so the facet electrodes' drops stay about proportional
  /// to normal force from 0 to ~16 N on the simulated force plate, as the paper's linear estimator assumes: E7-E10
  /// fall 47-62 counts at 1 N and 286-363 at 4 N on aluminium (the recordings: 70-530 at a few newtons), and the
  /// estimator fitted to 12 N reads the plate within 3% RMS. A share of 0.1 flattens the counts above ~6 N (12-14%
  /// RMS), and a press then cannot reach 10 N estimated.
  double fluid_impedance_share = 1.0;
  /// The skin's inner asperities (the paper, "prevent saturation"): once the skin reaches the core, fluid still
  /// flows in channels between them, of depth asperity_channel x g0, which close about linearly with the load on
  /// the asperities up to asperity_pressure and then smoothly to zero (biotac_sensor_model.cc). Approximation of
  /// their geometry; deep channels (20 g0) put most of the electrodes' range after bottoming, so they keep
  /// responding to force after the skin bottoms out (~3.9 N on aluminium) with about the slope they had before
  /// (8 g0 and 0.6 MPa read the SkinContact plate within 3% but the Hertzian plate of calibration_test.cc only
  /// within 7%; 20 g0 and 0.4 MPa: 3.0% and 4.9%).
  double asperity_channel = 20.0;
  double asperity_pressure = 0.4e6;  ///< Pa: load at which the channels are nearly closed (~15 N on a hard plate)
  double floor_fraction = 0.35;      ///< count when the skin touches the core, as a fraction of the resting count
  double rest_min = 3093, rest_max = 3663;  ///< resting counts are drawn uniformly here (medians per electrode)
  /// Change of relative conductance G per unit of (lumped shear displacement projected on an electrode's normal) /
  /// g0, for electrodes near the contact; see biotac_sensor_model.cc for the sign. Approximation (no measured shear
  /// sensitivity was found). A rigid shift of the skin by u alone changes the fluid gap by u.n, worth
  /// 1 / (1 + asperity_channel) = 0.048 here; but the skin pulled taut onto the core on the trailing side (and
  /// lifted on the leading side) also closes (opens) the asperity channels, which carry most of G, so the response
  /// is larger. 0.1 (about twice the shift alone) makes a tangential newton move the counts about as much as a
  /// normal newton (the facet-frame scales S_x/S_z = 1.1 on the simulated force plate). A gain below the shift
  /// alone makes tangential force move the counts several times less than normal force, and the axial tangential
  /// force is lost under the normal force's share of the same electrodes (diagrams/force_plate_calibration.cc).
  double shear_gap_gain = 0.1;
  /// Distance from the contact centre over which the skin's shear moves fluid (m, Gaussian scale). The skin is
  /// anchored only at the base, ~20 mm behind the facet (and at the nail), so its displacement reaches the shaft
  /// electrodes (E17 at 6 mm, E18 at 13 mm, E19 at 17 mm); a scale of 8 mm would leave E18/E19 almost none of it.
  double shear_spread = 12.0e-3;

  // Pressure.
  double pdc_counts_per_pa = 4095.0 / 103421.0;  ///< 0-15 psi over 12 bits, about 40 counts per kPa
  double pdc_rest_min = 779, pdc_rest_max = 864;
  /// PAC gain (counts per Pa). Approximation: the BioTac specification's PAC resolution of about 0.37 Pa per count.
  double pac_counts_per_pa = 2.7;
  double pac_rest_min = 2030, pac_rest_max = 2055;
  double pac_highpass_hz = 20.0, pac_lowpass_hz = 1000.0;
  double pac_rate_hz = 2200.0;

  // Thermal: one lumped node (core and thermistor) heated toward heater_temperature through heater_conductance,
  // cooled by air and, in contact, by the object (see biotac_sensor_model.cc).
  double ambient_temperature_K = 295.15;
  double resting_excess_K = 5.0;         ///< core above ambient at rest (approximation: "a few K")
  double heat_capacity = 0.5;            ///< J/K of the lumped node (approximation)
  double air_conductance = 0.01;         ///< W/K to ambient air (approximation)
  double skin_resistance = 3.0e-4;       ///< m^2 K/W between core and the skin's outer surface (approximation)
  double contact_time_scale = 1.0;       ///< s; the object's transient conductance is e / sqrt(pi * this)
  double tdc_counts_per_K = 50.0;        ///< approximation; TDC rises with temperature
  double tac_counts_per_K_per_s = 50.0;  ///< approximation; TAC is inverted: it rises while the core cools
  double tdc_rest_min = 1837, tdc_rest_max = 2098;
  double tac_rest_min = 2005, tac_rest_max = 2067;

  // Noise (standard deviations before quantization, counts).
  double electrode_sigma = 0.45, pdc_sigma = 0.23, pac_sigma = 3.2, tdc_sigma = 0.3, tac_sigma = 1.1;
};

/// BioTac sensor model (docs/skin-model.md, "From skin state to counts"). Pure C++: the 100 Hz frame and the 2200 Hz
/// PAC samples are produced by two calls so a block can schedule them:
///   SamplePressure(t, skin)      every 1/2200 s: one PAC sample (high-passed fluid pressure);
///   MakeFrame(t, skin, &frame)   every 1/100 s: electrodes, PDC, TDC, TAC, and the last 22 PAC samples.
/// Electrodes follow the conductance of the fluid layer over them (weighted over a ~2 mm footprint), falling toward a
/// floor as the gap closes (slowed by the skin's inner asperities); shear raises the counts on the side the skin is
/// dragged toward and lowers them on the other (SkinState::shear_displacement points along the friction force on the
/// fingertip, as plant/skin_contact.h fills it); PDC is linear in fluid
/// pressure; TDC/TAC come from a lumped heated-core model cooled through the contact area. Noise is seeded
/// (xoshiro256**), values are rounded and clipped to 0..4095.
/// Per sample it allocates nothing, except the first call with a new SkinMesh (it builds the electrode kernels).
/// Copyable without allocation (the kernels are shared): a block keeps it as abstract state.
class BioTacSensorModel {
 public:
  static constexpr int kNumElectrodes = BioTacFrame::kNumElectrodes;

  explicit BioTacSensorModel(const BioTacSensorModelConfig& config = {},
                             std::shared_ptr<const SkinMesh> mesh = nullptr);

  /// Restarts noise, filters, thermal state and the frame counter; keeps the per-sensor resting values.
  void Reset();

  /// Builds the electrode kernels for mesh (allocates). Called by the sample functions when the mesh changes.
  void SetMesh(std::shared_ptr<const SkinMesh> mesh);

  /// One PAC sample at time t (s), to be called at config().pac_rate_hz.
  void SamplePressure(double t, const SkinState& skin);
  /// One frame at time t (s): electrodes, PDC, TDC, TAC from skin, PAC the last 22 samples (oldest first; samples
  /// not yet taken read the PAC resting value).
  void MakeFrame(double t, const SkinState& skin, BioTacFrame* frame);

  /// Noise-free, unquantized electrode values for skin (for tests and for the force-plate calibration study).
  void ElectrodeValues(const SkinState& skin, std::array<double, kNumElectrodes>* values);

  const BioTacSensorModelConfig& config() const { return config_; }
  const std::array<double, kNumElectrodes>& electrode_rest() const { return e_rest_; }
  const std::array<double, kNumElectrodes>& electrode_floor() const { return e_floor_; }
  double pdc_rest() const { return pdc_rest_; }
  double pac_rest() const { return pac_rest_; }
  double tdc_rest() const { return tdc_rest_; }
  double tac_rest() const { return tac_rest_; }
  double core_temperature_K() const { return temperature_K_; }

 private:
  struct Rng {
    std::uint64_t s[4];
    void Seed(std::uint64_t seed);
    std::uint64_t Next();
    double Uniform();   // [0, 1)
    double Gaussian();  // N(0, 1)
    double spare = 0.0;
    bool has_spare = false;
  };
  void PrepareMesh(const SkinState& skin);
  static std::uint16_t Quantize(double v);

  BioTacSensorModelConfig config_;
  std::shared_ptr<const SkinMesh> mesh_;
  // Electrode kernels: for electrode i, patches index[begin[i] .. begin[i+1]) with normalized weights. Immutable
  // and shared, so copying a model (a block's state, copied at every event) allocates nothing.
  struct Kernels {
    std::vector<int> begin, index;
    std::vector<double> weight;
  };
  std::shared_ptr<const Kernels> kernels_;

  std::array<double, kNumElectrodes> e_rest_{}, e_floor_{};
  double pdc_rest_ = 0, pac_rest_ = 0, tdc_rest_ = 0, tac_rest_ = 0;

  Rng noise_;
  // PAC: first-order high-pass then first-order low-pass, bilinear, at pac_rate_hz.
  double hp_b0_ = 0, hp_a1_ = 0, lp_b0_ = 0, lp_a1_ = 0;
  double hp_prev_in_ = 0, hp_prev_out_ = 0, lp_prev_in_ = 0, lp_prev_out_ = 0;
  bool pac_started_ = false;
  std::array<std::uint16_t, BioTacFrame::kPacPerFrame> pac_ring_{};
  int pac_head_ = 0;  // next write position

  double temperature_K_ = 0, last_frame_t_ = 0, heater_temperature_K_ = 0, heater_conductance_ = 0;
  bool thermal_started_ = false;
  std::uint32_t sequence_ = 0;
};

}  // namespace palpate
