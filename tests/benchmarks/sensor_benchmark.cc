// deps: palpate_sensors
// ns per BioTac frame of the sensor model (about 800 skin patches) and per force estimate.

#include <benchmark/benchmark.h>

#include "systems/sensors/biotac_sensor_model.h"
#include "systems/sensors/force_estimator.h"
#include "tests/sensors/synthetic_skin.h"

namespace palpate {
namespace {

SkinState PressedState(const test::SyntheticSkin& skin) {
  SkinState s = test::RestingState(skin);
  for (int j : skin.facet) {
    s.compression[j] = 0.5e-3;
    s.contact_pressure[j] = 30e3;
  }
  s.fluid_pressure = 8e3;
  s.shear_displacement = Eigen::Vector3d(0, 1e-4, 0);
  s.contact_area = 50e-6;
  s.object_effusivity = 24000;
  return s;
}

// Electrodes, PDC, TDC, TAC of one 100 Hz frame.
void BM_SensorModelMakeFrame(benchmark::State& st) {
  const test::SyntheticSkin skin = test::MakeSyntheticSkin(0.37e-3);
  BioTacSensorModel model({}, skin.mesh);
  const SkinState s = PressedState(skin);
  BioTacFrame f;
  double t = 0.0;
  for (auto _ : st) {
    model.MakeFrame(t += 0.01, s, &f);
    benchmark::DoNotOptimize(f);
  }
  st.counters["patches"] = skin.mesh->num_patches();
}
BENCHMARK(BM_SensorModelMakeFrame);

// A whole frame as a block runs it: 22 PAC samples at 2200 Hz plus MakeFrame.
void BM_SensorModelFullFrameWith22Pac(benchmark::State& st) {
  const test::SyntheticSkin skin = test::MakeSyntheticSkin(0.37e-3);
  BioTacSensorModel model({}, skin.mesh);
  const SkinState s = PressedState(skin);
  BioTacFrame f;
  double t = 0.0;
  for (auto _ : st) {
    for (int k = 0; k < 22; ++k) model.SamplePressure(t + k / 2200.0, s);
    model.MakeFrame(t += 0.01, s, &f);
    benchmark::DoNotOptimize(f);
  }
  st.counters["patches"] = skin.mesh->num_patches();
}
BENCHMARK(BM_SensorModelFullFrameWith22Pac);

void BM_ForceEstimate(benchmark::State& st) {
  ForceEstimatorConfig c;
  c.calibration.S = Eigen::Vector3d(0.0026, 0.0094, 0.0026);
  c.tare_frames = 1;
  ForceEstimator est(c);
  BioTacFrame f;
  f.electrodes.fill(3300);
  f.pdc = 850;
  est.Update(f);
  for (int i = 6; i < 10; ++i) f.electrodes[i] = 3000;
  for (auto _ : st) {
    f.electrodes[6] ^= 1;  // keep the input changing
    benchmark::DoNotOptimize(est.Update(f));
  }
}
BENCHMARK(BM_ForceEstimate);

}  // namespace
}  // namespace palpate

BENCHMARK_MAIN();
