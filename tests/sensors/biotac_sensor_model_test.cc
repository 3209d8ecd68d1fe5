#include "systems/sensors/biotac_sensor_model.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "systems/sensors/biotac_geometry.h"
#include "systems/sensors/force_estimator.h"
#include "tests/sensors/synthetic_skin.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

using test::MakeSyntheticSkin;
using test::RestingState;
using test::SyntheticSkin;

constexpr int kE7 = BioTacGeometry::Index(7), kE10 = BioTacGeometry::Index(10), kE17 = BioTacGeometry::Index(17);

BioTacSensorModelConfig Config(std::uint64_t seed = 7) {
  BioTacSensorModelConfig c;
  c.seed = seed;
  return c;
}

void Compress(const SyntheticSkin& skin, const std::vector<int>& patches, double s, SkinState* state) {
  for (int j : patches) {
    state->compression[j] = s;
    state->contact_pressure[j] = 1e4;
  }
}

// Standard deviation of round(mu + sigma n) for an integer mu: what a quantized noisy channel shows.
double QuantizedSigma(double sigma) {
  double var = 0.0;
  for (int k = 1; k < 60; ++k) {
    const double p =
        0.5 * (std::erfc((k - 0.5) / (sigma * std::sqrt(2.0))) - std::erfc((k + 0.5) / (sigma * std::sqrt(2.0))));
    var += 2.0 * k * k * p;
  }
  return std::sqrt(var);
}

TEST(BioTacSensorModelTest, RestingValuesDifferPerElectrodeAndSensorWithinMeasuredRange) {
  BioTacSensorModel a(Config(1)), b(Config(2));
  int same = 0;
  for (int i = 0; i < 19; ++i) {
    EXPECT_GE(a.electrode_rest()[i], 3093);
    EXPECT_LE(a.electrode_rest()[i], 3663);
    if (a.electrode_rest()[i] == b.electrode_rest()[i]) ++same;
  }
  EXPECT_LT(same, 3);
  EXPECT_NE(a.electrode_rest()[0], a.electrode_rest()[1]);
  EXPECT_GE(a.pdc_rest(), 779);
  EXPECT_LE(a.pdc_rest(), 864);
  EXPECT_GE(a.tdc_rest(), 1837);
  EXPECT_LE(a.tdc_rest(), 2098);
}

TEST(BioTacSensorModelTest, CountsFallUnderCompressionAndReachTheFloorOnTheCore) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModel model(Config(), skin.mesh);
  SkinState state = RestingState(skin);
  const double g0 = skin.mesh->fluid_gap;
  std::array<double, 19> v0, v1, v2, v3, v4;
  model.ElectrodeValues(state, &v0);
  Compress(skin, skin.facet, 0.2 * g0, &state);
  model.ElectrodeValues(state, &v1);
  Compress(skin, skin.facet, 0.6 * g0, &state);
  model.ElectrodeValues(state, &v2);
  // Past the gap everywhere: the skin lies on the core under every electrode's footprint, at a moderate and then
  // at a very large contact pressure (the asperity channels close: the floor).
  for (const auto* patches : {&skin.facet, &skin.ventral}) Compress(skin, *patches, 1.2 * g0, &state);
  model.ElectrodeValues(state, &v3);
  state.contact_pressure.setConstant(1e10);
  model.ElectrodeValues(state, &v4);
  for (int i = kE7; i <= kE10; ++i) {
    EXPECT_NEAR(v0[i], model.electrode_rest()[i], 1e-9);
    // The gap carries only 1/(1 + asperity_channel) of the range (the asperity channels keep the rest for the
    // loads after bottoming, so the drops stay about linear in force to ~15 N): tens of counts per 0.2-0.4 g0.
    EXPECT_LT(v1[i], v0[i] - 10.0) << BioTacGeometry::ElectrodeName(i);
    EXPECT_LT(v2[i], v1[i] - 20.0) << BioTacGeometry::ElectrodeName(i);
    EXPECT_LT(v3[i], v2[i] - 20.0) << BioTacGeometry::ElectrodeName(i);
    EXPECT_GT(v3[i], v4[i] + 1000.0) << BioTacGeometry::ElectrodeName(i);  // most of the range is left on the core
    EXPECT_NEAR(v4[i], model.electrode_floor()[i], 1.0) << BioTacGeometry::ElectrodeName(i);
  }
  // Compress only the facet again for the comparisons below.
  state.compression.setZero();
  state.contact_pressure.setZero();
  Compress(skin, skin.facet, 0.6 * g0, &state);
  model.ElectrodeValues(state, &v2);
  Compress(skin, skin.facet, 0.2 * g0, &state);
  model.ElectrodeValues(state, &v1);
  // E17's footprint holds only a little of the facet: it falls far less than the facet electrodes.
  EXPECT_GT(v1[kE17], v1[kE10] + 0.5 * (v0[kE10] - v1[kE10]));
  // Electrodes with no compressed skin over them keep their resting counts.
  EXPECT_DOUBLE_EQ(v2[BioTacGeometry::Index(5)], model.electrode_rest()[BioTacGeometry::Index(5)]);
}

