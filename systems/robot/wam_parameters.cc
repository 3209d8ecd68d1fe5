#include "systems/robot/wam_parameters.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace palpate {
namespace {

Eigen::Matrix3d Sym(double xx, double yy, double zz, double xy, double xz, double yz) {
  Eigen::Matrix3d I;
  I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return I;
}

RigidBodyParameters Body(double m, double cx, double cy, double cz, const Eigen::Matrix3d& I) {
  RigidBodyParameters b;
  b.mass = m;
  b.p_com = Eigen::Vector3d(cx, cy, cz);
  b.I_com = I;
  return b;
}

// A uniform solid cylinder along x (length L, radius r) centred at x = cx: an approximation of the finger links
// and the BioTac, whose CAD inertias are not published.
RigidBodyParameters RodAlongX(double m, double L, double r, double cx) {
  const double axial = 0.5 * m * r * r;
  const double transverse = m * (3.0 * r * r + L * L) / 12.0;
  return Body(m, cx, 0.0, 0.0, Sym(axial, transverse, transverse, 0.0, 0.0, 0.0));
}

// Craig's modified DH: T(i-1,i) = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i).
Eigen::Isometry3d ModifiedDh(double a, double alpha, double d, double theta) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  X.translate(Eigen::Vector3d(a, 0, 0));
  X.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  X.translate(Eigen::Vector3d(0, 0, d));
  return X;
}

void CheckFinger(const FingerConfig& f) {
  if (f.finger < 1 || f.finger > 3) {
    throw std::invalid_argument("WamConfig.finger.finger = " + std::to_string(f.finger) +
                                " (systems/robot/wam_parameters.cc): must be 1, 2 or 3 (BH8-280 F1, F2, F3)");
  }
}

// Palm-frame poses of the finger's frames 2 (inner link) and 3 (distal link), bh280_kinematics.csv row
// "finger DH convention": r = [-1, 1, 0], j = [1, 1, -1] for F1, F2, F3.
void FingerFrames(const FingerConfig& f, Eigen::Isometry3d* X_H2, Eigen::Isometry3d* X_H3) {
  CheckFinger(f);
  const double r = (f.finger == 1) ? -1.0 : (f.finger == 2 ? 1.0 : 0.0);
  const double j = (f.finger == 3) ? -1.0 : 1.0;
  const Eigen::Isometry3d X_H1 = ModifiedDh(r * f.Aw, 0.0, f.Dw, r * f.spread - M_PI / 2 * j);
  *X_H2 = X_H1 * ModifiedDh(f.A1, M_PI / 2, 0.0, f.inner_angle + f.phi2);
  *X_H3 = *X_H2 * ModifiedDh(f.A2, 0.0, 0.0, f.distal_angle + f.phi3);
}

}  // namespace

double CableStiffnessRule(double continuous_torque) { return continuous_torque * continuous_torque; }

double CableSlackRule(double slack_fraction, double continuous_torque) { return slack_fraction * continuous_torque; }

CableLaw CableLawOf(const WamConfig& config, int j) {
  return {config.cable_stiffness[j], config.cable_soft_stiffness[j], config.cable_slack_torque[j],
          config.cable_seat_torque[j]};
}

