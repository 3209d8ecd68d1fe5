#include "systems/sensors/biotac_sensor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/sensors/biotac_geometry.h"

namespace palpate {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t SplitMix64(std::uint64_t* x) {
  std::uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void CheckRange(double lo, double hi, const char* name) {
  if (!(lo <= hi) || lo < 0 || hi > 4095) {
    throw std::invalid_argument(fmt::format(
        "BioTacSensorModelConfig: {}_min/{}_max = {}/{} must satisfy 0 <= min <= max <= 4095", name, name, lo, hi));
  }
}

void CheckPositive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw std::invalid_argument(fmt::format("BioTacSensorModelConfig: {} = {} must be positive and finite", name, v));
  }
}

}  // namespace

// xoshiro256** (Blackman & Vigna), seeded through splitmix64: fast, allocation-free and the same integer sequence
// on every platform. Gaussians by Box-Muller (libm's log/cos may differ in the last bit between C libraries).
void BioTacSensorModel::Rng::Seed(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& v : s) v = SplitMix64(&x);
  has_spare = false;
}

std::uint64_t BioTacSensorModel::Rng::Next() {
  const std::uint64_t result = Rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = Rotl(s[3], 45);
  return result;
}

double BioTacSensorModel::Rng::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

double BioTacSensorModel::Rng::Gaussian() {
  if (has_spare) {
    has_spare = false;
    return spare;
  }
  const double u1 = 1.0 - Uniform();  // (0, 1]
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare = r * std::sin(2.0 * kPi * u2);
  has_spare = true;
  return r * std::cos(2.0 * kPi * u2);
}

BioTacSensorModel::BioTacSensorModel(const BioTacSensorModelConfig& config, std::shared_ptr<const SkinMesh> mesh)
    : config_(config) {
  CheckRange(config.rest_min, config.rest_max, "rest");
  CheckRange(config.pdc_rest_min, config.pdc_rest_max, "pdc_rest");
  CheckRange(config.pac_rest_min, config.pac_rest_max, "pac_rest");
  CheckRange(config.tdc_rest_min, config.tdc_rest_max, "tdc_rest");
  CheckRange(config.tac_rest_min, config.tac_rest_max, "tac_rest");
  CheckPositive(config.footprint_radius, "footprint_radius");
  CheckPositive(config.footprint_cutoff, "footprint_cutoff");
  CheckPositive(config.pac_rate_hz, "pac_rate_hz");
  CheckPositive(config.heat_capacity, "heat_capacity");
  CheckPositive(config.air_conductance, "air_conductance");
  CheckPositive(config.contact_time_scale, "contact_time_scale");
  CheckPositive(config.shear_spread, "shear_spread");
  CheckPositive(config.asperity_pressure, "asperity_pressure");
  if (!(config.asperity_channel >= 0)) {
    throw std::invalid_argument(
        fmt::format("BioTacSensorModelConfig: asperity_channel = {} must be >= 0", config.asperity_channel));
  }
  if (!(config.fluid_impedance_share > 0 && config.fluid_impedance_share <= 1)) {
    throw std::invalid_argument(fmt::format("BioTacSensorModelConfig: fluid_impedance_share = {} must be in (0, 1]",
                                            config.fluid_impedance_share));
  }
  if (!(config.floor_fraction >= 0 && config.floor_fraction < 1)) {
    throw std::invalid_argument(
        fmt::format("BioTacSensorModelConfig: floor_fraction = {} must be in [0, 1)", config.floor_fraction));
  }
  if (!(config.pac_highpass_hz > 0 && config.pac_lowpass_hz > config.pac_highpass_hz &&
        config.pac_lowpass_hz < 0.5 * config.pac_rate_hz)) {
    throw std::invalid_argument(fmt::format(
        "BioTacSensorModelConfig: PAC band {}-{} Hz must satisfy 0 < high-pass < low-pass < pac_rate_hz/2 = {}",
        config.pac_highpass_hz, config.pac_lowpass_hz, 0.5 * config.pac_rate_hz));
  }

  // Per-sensor resting values from their own stream, so changing the noise use does not change the sensor.
  Rng rest;
  rest.Seed(config.seed ^ 0x5EED5EED5EED5EEDULL);
  const auto pick = [&rest](double lo, double hi) { return std::round(lo + (hi - lo) * rest.Uniform()); };
  for (int i = 0; i < kNumElectrodes; ++i) {
    e_rest_[i] = pick(config.rest_min, config.rest_max);
    e_floor_[i] = config.floor_fraction * e_rest_[i];
  }
  pdc_rest_ = pick(config.pdc_rest_min, config.pdc_rest_max);
  pac_rest_ = pick(config.pac_rest_min, config.pac_rest_max);
  tdc_rest_ = pick(config.tdc_rest_min, config.tdc_rest_max);
  tac_rest_ = pick(config.tac_rest_min, config.tac_rest_max);

  // Bilinear first-order sections with prewarped corners.
  const double k_hp = std::tan(kPi * config.pac_highpass_hz / config.pac_rate_hz);
  hp_b0_ = 1.0 / (1.0 + k_hp);
  hp_a1_ = (1.0 - k_hp) / (1.0 + k_hp);
  const double k_lp = std::tan(kPi * config.pac_lowpass_hz / config.pac_rate_hz);
  lp_b0_ = k_lp / (1.0 + k_lp);
  lp_a1_ = (1.0 - k_lp) / (1.0 + k_lp);

  // The heater is a conductance to a fixed hot source equal to the air's, so the core rests resting_excess_K above
  // ambient with no object.
  heater_conductance_ = config.air_conductance;
  heater_temperature_K_ = config.ambient_temperature_K + 2.0 * config.resting_excess_K;

  if (mesh) SetMesh(std::move(mesh));
  Reset();
}