TEST(BioTacSensorModelTest, ShearRaisesTheLeadingSideAndLowersTheTrailingSide) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModel model(Config(), skin.mesh);
  SkinState state = RestingState(skin);
  Compress(skin, skin.facet, 0.3 * skin.mesh->fluid_gap, &state);
  std::array<double, 19> base, sheared;
  model.ElectrodeValues(state, &base);
  // The object drags the skin toward +y_B by 0.3 mm.
  state.shear_displacement = Eigen::Vector3d(0, 0.3e-3, 0);
  model.ElectrodeValues(state, &sheared);
  const int E1 = BioTacGeometry::Index(1), E11 = BioTacGeometry::Index(11);
  const int E2 = BioTacGeometry::Index(2), E12 = BioTacGeometry::Index(12);
  EXPECT_GT(sheared[E11], base[E11] + 8.0);  // +y side (normals lean to +y) reads more
  EXPECT_GT(sheared[E12], base[E12] + 8.0);
  EXPECT_LT(sheared[E1], base[E1] - 8.0);  // -y side reads less
  EXPECT_LT(sheared[E2], base[E2] - 8.0);
  EXPECT_NEAR(sheared[kE17], base[kE17], 1e-9);  // normal (0,0,-1) has no y part

  // The estimator turns that into a force of the fingertip on the object opposite to the skin's drag.
  ForceEstimator::ElectrodeArray d0, d1;
  for (int i = 0; i < 19; ++i) {
    d0[i] = model.electrode_rest()[i] - base[i];
    d1[i] = model.electrode_rest()[i] - sheared[i];
  }
  const Eigen::Vector3d f0 = ForceEstimator::WeightedNormalSum(d0), f1 = ForceEstimator::WeightedNormalSum(d1);
  // (f0.y is not exactly zero: E2 and E12 see a little of the facet and have different resting counts.)
  EXPECT_LT(f1.y() - f0.y(), -20.0);
  EXPECT_LT(std::abs(f0.y()), 0.05 * std::abs(f1.y() - f0.y()));
}

