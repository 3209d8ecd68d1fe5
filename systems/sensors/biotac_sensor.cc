#include "systems/sensors/biotac_sensor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {
namespace {

// The cubic Hermite interpolant at t of the values p0, p1 and slopes dp0, dp1 at t0 < t1.
double CubicHermite(double t0, double p0, double dp0, double t1, double p1, double dp1, double t) {
  const double h = t1 - t0, u = (t - t0) / h, u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * h * dp0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * h * dp1;
}

}  // namespace

bool BioTacSensor::IsValidKnotRate(double rate_hz) {
  const double per_frame = rate_hz / 100.0;
  const long k = std::lround(per_frame);
  return std::abs(per_frame - static_cast<double>(k)) < 1e-9 && k >= 1 && k <= kMaxKnotsPerFrame;
}

BioTacSensor::BioTacSensor(const BioTacSensorModelConfig& config, std::shared_ptr<const SkinMesh> mesh,
                           bool fluid_pressure_input, double pressure_knot_rate_hz)
    : config_(config) {
  SensorState initial{BioTacSensorModel(config, std::move(mesh)), BioTacFrame{}, 0, SkinState{}};
  const BioTacSensorModel& m = initial.model;
  for (int i = 0; i < BioTacFrame::kNumElectrodes; ++i) {
    initial.frame.electrodes[i] = static_cast<std::uint16_t>(std::lround(m.electrode_rest()[i]));
  }
  initial.frame.pdc = static_cast<std::uint16_t>(std::lround(m.pdc_rest()));
  initial.frame.pac.fill(static_cast<std::uint16_t>(std::lround(m.pac_rest())));
  initial.frame.tdc = static_cast<std::uint16_t>(std::lround(m.tdc_rest()));
  initial.frame.tac = static_cast<std::uint16_t>(std::lround(m.tac_rest()));

  // 22 PAC samples per 100 Hz frame: the frame tick is every 22nd PAC tick.
  const double pac_period = 1.0 / config.pac_rate_hz;
  const double per_frame = config.pac_rate_hz / 100.0;
  if (std::abs(per_frame - BioTacFrame::kPacPerFrame) > 1e-9) {
    throw std::invalid_argument(fmt::format("BioTacSensor: pac_rate_hz = {} must be {} x the 100 Hz frame rate ({} Hz)",
                                            config.pac_rate_hz, BioTacFrame::kPacPerFrame,
                                            100 * BioTacFrame::kPacPerFrame));
  }

  skin_port_ = DeclareAbstractInputPort<SkinState>("skin_state");
  if (fluid_pressure_input) pressure_port_ = DeclareVectorInputPort("fluid_pressure", 1);
  state_ = DeclareAbstractState(std::move(initial));
  if (pressure_knot_rate_hz != 0.0) {
    const int k = static_cast<int>(std::lround(pressure_knot_rate_hz / 100.0));
    if (!fluid_pressure_input || !IsValidKnotRate(pressure_knot_rate_hz)) {
      throw std::invalid_argument(fmt::format(
          "BioTacSensor: pressure_knot_rate_hz = {} must be 0 or a multiple of the 100 Hz frame rate up to {} Hz, "
          "and needs fluid_pressure_input",
          pressure_knot_rate_hz, 100 * kMaxKnotsPerFrame));
    }
    pressure_rate_port_ = DeclareVectorInputPort("fluid_pressure_rate", 1);
    const double pac_dt = pac_period;
    const double knot_rate = pressure_knot_rate_hz;
    DeclarePeriodicDiscreteUpdate(
        1.0 / knot_rate, 0.0, [this, k, pac_dt, knot_rate](const LeafContext& c, State& next) {
          SensorState& s = next.abstract(state_);
          const double t = c.time();
          const double P = EvalVectorInput(c, pressure_port_)[0], dP = EvalVectorInput(c, pressure_rate_port_)[0];
          s.knot_t[s.knots] = t;
          s.knot_p[s.knots] = P;
          s.knot_dp[s.knots] = dP;
          ++s.knots;
          if (s.tick == 0) {  // the first frame, at t = 0: one PAC sample
            s.pressure_only.fluid_pressure = P;
            s.model.SamplePressure(t, s.pressure_only);
          } else if (s.knots == k + 1) {
            // The 22 samples after the last frame's instant, by cubic Hermite interpolation on the knots.
            const double t0 = s.knot_t[0];
            for (int i = 1; i <= BioTacFrame::kPacPerFrame; ++i) {
              const double ti = t0 + i * pac_dt;
              const int j = std::clamp(static_cast<int>((ti - t0) * knot_rate), 0, k - 1);
              s.pressure_only.fluid_pressure = CubicHermite(s.knot_t[j], s.knot_p[j], s.knot_dp[j], s.knot_t[j + 1],
                                                            s.knot_p[j + 1], s.knot_dp[j + 1], ti);
              s.model.SamplePressure(ti, s.pressure_only);
            }
          } else {
            return;  // a knot between frames
          }
          s.model.MakeFrame(t, EvalInput(c, skin_port_), &s.frame);
          s.tick += s.tick == 0 ? 1 : BioTacFrame::kPacPerFrame;
          s.knot_t[0] = t;
          s.knot_p[0] = P;
          s.knot_dp[0] = dP;
          s.knots = 1;
        });
  } else {
    DeclarePeriodicDiscreteUpdate(pac_period, 0.0, [this](const LeafContext& c, State& next) {
      SensorState& s = next.abstract(state_);
      const bool frame_due = s.tick % BioTacFrame::kPacPerFrame == 0;
      if (pressure_port_.index >= 0) {
        s.pressure_only.fluid_pressure = EvalVectorInput(c, pressure_port_)[0];
        s.model.SamplePressure(c.time(), s.pressure_only);
        if (frame_due) s.model.MakeFrame(c.time(), EvalInput(c, skin_port_), &s.frame);
      } else {
        const SkinState& skin = EvalInput(c, skin_port_);
        s.model.SamplePressure(c.time(), skin);
        if (frame_due) s.model.MakeFrame(c.time(), skin, &s.frame);
      }
      ++s.tick;
    });
  }
  frame_port_ = DeclareAbstractOutputPort<BioTacFrame>(
      "frame", BioTacFrame{}, [this](const LeafContext& c, BioTacFrame* out) { *out = c.abstract_state(state_).frame; },
      Dependencies::StateOnly());
}

const VectorInputPort& BioTacSensor::fluid_pressure_rate_port() const {
  if (pressure_rate_port_.index < 0)
    throw std::logic_error(
        "BioTacSensor: this block has no fluid_pressure_rate input (construct it with pressure_knot_rate_hz > 0)");
  return pressure_rate_port_;
}

const VectorInputPort& BioTacSensor::fluid_pressure_port() const {
  if (pressure_port_.index < 0)
    throw std::logic_error(
        "BioTacSensor: this block has no fluid_pressure input (construct it with fluid_pressure_input = true)");
  return pressure_port_;
}

}  // namespace palpate