namespace {

bool IsLinear(const CableLaw& law) { return !(law.slack_torque > 0.0) || law.k_lo == law.k_hi; }

// The slack's travel delta0.
double SlackTravel(const CableLaw& law) { return law.slack_torque * (1.0 / law.k_lo - 1.0 / law.k_hi); }

// h(t), the stretch beyond d_s at a torque t beyond tau_s, and its slope dh/dt.
double Stretch(const CableLaw& law, double t) {
  return t / law.k_hi + SlackTravel(law) * std::tanh(t / law.slack_torque);
}
double Compliance(const CableLaw& law, double t) {
  const double th = std::tanh(t / law.slack_torque);
  return 1.0 / law.k_hi + SlackTravel(law) / law.slack_torque * (1.0 - th * th);
}

// t with h(t) = e. h is odd and concave for t > 0, so Newton from below converges monotonically; both starts are
// below the root: |e| k_lo (h(t) <= t / k_lo) and k_hi (|e| - delta0) (h(t) <= t / k_hi + delta0).
double TorqueBeyondSeat(const CableLaw& law, double e) {
  const double target = std::abs(e);
  double t = std::max(target * law.k_lo, law.k_hi * (target - SlackTravel(law)));
  for (int it = 0; it < 100; ++it) {
    const double step = (target - Stretch(law, t)) / Compliance(law, t);
    t += step;
    if (!(std::abs(step) > 1e-15 * (t + law.slack_torque))) break;
  }
  return e < 0.0 ? -t : t;
}

// d_s, the stretch at the seat: the stiff cable's tau_s / k_hi plus the slack the load took up on its way from zero
// to tau_s, so that the law carries no torque at zero stretch and gravity's sag includes the slack.
double SeatStretch(const CableLaw& law) {
  return law.seat / law.k_hi + SlackTravel(law) * std::tanh(law.seat / law.slack_torque);
}

// ln cosh(x) = |x| + ln(1 + exp(-2|x|)) - ln 2, which neither overflows nor loses digits at large |x|.
double LogCosh(double x) {
  const double a = std::abs(x);
  return a + std::log1p(std::exp(-2.0 * a)) - std::log(2.0);
}

// The complementary energy of h, the integral of h from 0 to t.
double StretchIntegral(const CableLaw& law, double t) {
  return 0.5 * t * t / law.k_hi + SlackTravel(law) * law.slack_torque * LogCosh(t / law.slack_torque);
}

}  // namespace

double CableSpringTorque(const CableLaw& law, double stretch) {
  if (IsLinear(law)) return law.k_hi * stretch;
  return law.seat + TorqueBeyondSeat(law, stretch - SeatStretch(law));
}

double CableTangentStiffnessAtTorque(const CableLaw& law, double torque) {
  if (IsLinear(law)) return law.k_hi;
  return 1.0 / Compliance(law, torque - law.seat);
}

double CableTangentStiffness(const CableLaw& law, double stretch) {
  return CableTangentStiffnessAtTorque(law, CableSpringTorque(law, stretch));
}

double CableSpringEnergy(const CableLaw& law, double stretch) {
  if (IsLinear(law)) return 0.5 * law.k_hi * stretch * stretch;
  // E(d) = integral of tau dd from 0 to d = [tau d]_0^d - integral of d dtau over tau(0)..tau(d), with
  // d(tau) = d_s + h(tau - tau_s).
  const double d_s = SeatStretch(law);
  const double t1 = TorqueBeyondSeat(law, stretch - d_s), t0 = TorqueBeyondSeat(law, -d_s);
  const double tau1 = law.seat + t1, tau0 = law.seat + t0;
  return tau1 * stretch - (d_s * (tau1 - tau0) + StretchIntegral(law, t1) - StretchIntegral(law, t0));
}

double CableStretchForTorque(const CableLaw& law, double torque) {
  if (IsLinear(law)) return torque / law.k_hi;
  return SeatStretch(law) + Stretch(law, torque - law.seat);
}

void CheckCableLaws(const WamConfig& config, const std::string& where) {
  for (int j = 0; j < 7; ++j) {
    const double k_hi = config.cable_stiffness[j], k_lo = config.cable_soft_stiffness[j];
    const double d0 = config.cable_slack_torque[j];
    const double seat = config.cable_seat_torque[j];
    if (!(std::isfinite(k_hi) && k_hi > 0.0) || !(std::isfinite(k_lo) && k_lo > 0.0 && k_lo <= k_hi) ||
        !(std::isfinite(d0) && d0 >= 0.0) || !std::isfinite(seat)) {
      throw std::invalid_argument(where + ": the cable drive of joint " + std::to_string(j + 1) +
                                  " needs 0 < cable_soft_stiffness <= cable_stiffness, cable_slack_torque >= 0 and a "
                                  "finite cable_seat_torque (got " +
                                  std::to_string(k_lo) + ", " + std::to_string(k_hi) + " N m/rad, " +
                                  std::to_string(d0) + ", " + std::to_string(seat) + " N m)");
    }
  }
}