void BioTacSensorModel::Reset() {
  noise_.Seed(config_.seed);
  pac_started_ = false;
  hp_prev_in_ = hp_prev_out_ = lp_prev_in_ = lp_prev_out_ = 0.0;
  pac_ring_.fill(Quantize(pac_rest_));
  pac_head_ = 0;
  temperature_K_ = config_.ambient_temperature_K + config_.resting_excess_K;
  thermal_started_ = false;
  last_frame_t_ = 0.0;
  sequence_ = 0;
}

void BioTacSensorModel::SetMesh(std::shared_ptr<const SkinMesh> mesh) {
  mesh_ = std::move(mesh);
  auto k = std::make_shared<Kernels>();
  k->begin.assign(kNumElectrodes + 1, 0);
  if (mesh_) {
    const SkinMesh& m = *mesh_;
    if (m.position.cols() != m.num_patches() || m.normal.cols() != m.num_patches()) {
      throw std::invalid_argument(fmt::format(
          "BioTacSensorModel::SetMesh: SkinMesh has {} areas but {} positions and {} normals; they must match",
          m.num_patches(), m.position.cols(), m.normal.cols()));
    }
    const double r = config_.footprint_radius;
    const double cutoff2 = std::pow(config_.footprint_cutoff * r, 2);
    for (int i = 0; i < kNumElectrodes; ++i) {
      k->begin[i] = static_cast<int>(k->index.size());
      const Eigen::Vector3d p = BioTacGeometry::electrode_position(i);
      const Eigen::Vector3d n = BioTacGeometry::electrode_normal(i);
      double sum = 0.0;
      for (int j = 0; j < m.num_patches(); ++j) {
        const double d2 = (m.position.col(j) - p).squaredNorm();
        // Patches facing away (the other side of an edge of the core) do not cover this electrode's fluid layer.
        if (d2 > cutoff2 || m.normal.col(j).dot(n) < 0.5) continue;
        const double w = m.area[j] * std::exp(-0.5 * d2 / (r * r));
        k->index.push_back(j);
        k->weight.push_back(w);
        sum += w;
      }
      for (std::size_t q = k->begin[i]; q < k->weight.size(); ++q) k->weight[q] /= sum;
    }
    k->begin[kNumElectrodes] = static_cast<int>(k->index.size());
  }
  kernels_ = std::move(k);
}

void BioTacSensorModel::PrepareMesh(const SkinState& skin) {
  if (skin.mesh != mesh_) SetMesh(skin.mesh);
}

