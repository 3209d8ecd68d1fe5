#pragma once
// WamConfig: every number of the Barrett WAM 7-DOF + BH8-280 hand + BioTac fingertip that the plant and the
// controllers need, as C++ data with defaults (DefaultWamConfig()). The sources of each number are cited next to
// it in wam_parameters.cc (Barrett's manuals, libbarrett, published identifications, the BioTac's published dimensions).
// The same robot as a URDF:
// robots/wam7_bh280_biotac.urdf, read by LoadUrdfRobot (systems/robot/urdf_robot_description.h).
//
// Frames (monogram notation):
//   0 / W   the arm base (shoulder, where the J1/J2 axes meet); gravity along -z_W.
//   1..7    the standard-DH link frames, T(i-1,i) = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
//   H       "hand": the BH8-280 palm frame (Barrett's frame "W"), bolted to the J7 tool plate (= frame 7).
//   D       the distal-link frame of the one modelled finger (modified DH frame 3 of Barrett's finger table).
//   T       "finger_tip": the finger's tip frame (modified DH frame 4), fixed to the distal link.
//   B       "biotac": frame of electrodes.csv (origin at the tip-hemisphere centre, +x toward the tip, -z toward
//           the pad); +x_B continues the distal link, -z_B faces the finger's pad (grasping) side.
//   P       "facet": origin at the E7-E10 centroid, z_P the flat facet's outward normal (docs/conventions.md).

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace palpate {

/// One standard-DH row (theta = q, no offsets).
struct DhRow {
  double a = 0.0;
  double alpha = 0.0;
  double d = 0.0;
};

/// Mass properties of one rigid body: mass, centre of mass and inertia TENSOR about the centre of mass
/// (Ixy = -integral(xy dm)), both in the body's own frame.
struct RigidBodyParameters {
  double mass = 0.0;
  Eigen::Vector3d p_com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_com = Eigen::Matrix3d::Zero();
};

/// A rigid body welded to a link: its pose in the link frame and its mass properties in its own frame.
struct WeldedBody {
  std::string name;
  Eigen::Isometry3d X_LB = Eigen::Isometry3d::Identity();
  RigidBodyParameters inertia;
};

/// A named frame fixed to a link (link 0 = base).
struct FixedFrame {
  std::string name;
  int link = 0;
  Eigen::Isometry3d X_LF = Eigen::Isometry3d::Identity();
};

/// The BH8-280 finger that carries the BioTac, with its joints fixed (Barrett's modified-DH finger table).
struct FingerConfig {
  int finger = 3;             ///< 1, 2 or 3 (F3 is the fixed "thumb": no spread)
  double spread = 0.0;        ///< TH_k1 (rad), used by F1/F2 only
  double inner_angle = 0.0;   ///< TH_k2 (rad): open; with PHI3 = 42 deg the facet normal is 12 deg off z_H
  double distal_angle = 0.0;  ///< TH_k3 (rad), relative to the inner link (+PHI3)
  double Aw = 0.025, A1 = 0.050, A2 = 0.070, A3 = 0.050, Dw = 0.076, D3 = 0.0095;  ///< m
  double phi2 = 0.0, phi3 = 42.0 * M_PI / 180.0;                                   ///< fixed angle offsets (rad)
  double inner_link_mass = 0.0, distal_link_mass = 0.0;  ///< kg (defaults: the measured 179 g finger split)
};

/// The BioTac body on the distal link. Mount and mass are not published: chosen (wam_parameters.cc says why).
struct BioTacMountConfig {
  /// x_B sits on the distal link's axis, this far beyond the finger's tip frame origin along x_D (m).
  double offset_along_link = 0.020;
  double mass = 0.030;             ///< kg
  double core_radius = 5.08e-3;    ///< m, electrodes.csv
  double skin_thickness = 1.6e-3;  ///< m, skin + fluid (biotac README)
  double length = 0.028;           ///< m, outer skin length (biotac README)
};

/// A named frame fixed to one of the tool's bodies (WeldedBody::name; empty: link 7), its pose in that body's frame.
struct ToolFrame {
  std::string name;
  std::string body;
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
};

/// The tool as a robot description file gives it (systems/robot/urdf_robot_description.h): the bodies welded to link
/// 7 (X_LB in frame 7) and the named frames on them. Frames the plant and controllers look up: "biotac" (at the
/// "biotac" body's origin) and "facet"; "hand" and "finger_tip" when the description has them.
struct WamToolDescription {
  std::vector<WeldedBody> bodies;
  std::vector<ToolFrame> frames;
};

struct WamConfig {
  // --- arm (7 joints) ---
  std::array<DhRow, 7> dh{};
  std::array<double, 7> q_min{}, q_max{};
  std::array<double, 7> velocity_limit{};  ///< rad/s, the description's joint speed limit (not enforced in simulation)
  std::array<RigidBodyParameters, 7> links{};  ///< libbarrett set, DH link frames
  std::array<double, 7> reflected_inertia{};   ///< kg m^2 at the joint
  std::array<double, 7> viscous_friction{};    ///< N m s/rad (Sousa 2014)
  std::array<double, 7> coulomb_friction{};    ///< N m (Sousa 2014)
  double coulomb_velocity_scale = 0.05;        ///< rad/s: Coulomb term = fc tanh(qdot / scale)
  std::array<double, 7> continuous_torque{};   ///< N m
  std::array<double, 7> kp{}, kd{};            ///< libbarrett default joint PD gains
  double gravity = 9.805;                      ///< m/s^2 along -z_W (libbarrett)
  // --- cable drives (CableSpringTorque below, plant/wam_multibody.h; fitted by FitCableDrive) ---
  std::array<double, 7> cable_stiffness{};       ///< N m/rad, joint side: the loaded slope k_hi
  std::array<double, 7> cable_soft_stiffness{};  ///< N m/rad: the slope k_lo at zero stretch, 0 < k_lo <= k_hi
  std::array<double, 7> cable_slack_torque{};    ///< N m: the load tau0 over which the drive stiffens (0: linear)
  std::array<double, 7> cable_seat_torque{};     ///< N m: the load the cable is seated at (its soft zone's centre)
  double cable_damping_ratio = 0.3;              ///< of each drive mode sqrt(k_tangent / I_reflected)
  // --- tool ---
  bool include_hand = true;                                ///< false: the bare arm (no hand, finger, BioTac)
  Eigen::Isometry3d X_7H = Eigen::Isometry3d::Identity();  ///< palm frame H on the tool plate
  RigidBodyParameters palm;  ///< palm + the two unmodelled fingers + the modelled finger's knuckle, in H
  FingerConfig finger;
  BioTacMountConfig biotac;
  // --- facet frame P in B (docs/conventions.md) ---
  Eigen::Vector3d p_BP = Eigen::Vector3d(3.031e-3, 0.0, -3.330e-3);
  /// Set (by a robot description file): the tool's bodies and frames exactly as given, and X_7H, palm, finger,
  /// biotac and p_BP are not used for the dynamics. Unset: they are computed from those parameters.
  std::optional<WamToolDescription> tool;
};

/// The defaults, with the sources cited in wam_parameters.cc. The cable drives are linear (kCableLinearScale).
WamConfig DefaultWamConfig();

/// `config` with soft-seat cable drives: k_hi,j = kCableScale CableStiffnessRule(tau_cont,j),
/// k_lo,j = kCableSoftRatio k_hi,j, tau0,j = CableSlackRule(kCableSlackFraction, tau_cont,j), seated at
/// kCableSeatTorque (the gravity torques of WamPressingPose() for the default arm). Fitted to the seed paper's
/// Figure 9 on aluminium (3.8 mm at 1 N, 15.4 mm at 10 N with the drives locked); not the default because, measured,
/// it widens the materials' Figure 9 spreads and slows the press (docs/contact-drive.md).
WamConfig WithSoftSeatCableDrives(WamConfig config);

/// The elastic law of one cable drive (joint side): a stiff cable k_hi in series with a slack (seating, play) that a
/// small load takes up, centred on the load the drive is seated at. As stretch for a torque:
///   d(tau) = d_s + h(tau - tau_s),   h(t) = t / k_hi + delta0 tanh(t / tau0),   d_s = -h(-tau_s)
///   delta0 = tau0 (1 / k_lo - 1 / k_hi)   (the slack's travel, rad)
/// with d = theta_m - q (rad), tau_s the seat torque (the load the drive rests at in the pose it presses from: the
/// gravity torque there) and tau0 the slack torque, the load change over which the slack closes. The stiffness
/// dtau/dd is k_lo at tau = tau_s and tends to k_hi for |tau - tau_s| >> tau0; the law is smooth and strictly
/// increasing, and d(0) = 0: the load took up the slack on its way to tau_s. tau0 = 0 or k_lo = k_hi: the linear spring k_hi d, whatever tau_s. The plant needs tau(d): Newton on
/// h, which converges monotonically from below (h is concave for t > 0). docs/contact-drive.md says where the
/// softness comes from.
struct CableLaw {
  double k_hi = 0.0;          ///< N m/rad
  double k_lo = 0.0;          ///< N m/rad
  double slack_torque = 0.0;  ///< tau0 (N m)
  double seat = 0.0;          ///< tau_s (N m)
};
/// The law of joint j of `config`.
CableLaw CableLawOf(const WamConfig& config, int j);
/// tau(d) (N m).
double CableSpringTorque(const CableLaw& law, double stretch);
/// dtau/dd (N m/rad), in [k_lo, k_hi].
double CableTangentStiffness(const CableLaw& law, double stretch);
/// The same at a torque the law carries (no inversion).
double CableTangentStiffnessAtTorque(const CableLaw& law, double torque);
/// The spring's energy, the integral of tau from 0 to d (J).
double CableSpringEnergy(const CableLaw& law, double stretch);
/// The stretch at which the spring carries `torque` (closed form).
double CableStretchForTorque(const CableLaw& law, double torque);
/// Throws std::invalid_argument naming the joint unless 0 < cable_soft_stiffness <= cable_stiffness,
/// cable_slack_torque >= 0 and cable_seat_torque are finite on every joint.
void CheckCableLaws(const WamConfig& config, const std::string& where);

/// The default (linear) cable drives: k_j = kCableLinearScale CableStiffnessRule(tau_cont,j), k_lo = k_hi, no slack;
/// s is what FitCableStiffness (plant/cable_drive_fit.h) returns for 13.5 mm of facet deflection at 10 N.
inline constexpr double kCableLinearScale = 0.663115;  ///< s (1/rad), fitted

/// The soft-seat cable drives' numbers (WithSoftSeatCableDrives, docs/contact-drive.md), an option, not the default.
/// r = k_lo / k_hi is chosen (an estimate: the low-load compliance 1 / r times the loaded one); s and b are
/// what FitCableDrive returns for the targets below, and cable_drive_fit_test checks that they still are.
inline constexpr double kCableSoftRatio = 0.1;
inline constexpr double kCableScale = 1.96232830;          ///< s (1/rad), fitted
inline constexpr double kCableSlackFraction = 0.05697263;  ///< b, fitted
/// N m: the seat torques, the drives' loads holding the arm against gravity in WamPressingPose().
inline constexpr std::array<double, 7> kCableSeatTorque = {0.0,        -33.00043537, 3.44210478, -5.12793002,
                                                           0.04926456, 0.27394171,   0.00009054};
/// The fit's targets: the facet's deflection along its normal, with the drives locked at their gravity-holding angles
/// in the pressing pose, under a force of that size pushing the facet back along its normal.
inline constexpr double kCableFitForceLow = 1.0;            ///< N
inline constexpr double kCableFitDeflectionLow = 3.8e-3;    ///< m
inline constexpr double kCableFitForceHigh = 10.0;          ///< N
inline constexpr double kCableFitDeflectionHigh = 15.4e-3;  ///< m

/// The cable-slack rule: tau0_j = b tau_cont,j: the slack of a drive closes over a load proportional to what the
/// drive is sized for. b is fitted with s by FitCableDrive (plant/cable_drive_fit.h).
double CableSlackRule(double slack_fraction, double continuous_torque);

/// The cable-stiffness rule: k_j = s * tau_cont,j^2 / (1 N m), tau_cont the joint's continuous torque. Stiffness
/// grows with the square of what a drive is sized for (its cable cross-section and capstan radius both grow), so
/// the shoulder cables are far stiffer than the wrist's and the 10 N deflection of the seed paper's Figure 9 is
/// "dominated by the stretching of the cables in the robot wrist", as the paper says, while gravity sags the arm
/// by millimetres, not centimetres. s is fitted by FitCableDrive (plant/cable_drive_fit.h); k_j is the loaded slope k_hi.
double CableStiffnessRule(double continuous_torque);

/// The 7-joint pressing pose of the default config: facet normal z_P along -z_W (facing down onto a table), the
/// facet origin at (0.5, 0, -0.20) m in W (0.5 m in front of the shoulder, 0.2 m below it), y_P along -x_W (the
/// BioTac's tip points back toward the arm, 30 deg below the horizontal; the hand is beyond it, at x = 0.69 m).
/// Found by SolveInverseKinematics from the peer pose (0, 0.5, 0, 2.1, 0, pi-2.6, 0); inverse_kinematics_test checks it.
Eigen::Matrix<double, 7, 1> WamPressingPose();
/// The target pose of the facet frame P in the pressing pose.
Eigen::Isometry3d WamPressingFacetPose();

/// Finger kinematics: X_HD (distal link frame in the palm frame) and X_DT (tip frame in the distal frame).
Eigen::Isometry3d FingerDistalPose(const FingerConfig& f);
Eigen::Isometry3d FingerTipInDistal(const FingerConfig& f);
/// X_DB: the BioTac frame in the distal link frame.
Eigen::Isometry3d BioTacInDistal(const WamConfig& c);
/// X_BP: the facet frame in B.
Eigen::Isometry3d FacetInBioTac(const WamConfig& c);

/// The bodies welded to link 7 (empty if !include_hand): "hand" (palm, in H), "finger_inner", "finger_distal"
/// (in D), "biotac" (in B), each with X_7B.
std::vector<WeldedBody> WamToolBodies(const WamConfig& c);
/// The fixed frames on link 7: "hand", "finger_tip", "biotac", "facet" (none if !include_hand).
std::vector<FixedFrame> WamToolFrames(const WamConfig& c);
/// The same frames, each on the tool body that carries it (what a multibody model welds them to).
std::vector<ToolFrame> WamToolFramesOnBodies(const WamConfig& c);

/// Mass properties of the bodies combined, expressed in frame L (each given with X_LB).
RigidBodyParameters CombineBodies(const RigidBodyParameters& base, const std::vector<WeldedBody>& bodies);

}  // namespace palpate