// Table 1's inputs: pressed normally the four facet electrodes fall alike; tilted about y_P (pitch) E8 and E9
// differ, about x_P (roll) E7 and E10, and the more compressed one reads less.
TEST(BioTacSensorModelTest, FacetPairsAreSymmetricWhenNormalAndDifferWhenTilted) {
  const SyntheticSkin skin = MakeSyntheticSkin(0.5e-3, /*with_ventral=*/false);
  BioTacSensorModelConfig c = Config();
  c.footprint_cutoff = 2.45;  // 2.5 x 2 mm puts grid points exactly on the cutoff, where rounding picks a side
  BioTacSensorModel model(c, skin.mesh);
  const Eigen::Isometry3d X_PB = BioTacGeometry::X_BP().inverse();
  const int E7 = kE7, E8 = BioTacGeometry::Index(8), E9 = BioTacGeometry::Index(9), E10 = kE10;
  // Relative drop (0 at rest, 1 at the floor), so the per-electrode resting values do not matter.
  const auto relative = [&](const std::array<double, 19>& v, int i) {
    return (model.electrode_rest()[i] - v[i]) / (model.electrode_rest()[i] - model.electrode_floor()[i]);
  };
  const auto press = [&](double slope_x, double slope_y) {
    SkinState s = RestingState(skin);
    for (int j : skin.facet) {
      const Eigen::Vector3d p = X_PB * skin.mesh->position.col(j);
      const double r2 = p.head<2>().squaredNorm();
      if (r2 > 9.2e-6) continue;  // a 3 mm disc around the facet centre (not through grid points)
      s.compression[j] = std::max(0.0, 0.5e-3 + slope_x * p.x() + slope_y * p.y());
      s.contact_pressure[j] = 2e4;
    }
    std::array<double, 19> v;
    model.ElectrodeValues(s, &v);
    return v;
  };
  const auto flat = press(0, 0);
  // 0.5 mm of a 1 mm gap is about 2% of the range: the gap holds 1/(1 + asperity_channel) of it (config).
  EXPECT_GT(relative(flat, E7), 0.015);
  const double margin = 0.1 * relative(flat, E7);  // a tilt of 0.1 mm/mm moves the pair apart by more than this
  EXPECT_NEAR(relative(flat, E7), relative(flat, E10), 1e-9);
  EXPECT_NEAR(relative(flat, E8), relative(flat, E9), 1e-9);
  const auto pitched = press(0.1, 0);  // deeper toward +x_P (E9): 0.1 mm per mm
  EXPECT_GT(relative(pitched, E9), relative(pitched, E8) + margin);
  EXPECT_NEAR(relative(pitched, E7), relative(pitched, E10), 1e-9);
  const auto rolled = press(0, 0.1);  // deeper toward +y_P (E7)
  EXPECT_GT(relative(rolled, E7), relative(rolled, E10) + margin);
  EXPECT_NEAR(relative(rolled, E8), relative(rolled, E9), 1e-9);
}

TEST(BioTacSensorModelTest, PdcRisesAbout40CountsPerKilopascal) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModel model(Config(), skin.mesh);
  SkinState state = RestingState(skin);
  state.fluid_pressure = 10e3;
  double sum = 0.0;
  const int n = 400;
  BioTacFrame frame;
  for (int k = 0; k < n; ++k) {
    model.MakeFrame(0.01 * k, state, &frame);
    sum += frame.pdc;
  }
  const double per_kpa = (sum / n - model.pdc_rest()) / 10.0;
  EXPECT_NEAR(per_kpa, 39.6, 0.2);  // 4095 counts over 15 psi = 103.4 kPa
}

TEST(BioTacSensorModelTest, PacIsAnInvertedHighPassOfPressure) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModelConfig c = Config();
  c.pac_sigma = 0.0;
  BioTacSensorModel model(c, skin.mesh);
  SkinState state = RestingState(skin);
  BioTacFrame frame;
  const double dt = 1.0 / 2200.0;
  int k = 0;
  for (; k < 220; ++k) model.SamplePressure(k * dt, state);
  model.MakeFrame(k * dt, state, &frame);
  EXPECT_EQ(frame.pac[21], static_cast<int>(model.pac_rest()));
  state.fluid_pressure = 100.0;  // a 100 Pa step
  model.SamplePressure(k++ * dt, state);
  model.SamplePressure(k++ * dt, state);
  model.MakeFrame(k * dt, state, &frame);
  EXPECT_LT(frame.pac[21], model.pac_rest() - 150.0);                   // inverted: a rise reads below mid-scale
  for (int m = 0; m < 440; ++m) model.SamplePressure(k++ * dt, state);  // 0.2 s >> 1 / (2 pi 20 Hz)
  model.MakeFrame(k * dt, state, &frame);
  EXPECT_NEAR(frame.pac[21], model.pac_rest(), 1.0);
}

