#include "systems/sensors/biotac_sensor.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "systems/framework/compiled_model.h"
#include "systems/framework/diagram_builder.h"
#include "systems/sensors/biotac_geometry.h"
#include "systems/sensors/force_estimator_system.h"
#include "tests/sensors/synthetic_skin.h"
#include "tests/support/alloc_counter.h"

namespace palpate {
namespace {

// Steps a context by hand the way the Simulator does for a diagram without continuous state: at t (Step(k): k / 2200
// s) run every periodic update whose t_k = offset + n period equals t, all together.
class ManualStepper {
 public:
  explicit ManualStepper(Context* context) : context_(context) {
    const CompiledModel& m = context->model();
    for (const EventRef& r : m.periodic_events) {
      const EventDeclaration& ev = m.leaves[r.leaf].system->events()[r.event];
      refs_.push_back(r);
      periods_.push_back(ev.period);
    }
    due_.reserve(refs_.size());
  }
  void Step(std::int64_t k) { StepAt(static_cast<double>(k) / 2200.0); }
  void StepAt(double t) {
    due_.clear();
    for (std::size_t i = 0; i < refs_.size(); ++i) {
      const double n = std::round(t / periods_[i]);
      if (std::abs(n * periods_[i] - t) < 1e-9) due_.push_back(refs_[i]);
    }
    context_->SetTime(t);
    if (!due_.empty()) context_->RunUpdates(due_.data(), static_cast<int>(due_.size()));
  }

 private:
  Context* context_;
  std::vector<EventRef> refs_, due_;
  std::vector<double> periods_;
};

struct Rig {
  test::SyntheticSkin skin = test::MakeSyntheticSkin();
  std::unique_ptr<Diagram> diagram;
  BioTacSensor* sensor = nullptr;
  std::unique_ptr<Context> context;
  int skin_in = -1, frame_out = -1, force_B_out = -1, force_P_out = -1;