WamConfig WithSoftSeatCableDrives(WamConfig config) {
  // Fitted by FitCableDrive (plant/cable_drive_fit.h, docs/contact-drive.md): k_hi,j = s CableStiffnessRule(tau_cont,j),
  // k_lo,j = r k_hi,j, tau0,j = CableSlackRule(b, tau_cont,j); r is chosen, s and b are fitted so that, in the
  // pressing pose with the drives locked at the angles that hold the arm against gravity, the facet deflects
  // kCableFitDeflectionLow at kCableFitForceLow and kCableFitDeflectionHigh at kCableFitForceHigh.
  // The seat torques are the gravity torques in WamPressingPose() (DhRobotModel; cable_drive_fit_test checks them).
  config.cable_seat_torque = kCableSeatTorque;
  for (int j = 0; j < 7; ++j) {
    config.cable_stiffness[j] = kCableScale * CableStiffnessRule(config.continuous_torque[j]);
    config.cable_soft_stiffness[j] = kCableSoftRatio * config.cable_stiffness[j];
    config.cable_slack_torque[j] = CableSlackRule(kCableSlackFraction, config.continuous_torque[j]);
  }
  return config;
}

WamConfig DefaultWamConfig() {
  WamConfig c;
  // wam7_kinematics.csv rows 1-7 (libbarrett config/wam7w.conf kinematics.moving); d7 = 0.0609 (libbarrett; the
  // manual says 0.060).
  c.dh = {{{0.0, -M_PI / 2, 0.0},
           {0.0, M_PI / 2, 0.0},
           {0.045, -M_PI / 2, 0.55},
           {-0.045, M_PI / 2, 0.0},
           {0.0, -M_PI / 2, 0.3},
           {0.0, M_PI / 2, 0.0},
           {0.0, 0.0, 0.0609}}};
  // wam7_kinematics.csv q_min_rad / q_max_rad (manual Table 6, libbarrett autotension.conf jp_stop_*).
  c.q_min = {-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0};
  c.q_max = {2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0};
  // wam7_kinematics.csv urdf_jhu_velocity_rad_s (jhu-lcsr/barrett_model components.urdf.xacro).
  c.velocity_limit = {2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0};
  // wam7_inertia.csv rows libbarrett_wam7w_tensor (libbarrett wam7w.conf, off-diagonals negated from the printed
  // SolidWorks products of inertia into tensor elements): mass, COM and inertia about the COM in DH frame i.
  // Sym(xx, yy, zz, xy, xz, yz).
  c.links[0] = Body(10.7677, -0.00443, 0.12189, -0.00066,
                    Sym(0.13488033, 0.11328369, 0.0904633, 0.00213041, 0.00012485, -0.00068555));
  c.links[1] = Body(3.8749, -0.00237, 0.03106, 0.01542,
                    Sym(0.02140958, 0.01377875, 0.01558906, -0.00027172, -2.461e-05, 0.0018192));
  c.links[2] =
      Body(1.8023, -0.03826, 0.20751, 3e-05, Sym(0.05911077, 0.0032455, 0.05927043, 0.00249612, -7.38e-06, 1.767e-05));
  c.links[3] = Body(2.17266212, 0.00553408, 6.822e-05, 0.11927695,
                    Sym(0.01067491, 0.01058659, 0.00282036, -4.503e-05, 0.00135557, 0.00011002));
  c.links[4] = Body(0.35655692, 5.483e-05, 0.02886286, 0.00148493,
                    Sym(0.00037112, 0.00019434, 0.00038209, 8e-08, 3e-08, 1.613e-05));
  c.links[5] = Body(0.40915886, -5.923e-05, -0.01686123, 0.02419052,
                    Sym(0.00054889, 0.00023846, 0.00045133, -1.9e-07, 1e-07, 4.43e-05));
  c.links[6] =
      Body(0.0754827, 0.00014836, 7.252e-05, -0.00335185, Sym(3.911e-05, 3.877e-05, 7.614e-05, -1.9e-07, 0.0, 0.0));
  // README convention 4 / wam7_transmission.csv AC02_reflected_inertia_at_output (Barrett AC-02 inertial specs).
  c.reflected_inertia = {0.205, 0.094, 0.094, 0.0346, 0.0016, 0.0016, 0.0003};
  // wam7_friction_identified_sousa2014.csv fv / fc (Sousa & Cortesao IJRR 2014, cdsousa/wam7_dyn_ident cell 164).
  c.viscous_friction = {1.648, 2.364, 0.8111, 0.6005, 0.1387, 0.1344, 0.05625};
  c.coulomb_friction = {1.605, 0.5332, 0.3718, 0.6417, 0.03627, 0.07144, 0.01253};
  // wam7_transmission.csv derived_max_continuous_joint_torque_Nm (motor continuous torque x ratios).
  c.continuous_torque = {62.6, 84.2, 50.1, 26.8, 6.9, 6.9, 1.36};
  // wam7_control_libbarrett.csv joint_position_control.kp / kd (libbarrett config/wam7w.conf).
  c.kp = {900, 2500, 600, 500, 50, 50, 8};
  c.kd = {10, 20, 5, 2, 0.5, 0.5, 0.05};
  // Linear drives, fitted by FitCableStiffness (plant/cable_drive_fit.h): k_j = s CableStiffnessRule(tau_cont,j), s
  // chosen so the facet deflects 13.5 mm under 10 N along its normal in the pressing pose with the drives locked.
  for (int j = 0; j < 7; ++j) {
    c.cable_stiffness[j] = kCableLinearScale * CableStiffnessRule(c.continuous_torque[j]);
    c.cable_soft_stiffness[j] = c.cable_stiffness[j];
    c.cable_slack_torque[j] = 0.0;
    c.cable_seat_torque[j] = 0.0;
  }

  // BH8-280 palm: wam7_inertia.csv row BH8-280_palm_with_palm_pad_tensor (Barrett wiki Hand/280/MassByJoint,
  // 0.60858 kg, in Barrett's hand-base frame, which is our H). The measured hand base is 0.664 kg and each finger
  // 0.179 kg (row BH8-280_whole_hand_note, 1.201 kg in all): the palm row is scaled to 0.664 kg (same COM,
  // inertia scaled), and the two fingers that are not modelled are added as point masses at their inner-link
  // joints, together with the modelled finger's spread knuckle (its 179 g split in the proportions of the jhu
  // URDF's prox/med/dist links 0.14109/0.062139/0.041377 kg).
  const double finger_mass = 0.179;
  const double jhu_sum = 0.14109 + 0.062139 + 0.041377;
  c.finger.inner_link_mass = finger_mass * 0.062139 / jhu_sum;
  c.finger.distal_link_mass = finger_mass * 0.041377 / jhu_sum;
  const double knuckle_mass = finger_mass - c.finger.inner_link_mass - c.finger.distal_link_mass;
  const double base_scale = 0.664 / 0.60858;
  RigidBodyParameters palm =
      Body(0.664, 5.0019e-05, -0.0044561, 0.037268,
           base_scale * Sym(0.0006986, 0.00050354, 0.00062253, -2.7577e-07, 7.8138e-07, 6.44e-05));
  std::vector<WeldedBody> extra;
  for (int k = 1; k <= 3; ++k) {
    FingerConfig fk = c.finger;
    fk.finger = k;
    fk.spread = 0.0;
    Eigen::Isometry3d X_H2, X_H3;
    FingerFrames(fk, &X_H2, &X_H3);
    WeldedBody point;
    point.name = "finger" + std::to_string(k) + "_lumped";
    point.X_LB = Eigen::Isometry3d::Identity();
    point.X_LB.translation() = X_H2.translation();
    point.inertia.mass = (k == c.finger.finger) ? knuckle_mass : finger_mass;
    extra.push_back(point);
  }
  c.palm = CombineBodies(palm, extra);
  return c;
}