// Electrode count (per electrode i):
//   G_i = sum_j w_ij (clamp(g0 - s_j, 0, g0) + h_j) / (g0 + h_a) + dg_i / g0   relative conductance of the fluid
//         layer over it; h_j = h_a (1 - x/(1 + x^8)^(1/8)), x = load_j / p_a, the channels between the asperities
//   u_i = G_i / (a + (1 - a) G_i)                                   measured admittance with series impedance
//   E_i = floor_i + (rest_i - floor_i) u_i
// where a = fluid_impedance_share: the fluid layer's impedance ~ 1/gap in series with a fixed impedance, so the count
// is 1 at rest, falls slowly at first and approaches the floor as the skin is pressed onto the core (G -> 0).
// Shear: the skin dragged by the object by u (skin relative to core) pushes fluid toward the side it moves to:
//   dg_i = shear_gap_gain (u . n_i) exp(-|p_i - c|^2 / (2 L^2)),  c = pressure-weighted contact centre.
// Electrodes whose normals lean toward u read more (larger gap), those on the trailing side less. The force
// estimator's F = S N (E_rest - E) then points opposite to u, i.e. it is the force the fingertip applies to the
// object, as it is for normal pressing (documented in force_estimator.h).
void BioTacSensorModel::ElectrodeValues(const SkinState& skin, std::array<double, kNumElectrodes>* values) {
  PrepareMesh(skin);
  const double g0 = mesh_ ? mesh_->fluid_gap : 1.0e-3;
  const double a = config_.fluid_impedance_share;

  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  bool have_centre = false;
  if (mesh_ && skin.contact_pressure.size() == mesh_->num_patches()) {
    double wsum = 0.0;
    for (int j = 0; j < mesh_->num_patches(); ++j) {
      const double w = skin.contact_pressure[j] * mesh_->area[j];
      if (w > 0) {
        centre += w * mesh_->position.col(j);
        wsum += w;
      }
    }
    if (wsum > 0) {
      centre /= wsum;
      have_centre = true;
    }
  }
  const bool have_compression = mesh_ && skin.compression.size() == mesh_->num_patches();
  const bool have_pressure = mesh_ && skin.contact_pressure.size() == mesh_->num_patches();
  const double h_asp = config_.asperity_channel * g0;
  const double inv_2L2 = 0.5 / (config_.shear_spread * config_.shear_spread);
  const double inv_pa = 1.0 / config_.asperity_pressure;

  for (int i = 0; i < kNumElectrodes; ++i) {
    double G = 1.0;
    const int b = kernels_ ? kernels_->begin[i] : 0;
    const int e = kernels_ ? kernels_->begin[i + 1] : 0;
    if (have_compression && e > b) {
      G = 0.0;
      for (int k = b; k < e; ++k) {
        const int j = kernels_->index[k];
        const double s = skin.compression[j];
        const double gap = std::clamp(g0 - s, 0.0, g0);
        // The asperities carry load as the skin approaches the core.
        double load = 0.0;
        if (have_pressure && s > 0.0) {
          // Share s / g0: the asperities take load in proportion to how far the skin has closed the gap, which
          // keeps the drops about linear in force below the knee too. A steeper share ((s / g0)^2 or ^8) makes the
          // facet drops grow faster than the force below ~3 N, so the linear estimator reads light presses low.
          const double r = std::min(s / g0, 1.0);
          load = skin.contact_pressure[j] * r;
        }
        // Channels close about linearly with load up to asperity_pressure, then smoothly to zero (the same knee
        // form as the skin law, docs/skin-model.md): depth = h (1 - x / (1 + x^8)^(1/8)), x = load / p_a. Closing
        // linearly keeps the drops about proportional to force up to ~15 N; a hyperbolic closure h / (1 + x) would
        // flatten the facet counts above ~6 N, beyond what the linear estimator can follow.
        const double x = load * inv_pa, x2 = x * x, x4 = x2 * x2;
        const double knee = x / std::sqrt(std::sqrt(std::sqrt(1.0 + x4 * x4)));
        G += kernels_->weight[k] * (gap + h_asp * (1.0 - knee));
      }
      G /= g0 + h_asp;
    }
    if (have_centre) {
      const Eigen::Vector3d p = BioTacGeometry::positions().col(i);
      const double spread = std::exp(-(p - centre).squaredNorm() * inv_2L2);
      G += config_.shear_gap_gain * skin.shear_displacement.dot(BioTacGeometry::N().col(i)) * spread / g0;
    }
    G = std::clamp(G, 0.0, 3.0);
    const double u = G / (a + (1.0 - a) * G);
    (*values)[i] = e_floor_[i] + (e_rest_[i] - e_floor_[i]) * u;
  }
}