  Rig() {
    DiagramBuilder builder;
    BioTacSensorModelConfig model;
    model.seed = 3;
    sensor = &builder.AddSystem<BioTacSensor>("biotac", model, skin.mesh);
    ForceEstimatorConfig est;
    est.calibration.S = Eigen::Vector3d(0.0026, 0.0094, 0.0026);
    est.tare_frames = 20;
    auto& estimator = builder.AddSystem<ForceEstimatorSystem>("force", est);
    builder.Connect(sensor->frame(), estimator.frame());
    skin_in = builder.ExportInput(sensor->skin_state(), "skin_state");
    frame_out = builder.ExportOutput(sensor->frame(), "frame");
    force_B_out = builder.ExportOutput(estimator.force_B(), "force_B");
    force_P_out = builder.ExportOutput(estimator.force_P(), "force_P");
    diagram = builder.Build("sensing");
    context = diagram->CreateDefaultContext();
  }
};

TEST(BioTacSensorTest, FramesAt100HzWith22PacSamplesAndForcesAfterTheTare) {
  Rig rig;
  SkinState skin = test::RestingState(rig.skin);
  rig.context->FixInputPort(rig.skin_in, skin);
  ManualStepper stepper(rig.context.get());

  // 0.5 s at rest: frames every 10 ms, sequence counting up, forces zero until tared and then near zero.
  std::int64_t k = 0;
  for (; k < 1100; ++k) {
    stepper.Step(k);
    if (k % 22 == 0) {
      const BioTacFrame& f = rig.context->EvalOutput<BioTacFrame>(rig.frame_out);
      EXPECT_EQ(f.sequence, static_cast<std::uint32_t>(k / 22));
      EXPECT_NEAR(f.t, k / 2200.0, 1e-12);
    }
  }
  EXPECT_LT(Eigen::Vector3d(rig.context->EvalVectorOutput(rig.force_B_out)).norm(), 0.1);

  // Press the facet and raise the fluid pressure: counts fall, PDC rises, the estimator reads a push along +z_P.
  for (int j : rig.skin.facet) {
    skin.compression[j] = 0.6e-3;
    skin.contact_pressure[j] = 40e3;
  }
  skin.fluid_pressure = 8e3;
  rig.context->FixInputPort(rig.skin_in, skin);
  // PAC samples between two frames see the pressure step: the first frame after it shows it in PAC.
  for (; k <= 1122; ++k) stepper.Step(k);
  const BioTacFrame& f = rig.context->EvalOutput<BioTacFrame>(rig.frame_out);
  const BioTacSensorModel& m = rig.context->get_mutable_abstract_state<BioTacSensor::SensorState>(*rig.sensor, 0).model;
  // 0.6 mm of the 1 mm gap (about 1.7 N on a plate): tens of counts, as the recordings show at 1-2 N.
  EXPECT_LT(f.E(8), m.electrode_rest()[BioTacGeometry::Index(8)] - 40);
  EXPECT_GT(f.pdc, m.pdc_rest() + 300);
  int pac_low = 0;
  for (auto v : f.pac) pac_low += v < m.pac_rest() - 100;
  EXPECT_GT(pac_low, 0);
  const Eigen::Vector3d F_P = rig.context->EvalVectorOutput(rig.force_P_out);
  const Eigen::Vector3d F_B = rig.context->EvalVectorOutput(rig.force_B_out);
  EXPECT_GT(F_P.z(), 0.5);
  EXPECT_LT(std::abs(F_P.x()), 0.1 * F_P.z());
  EXPECT_TRUE(F_P.isApprox(BioTacGeometry::R_BP().transpose() * F_B, 1e-12));
}

TEST(BioTacSensorTest, StepsAllocateNothing) {
  Rig rig;
  SkinState skin = test::RestingState(rig.skin);
  for (int j : rig.skin.facet) skin.compression[j] = 0.3e-3;
  rig.context->FixInputPort(rig.skin_in, skin);
  ManualStepper stepper(rig.context.get());
  for (std::int64_t k = 0; k < 100; ++k) stepper.Step(k);  // warm up (first evaluation of every output)
  rig.context->EvalVectorOutput(rig.force_B_out);
  test::AllocationCounter counter;
  for (std::int64_t k = 100; k < 1200; ++k) {
    stepper.Step(k);
    rig.context->EvalVectorOutput(rig.force_B_out);
    rig.context->EvalVectorOutput(rig.force_P_out);
  }
  EXPECT_EQ(counter.count(), 0);
}

// The same with pressure knots (the default of every simulated press): 500 Hz updates that read the pressure and
// its rate, and at each frame interpolate the 22 PAC samples.
TEST(BioTacSensorTest, StepsWithPressureKnotsAllocateNothing) {
  const test::SyntheticSkin synthetic = test::MakeSyntheticSkin();
  DiagramBuilder builder;
  auto& sensor = builder.AddSystem<BioTacSensor>("biotac", BioTacSensorModelConfig{}, synthetic.mesh, true, 500.0);
  const int skin_in = builder.ExportInput(sensor.skin_state(), "skin_state");
  const int p_in = builder.ExportInput(sensor.fluid_pressure(), "fluid_pressure");
  const int dp_in = builder.ExportInput(sensor.fluid_pressure_rate(), "fluid_pressure_rate");
  const int frame_out = builder.ExportOutput(sensor.frame(), "frame");
  auto diagram = builder.Build("sensing");
  auto context = diagram->CreateDefaultContext();
  context->FixInputPort(skin_in, test::RestingState(synthetic));
  Eigen::VectorXd v(1);
  v[0] = 5000.0;  // Pa
  context->FixInputPort(p_in, v);
  v[0] = 2e4;  // Pa/s
  context->FixInputPort(dp_in, v);
  ManualStepper stepper(context.get());
  for (int n = 0; n < 100; ++n) stepper.StepAt(n / 500.0);  // warm up
  context->EvalOutput<BioTacFrame>(frame_out);
  test::AllocationCounter counter;
  std::uint64_t pac = 0;
  for (int n = 100; n < 1100; ++n) {
    stepper.StepAt(n / 500.0);
    pac += context->EvalOutput<BioTacFrame>(frame_out).pac[0];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(pac, 0u);  // frames were made
}

// Pressure knots: a sensor that reads the fluid pressure and its rate at 500 Hz and interpolates its 2200 Hz PAC
// samples against one that reads the pressure at every sample, both of the same seed (the same noise), on a
// pressure ramp with a 150 Hz oscillation (the arm's drive modes are near it). Events run in time order at the union
// of both sensors' instants, as the Simulator runs them.
TEST(BioTacSensorTest, PressureKnotsReproduceThePacSamples) {
  const test::SyntheticSkin synthetic = test::MakeSyntheticSkin();
  const double A = 200.0, w = 2 * 3.14159265358979 * 150.0;  // Pa, rad/s
  auto P = [&](double t) { return 2000.0 + 3e4 * t + A * std::sin(w * t); };
  auto dP = [&](double t) { return 3e4 + A * w * std::cos(w * t); };
  struct Run {
    std::unique_ptr<Diagram> diagram;
    std::unique_ptr<Context> context;
    std::unique_ptr<ManualStepper> stepper;
    int skin_in = -1, p_in = -1, dp_in = -1, frame_out = -1;
  };
  auto make = [&](double knot_rate) {
    Run r;
    DiagramBuilder builder;
    BioTacSensorModelConfig model;
    model.seed = 5;
    auto& sensor = builder.AddSystem<BioTacSensor>("biotac", model, synthetic.mesh, true, knot_rate);
    r.skin_in = builder.ExportInput(sensor.skin_state(), "skin_state");
    r.p_in = builder.ExportInput(sensor.fluid_pressure(), "fluid_pressure");
    if (knot_rate > 0) r.dp_in = builder.ExportInput(sensor.fluid_pressure_rate(), "fluid_pressure_rate");
    r.frame_out = builder.ExportOutput(sensor.frame(), "frame");
    r.diagram = builder.Build("sensing");
    r.context = r.diagram->CreateDefaultContext();
    r.context->FixInputPort(r.skin_in, test::RestingState(synthetic));
    r.stepper = std::make_unique<ManualStepper>(r.context.get());
    return r;
  };
  // Runs every periodic event of `r` due at t with the pressure p and its rate dp on the inputs.
  auto step = [](Run& r, double t, bool with_rate, double p, double dp) {
    Eigen::VectorXd v(1);
    v[0] = p;
    r.context->FixInputPort(r.p_in, v);
    if (with_rate) {
      v[0] = dp;
      r.context->FixInputPort(r.dp_in, v);
    }
    r.stepper->StepAt(t);
  };
  Run direct = make(0.0), knots = make(500.0), no_rate = make(500.0);
  EXPECT_THROW(BioTacSensor(BioTacSensorModelConfig{}, synthetic.mesh, true, 450.0), std::invalid_argument);
  EXPECT_THROW(BioTacSensor(BioTacSensorModelConfig{}, synthetic.mesh, false, 500.0), std::invalid_argument);
  // The instants: k / 2200 and n / 500 s, merged.
  std::vector<double> times;
  for (int k = 0; k <= 2200; ++k) times.push_back(k / 2200.0);
  for (int n = 0; n <= 500; ++n) times.push_back(n / 500.0);
  std::sort(times.begin(), times.end());
  double worst = 0.0, worst_no_rate = 0.0, sum = 0.0;
  int compared = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    if (i > 0 && t - times[i - 1] < 1e-12) continue;
    step(direct, t, false, P(t), dP(t));
    step(knots, t, true, P(t), dP(t));
    step(no_rate, t, true, P(t), 0.0);  // knots with a wrong (zero) rate: the interpolant needs the rate
    if (std::abs(std::round(t * 100) - t * 100) > 1e-9 || t < 0.05) continue;  // at frames, after the filters settle
    const BioTacFrame& a = direct.context->EvalOutput<BioTacFrame>(direct.frame_out);
    const BioTacFrame& b = knots.context->EvalOutput<BioTacFrame>(knots.frame_out);
    const BioTacFrame& c = no_rate.context->EvalOutput<BioTacFrame>(no_rate.frame_out);
    ASSERT_EQ(a.sequence, b.sequence);
    EXPECT_EQ(a.pdc, b.pdc);
    for (int j = 0; j < BioTacFrame::kPacPerFrame; ++j) {
      const double d = std::abs(double(a.pac[j]) - double(b.pac[j]));
      worst = std::max(worst, d);
      worst_no_rate = std::max(worst_no_rate, std::abs(double(a.pac[j]) - double(c.pac[j])));
      sum += d;
      ++compared;
    }
  }
  const double amplitude_counts = 2.7 * A;  // pac_counts_per_pa times the oscillation, before the filters
  std::printf(
      "PAC counts: oscillation %.0f, knots differ by at most %.0f (mean %.2f), knots without the rate by %.0f\n",
      amplitude_counts, worst, sum / compared, worst_no_rate);
  EXPECT_GT(compared, 2000);
  EXPECT_LE(worst, 0.05 * amplitude_counts);
  EXPECT_GT(worst_no_rate, 3 * worst);
}

TEST(BioTacSensorTest, PortsAreTyped) {
  BioTacSensor sensor;
  EXPECT_EQ(sensor.skin_state().description().type_name, TypeName<SkinState>());
  EXPECT_EQ(sensor.frame().description().type_name, TypeName<BioTacFrame>());
  BioTacSensorModelConfig bad;
  bad.pac_rate_hz = 1000;
  bad.pac_lowpass_hz = 400;
  EXPECT_THROW(BioTacSensor s(bad), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