Eigen::Isometry3d FingerDistalPose(const FingerConfig& f) {
  Eigen::Isometry3d X_H2, X_H3;
  FingerFrames(f, &X_H2, &X_H3);
  return X_H3;
}

Eigen::Isometry3d FingerTipInDistal(const FingerConfig& f) {
  // bh280_kinematics.csv row4 (tip): a = A3, alpha = -pi/2, d = D3, theta = 0.
  return ModifiedDh(f.A3, -M_PI / 2, f.D3, 0.0);
}

Eigen::Isometry3d BioTacInDistal(const WamConfig& c) {
  // +x_B continues the distal link (x_D); the pad (-z_B) faces the finger's grasping side, +y_D (the side the tip
  // offset D3 points to, and the side that faces the palm when the finger closes); hence z_B = -y_D, y_B = z_D.
  // The BioTac's centre line lies on the link axis; its proximal end (about 21 mm behind the tip-hemisphere
  // centre: 28 mm skin length minus the 5.08 + 1.6 mm tip) meets the end of the 50 mm distal link when
  // offset_along_link = 20 mm. Chosen: no public drawing of a BioTac on a BH8-280 was found.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = Eigen::Vector3d::UnitZ();
  R.col(2) = -Eigen::Vector3d::UnitY();
  X.linear() = R;
  X.translation() = Eigen::Vector3d(c.finger.A3 + c.biotac.offset_along_link, 0.0, 0.0);
  return X;
}