TEST(BioTacSensorModelTest, NoiseSigmasMatchTheSpecifiedOnes) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModelConfig c = Config(11);
  BioTacSensorModel model(c, skin.mesh);
  const SkinState state = RestingState(skin);
  const int n = 4000;
  std::array<double, 19> e_sum{}, e_sum2{};
  double pdc = 0, pdc2 = 0, pac = 0, pac2 = 0, tac = 0, tac2 = 0;
  BioTacFrame f;
  for (int k = 0; k < n; ++k) {
    model.SamplePressure(0.01 * k, state);
    model.MakeFrame(0.01 * k, state, &f);
    for (int i = 0; i < 19; ++i) {
      e_sum[i] += f.electrodes[i];
      e_sum2[i] += double(f.electrodes[i]) * f.electrodes[i];
    }
    pdc += f.pdc, pdc2 += double(f.pdc) * f.pdc;
    pac += f.pac[21], pac2 += double(f.pac[21]) * f.pac[21];
    tac += f.tac, tac2 += double(f.tac) * f.tac;
  }
  const auto sd = [n](double s, double s2) { return std::sqrt(s2 / n - (s / n) * (s / n)); };
  double e_sigma = 0.0;
  for (int i = 0; i < 19; ++i) e_sigma += sd(e_sum[i], e_sum2[i]) / 19.0;
  std::printf(
      "measured sigma (quantized): electrodes %.3f (expect %.3f), PDC %.3f (%.3f), PAC %.3f (%.3f), TAC %.3f "
      "(%.3f)\n",
      e_sigma, QuantizedSigma(c.electrode_sigma), sd(pdc, pdc2), QuantizedSigma(c.pdc_sigma), sd(pac, pac2),
      QuantizedSigma(c.pac_sigma), sd(tac, tac2), QuantizedSigma(c.tac_sigma));
  EXPECT_NEAR(e_sigma, QuantizedSigma(c.electrode_sigma), 0.05 * QuantizedSigma(c.electrode_sigma));
  EXPECT_NEAR(sd(pdc, pdc2), QuantizedSigma(c.pdc_sigma), 0.25 * QuantizedSigma(c.pdc_sigma));
  EXPECT_NEAR(sd(pac, pac2), QuantizedSigma(c.pac_sigma), 0.06 * QuantizedSigma(c.pac_sigma));
  EXPECT_NEAR(sd(tac, tac2), QuantizedSigma(c.tac_sigma), 0.06 * QuantizedSigma(c.tac_sigma));
  // The means stay at the resting values (noise is zero-mean).
  EXPECT_NEAR(e_sum[kE7] / n, model.electrode_rest()[kE7], 0.05);
}

TEST(BioTacSensorModelTest, SameSeedSameFramesOtherSeedOtherNoise) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModel a(Config(5), skin.mesh), b(Config(5), skin.mesh), c(Config(6), skin.mesh);
  SkinState state = RestingState(skin);
  Compress(skin, skin.facet, 0.3e-3, &state);
  state.fluid_pressure = 3e3;
  BioTacFrame fa, fb, fc;
  int differ = 0;
  for (int k = 0; k < 50; ++k) {
    for (auto* m : {&a, &b, &c}) m->SamplePressure(0.01 * k, state);
    a.MakeFrame(0.01 * k, state, &fa);
    b.MakeFrame(0.01 * k, state, &fb);
    c.MakeFrame(0.01 * k, state, &fc);
    ASSERT_EQ(fa.electrodes, fb.electrodes);
    ASSERT_EQ(fa.pac, fb.pac);
    ASSERT_EQ(fa.pdc, fb.pdc);
    ASSERT_EQ(fa.tac, fb.tac);
    differ += fa.electrodes != fc.electrodes;
  }
  EXPECT_GT(differ, 40);
  // Reset replays the same sequence.
  a.Reset();
  BioTacFrame again;
  a.SamplePressure(0.0, state);
  a.MakeFrame(0.0, state, &again);
  BioTacSensorModel fresh(Config(5), skin.mesh);
  fresh.SamplePressure(0.0, state);
  fresh.MakeFrame(0.0, state, &fb);
  EXPECT_EQ(again.electrodes, fb.electrodes);
  EXPECT_EQ(again.sequence, 0u);
}

TEST(BioTacSensorModelTest, ValuesAreQuantizedAndClippedTo12Bits) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModelConfig c = Config();
  c.rest_min = c.rest_max = 4000;  // a sensor resting near full scale
  BioTacSensorModel model(c, skin.mesh);
  SkinState state = RestingState(skin);
  BioTacFrame f;
  state.fluid_pressure = 500e3;  // far above 15 psi
  model.MakeFrame(0.0, state, &f);
  EXPECT_EQ(f.pdc, 4095);
  state.fluid_pressure = -500e3;
  model.MakeFrame(0.01, state, &f);
  EXPECT_EQ(f.pdc, 0);
  // A large shear opens the leading side beyond full scale: clipped, not wrapped.
  Compress(skin, skin.facet, 0.1e-3, &state);
  state.shear_displacement = Eigen::Vector3d(0, 5e-3, 0);
  model.MakeFrame(0.02, state, &f);
  for (auto e : f.electrodes) EXPECT_LE(e, 4095);
  EXPECT_EQ(f.E(11), 4095);
  // PAC saturates at 0 for a large pressure step (inverted).
  state.fluid_pressure = 0.0;
  model.SamplePressure(0.0, state);
  state.fluid_pressure = 50e3;
  model.SamplePressure(1.0 / 2200, state);
  model.MakeFrame(0.03, state, &f);
  EXPECT_EQ(f.pac[21], 0);
}