std::uint16_t BioTacSensorModel::Quantize(double v) {
  if (!(v > 0.0)) return 0;  // also NaN
  if (v >= 4095.0) return 4095;
  return static_cast<std::uint16_t>(std::floor(v + 0.5));
}

void BioTacSensorModel::SamplePressure(double t, const SkinState& skin) {
  const double p = skin.fluid_pressure;
  if (!pac_started_) {
    // Start the filters settled at the current pressure, so the first sample shows no step.
    hp_prev_in_ = p;
    hp_prev_out_ = 0.0;
    lp_prev_in_ = lp_prev_out_ = 0.0;
    pac_started_ = true;
  }
  const double hp = hp_b0_ * (p - hp_prev_in_) + hp_a1_ * hp_prev_out_;
  hp_prev_in_ = p;
  hp_prev_out_ = hp;
  const double lp = lp_b0_ * (hp + lp_prev_in_) + lp_a1_ * lp_prev_out_;
  lp_prev_in_ = hp;
  lp_prev_out_ = lp;
  // SynTouch's PAC filter inverts: a pressure rise reads below mid-scale.
  const double v = pac_rest_ - config_.pac_counts_per_pa * lp + config_.pac_sigma * noise_.Gaussian();
  pac_ring_[pac_head_] = Quantize(v);
  pac_head_ = (pac_head_ + 1) % BioTacFrame::kPacPerFrame;
}

// Thermal node: C dT/dt = Gh (Th - T) - Gair (T - Ta) - Gc (T - Tobj), with the contact conductance
//   Gc = A / (R_skin + sqrt(pi tau) / e)
// the skin's resistance in series with a semi-infinite object's transient conductance e / sqrt(pi tau) at the time
// scale tau (contact temperature theory). High effusivity (metal) makes Gc large, so the core cools fast. The
// linear ODE is stepped exactly over the frame interval with the skin state held.
void BioTacSensorModel::MakeFrame(double t, const SkinState& skin, BioTacFrame* frame) {
  std::array<double, kNumElectrodes> values;
  ElectrodeValues(skin, &values);
  for (int i = 0; i < kNumElectrodes; ++i) {
    frame->electrodes[i] = Quantize(values[i] + config_.electrode_sigma * noise_.Gaussian());
  }
  const double pdc = pdc_rest_ + config_.pdc_counts_per_pa * skin.fluid_pressure;
  frame->pdc = Quantize(pdc + config_.pdc_sigma * noise_.Gaussian());

  const double dt = thermal_started_ ? std::max(0.0, t - last_frame_t_) : 0.0;
  thermal_started_ = true;
  last_frame_t_ = t;
  double gc = 0.0;
  if (skin.contact_area > 0 && skin.object_effusivity > 0) {
    gc = skin.contact_area /
         (config_.skin_resistance + std::sqrt(kPi * config_.contact_time_scale) / skin.object_effusivity);
  }
  const double g_tot = heater_conductance_ + config_.air_conductance + gc;
  const double t_eq = (heater_conductance_ * heater_temperature_K_ +
                       config_.air_conductance * config_.ambient_temperature_K + gc * skin.object_temperature_K) /
                      g_tot;
  const double tau = config_.heat_capacity / g_tot;
  temperature_K_ = t_eq + (temperature_K_ - t_eq) * std::exp(-dt / tau);
  const double rate = (t_eq - temperature_K_) / tau;
  const double t_rest = config_.ambient_temperature_K + config_.resting_excess_K;
  frame->tdc = Quantize(tdc_rest_ + config_.tdc_counts_per_K * (temperature_K_ - t_rest) +
                        config_.tdc_sigma * noise_.Gaussian());
  frame->tac = Quantize(tac_rest_ - config_.tac_counts_per_K_per_s * rate + config_.tac_sigma * noise_.Gaussian());

  for (int k = 0; k < BioTacFrame::kPacPerFrame; ++k) {
    frame->pac[k] = pac_ring_[(pac_head_ + k) % BioTacFrame::kPacPerFrame];
  }
  frame->t = t;
  frame->sequence = sequence_++;
}

}  // namespace palpate