Eigen::Isometry3d FacetInBioTac(const WamConfig& c) {
  // docs/conventions.md, "The facet frame P": z_P = (0.5, 0, -0.866), y_P = (0.866, 0, 0.5), x_P = (0, 1, 0).
  const double s3 = std::sqrt(3.0) / 2.0;
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 1, 0);
  R.col(1) = Eigen::Vector3d(s3, 0, 0.5);
  R.col(2) = Eigen::Vector3d(0.5, 0, -s3);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = c.p_BP;
  return X;
}

std::vector<WeldedBody> WamToolBodies(const WamConfig& c) {
  std::vector<WeldedBody> bodies;
  if (!c.include_hand) return bodies;
  if (c.tool) return c.tool->bodies;
  Eigen::Isometry3d X_H2, X_H3;
  FingerFrames(c.finger, &X_H2, &X_H3);
  const double link_radius = 0.010;  // m, about the BH8-280 finger's half width
  bodies.push_back({"hand", c.X_7H, c.palm});
  bodies.push_back({"finger_inner", c.X_7H * X_H2,
                    RodAlongX(c.finger.inner_link_mass, c.finger.A2, link_radius, 0.5 * c.finger.A2)});
  bodies.push_back({"finger_distal", c.X_7H * X_H3,
                    RodAlongX(c.finger.distal_link_mass, c.finger.A3, link_radius, 0.5 * c.finger.A3)});
  // The BioTac as a uniform cylinder of the outer radius over its skin length, ending at the skin's tip.
  const double r_out = c.biotac.core_radius + c.biotac.skin_thickness;
  const double x_tip = r_out;
  bodies.push_back({"biotac", c.X_7H * X_H3 * BioTacInDistal(c),
                    RodAlongX(c.biotac.mass, c.biotac.length, r_out, x_tip - 0.5 * c.biotac.length)});
  return bodies;
}