TEST(BioTacSensorModelTest, SamplingAllocatesNothing) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModel model(Config(), skin.mesh);
  SkinState state = RestingState(skin);
  Compress(skin, skin.facet, 0.4e-3, &state);
  state.shear_displacement = Eigen::Vector3d(1e-4, 0, 0);
  state.contact_area = 5e-5;
  state.object_effusivity = 24000;
  BioTacFrame f;
  model.SamplePressure(0.0, state);
  model.MakeFrame(0.0, state, &f);
  test::AllocationCounter counter;
  for (int k = 1; k < 100; ++k) {
    for (int m = 0; m < 22; ++m) model.SamplePressure(0.01 * k + m / 2200.0, state);
    model.MakeFrame(0.01 * k, state, &f);
  }
  EXPECT_EQ(counter.count(), 0);
}

TEST(BioTacSensorModelTest, FirstUseOfAMeshBuildsTheKernelsThenReusesThem) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModel model(Config());  // no mesh given
  SkinState state = RestingState(skin);
  Compress(skin, skin.facet, 0.5e-3, &state);
  BioTacFrame f;
  model.MakeFrame(0.0, state, &f);
  EXPECT_LT(f.E(8), model.electrode_rest()[BioTacGeometry::Index(8)] - 50);
}

// TAC peak |TAC - rest| and TDC fall over 3 s of touching an object of effusivity e (no noise, to see the model).
std::pair<double, double> ThermalResponse(double effusivity) {
  const SyntheticSkin skin = MakeSyntheticSkin();
  BioTacSensorModelConfig c = Config();
  c.tac_sigma = c.tdc_sigma = 0.0;
  BioTacSensorModel model(c, skin.mesh);
  SkinState state = RestingState(skin);
  BioTacFrame f;
  double tac_peak = 0.0, tdc_end = 0.0;
  for (int k = 0; k < 400; ++k) {
    if (k == 100) {
      state.contact_area = 50e-6;  // 50 mm^2
      state.object_effusivity = effusivity;
      state.object_temperature_K = 295.15;
    }
    model.MakeFrame(0.01 * k, state, &f);
    if (k < 100) { EXPECT_NEAR(f.tac, model.tac_rest(), 0.5); }
    tac_peak = std::max(tac_peak, std::abs(f.tac - model.tac_rest()));
    tdc_end = f.tdc;
  }
  return {tac_peak, model.tdc_rest() - tdc_end};
}

TEST(BioTacSensorModelTest, AluminiumDrawsHeatFarFasterThanRubber) {
  // Effusivities sqrt(k rho c) as in plant/materials.cc: aluminium 2.2e4, neoprene 740 W s^0.5 / m^2 K.
  const auto [tac_al, tdc_al] = ThermalResponse(22000.0);
  const auto [tac_rub, tdc_rub] = ThermalResponse(740.0);
  std::printf("TAC peak: aluminium %.1f counts, rubber %.1f counts (ratio %.1f); TDC fall %.0f vs %.0f\n", tac_al,
              tac_rub, tac_al / tac_rub, tdc_al, tdc_rub);
  EXPECT_GT(tac_rub, 2.0);
  EXPECT_GE(tac_al, 5.0 * tac_rub);
  EXPECT_GT(tdc_al, 3.0 * tdc_rub);
}

TEST(BioTacSensorModelTest, InvalidConfigurationIsRefusedWithTheParameterName) {
  BioTacSensorModelConfig c;
  c.rest_min = 4000;
  c.rest_max = 3000;
  try {
    BioTacSensorModel m(c);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rest_min"), std::string::npos) << e.what();
  }
  c = BioTacSensorModelConfig{};
  c.pac_lowpass_hz = 1500;
  EXPECT_THROW(BioTacSensorModel m(c), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