std::vector<FixedFrame> WamToolFrames(const WamConfig& c) {
  std::vector<FixedFrame> frames;
  if (!c.include_hand) return frames;
  if (c.tool) {
    for (const ToolFrame& f : c.tool->frames) {
      if (f.body.empty()) {  // on link 7 itself
        frames.push_back({f.name, 7, f.X_BF});
        continue;
      }
      const WeldedBody* body = nullptr;
      for (const WeldedBody& b : c.tool->bodies)
        if (b.name == f.body) body = &b;
      if (!body)
        throw std::invalid_argument("WamConfig.tool: frame '" + f.name + "' is on body '" + f.body +
                                    "', which is not one of the tool's bodies");
      frames.push_back({f.name, 7, body->X_LB * f.X_BF});
    }
    return frames;
  }
  const Eigen::Isometry3d X_7D = c.X_7H * FingerDistalPose(c.finger);
  const Eigen::Isometry3d X_7B = X_7D * BioTacInDistal(c);
  frames.push_back({"hand", 7, c.X_7H});
  frames.push_back({"finger_tip", 7, X_7D * FingerTipInDistal(c.finger)});
  frames.push_back({"biotac", 7, X_7B});
  frames.push_back({"facet", 7, X_7B * FacetInBioTac(c)});
  return frames;
}

std::vector<ToolFrame> WamToolFramesOnBodies(const WamConfig& c) {
  if (!c.include_hand) return {};
  if (c.tool) return c.tool->frames;
  return {{"hand", "hand", Eigen::Isometry3d::Identity()},
          {"finger_tip", "finger_distal", FingerTipInDistal(c.finger)},
          {"biotac", "biotac", Eigen::Isometry3d::Identity()},
          {"facet", "biotac", FacetInBioTac(c)}};
}

RigidBodyParameters CombineBodies(const RigidBodyParameters& base, const std::vector<WeldedBody>& bodies) {
  double m = base.mass;
  Eigen::Vector3d mc = base.mass * base.p_com;
  for (const auto& b : bodies) {
    m += b.inertia.mass;
    mc += b.inertia.mass * (b.X_LB * b.inertia.p_com);
  }
  RigidBodyParameters out;
  out.mass = m;
  out.p_com = (m > 0.0) ? Eigen::Vector3d(mc / m) : Eigen::Vector3d::Zero();
  // Parallel-axis theorem to the combined COM, each body's tensor rotated into L.
  auto shifted = [&](double mi, const Eigen::Vector3d& c_L, const Eigen::Matrix3d& I_L) {
    const Eigen::Vector3d r = c_L - out.p_com;
    return Eigen::Matrix3d(I_L + mi * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  };
  out.I_com = shifted(base.mass, base.p_com, base.I_com);
  for (const auto& b : bodies) {
    const Eigen::Matrix3d R = b.X_LB.linear();
    out.I_com += shifted(b.inertia.mass, b.X_LB * b.inertia.p_com, R * b.inertia.I_com * R.transpose());
  }
  return out;
}

Eigen::Isometry3d WamPressingFacetPose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // x_P
  R.col(1) = Eigen::Vector3d(-1, 0, 0);  // y_P: toward the shoulder (the BioTac's tip points back at the arm)
  R.col(2) = Eigen::Vector3d(0, 0, -1);  // z_P: down
  X.linear() = R;
  X.translation() = Eigen::Vector3d(0.5, 0.0, -0.20);
  return X;
}

Eigen::Matrix<double, 7, 1> WamPressingPose() {
  Eigen::Matrix<double, 7, 1> q;
  // SolveInverseKinematics(DhRobotModel(DefaultWamConfig()), "facet", WamPressingFacetPose(), seed = the peer pose
  // (0, 0.5, 0, 2.1, 0, pi-2.6, 0), joint limits, null-space pull 0.3 toward (0, 0.8, 0, 1.6, 0, 0.8, 0)): pose error
  // < 1e-12. Elbow 1.48 rad and wrist pitch 0.80 rad keep it away from the elbow and wrist singularities; every
  // joint is at least 0.8 rad inside its limits. Re-run the IK (inverse_kinematics_test) if the tool changes.
  q << -0.179055539663, 1.176251131367, 0.380209666256, 1.477404415566, -0.493620731838, 0.801273854722,
      -1.162821363405;
  return q;
}

}  // namespace palpate
