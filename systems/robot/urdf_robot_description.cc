#include "systems/robot/urdf_robot_description.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include "systems/common/text_parse.h"

namespace palpate {
namespace {

// Tolerance of the zeros the DH form asks for (origins' y, pitch and yaw, the axis' x and y).
constexpr double kZero = 1e-12;

// Collects urdfdom's messages (console_bridge) while one file is parsed: they say what it could not read.
class CollectingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

// console_bridge's handler is global: one file is parsed at a time (presses in parallel load their robots too).
std::mutex& ParseMutex() {
  static std::mutex m;
  return m;
}

std::string Num(double v) { return fmt::format("{}", v == 0.0 ? 0.0 : v); }
std::string Xyz(const urdf::Vector3& v) { return fmt::format("{} {} {}", Num(v.x), Num(v.y), Num(v.z)); }
std::string Rpy(const urdf::Rotation& r) {
  double roll, pitch, yaw;
  r.getRPY(roll, pitch, yaw);
  return fmt::format("{} {} {}", Num(roll), Num(pitch), Num(yaw));
}
std::string OriginText(const urdf::Pose& p) {
  return fmt::format("<origin xyz=\"{}\" rpy=\"{}\">", Xyz(p.position), Rpy(p.rotation));
}
std::string JointName(const urdf::Joint& j) { return fmt::format("<joint name=\"{}\">", j.name); }
std::string LinkName(const urdf::Link& l) { return fmt::format("<link name=\"{}\">", l.name); }

// Throws "FILE: ELEMENT: what".
[[noreturn]] void Fail(const std::string& file, const std::string& element, const std::string& what) {
  throw std::invalid_argument(fmt::format("{}: {}: {}", file, element, what));
}

void CheckFinite(const std::string& file, const std::string& element, const std::string& attribute, double v) {
  if (!std::isfinite(v)) Fail(file, element, fmt::format("{}: {} is not a finite number", attribute, Num(v)));
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

void CheckPose(const std::string& file, const std::string& element, const urdf::Pose& p) {
  for (double v : {p.position.x, p.position.y, p.position.z}) CheckFinite(file, element, "<origin xyz>", v);
  for (double v : {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w})
    CheckFinite(file, element, "<origin rpy>", v);
}

// Standard-DH row of a fixed part Tz(d) Tx(a) Rx(alpha) given as xyz="a 0 d" rpy="alpha 0 0".
DhRow DhRowOf(const std::string& file, const std::string& element, const urdf::Pose& p) {
  CheckPose(file, element, p);
  double roll, pitch, yaw;
  p.rotation.getRPY(roll, pitch, yaw);
  if (std::abs(p.position.y) > kZero || std::abs(pitch) > kZero || std::abs(yaw) > kZero) {
    Fail(file, element,
         fmt::format("{}: palpate takes the arm in standard-DH form, each joint's origin the fixed part of the DH "
                     "row before it: xyz=\"a 0 d\" rpy=\"alpha 0 0\" (y, pitch and yaw must be 0; "
                     "docs/robot-description.md)",
                     OriginText(p)));
  }
  DhRow r;
  r.a = p.position.x;
  r.alpha = roll;
  r.d = p.position.z;
  return r;
}

Eigen::Isometry3d DhFixedPart(const DhRow& r) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translate(Eigen::Vector3d(0.0, 0.0, r.d));
  X.translate(Eigen::Vector3d(r.a, 0.0, 0.0));
  X.rotate(Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX()));
  return X;
}

// The link's <inertial> as mass properties in frame F, X_LF the pose of F in the link frame L. Checks the numbers.
RigidBodyParameters InertialIn(const std::string& file, const urdf::Link& link, const Eigen::Isometry3d& X_LF) {
  const std::string element = LinkName(link) + ": <inertial>";
  if (!link.inertial) Fail(file, LinkName(link), "has no <inertial>: every moving link needs a mass and an inertia");
  const urdf::Inertial& in = *link.inertial;
  CheckPose(file, element, in.origin);
  CheckFinite(file, element, "<mass value>", in.mass);
  if (!(in.mass > 0.0)) Fail(file, element, fmt::format("<mass value=\"{}\">: must be > 0 (kg)", Num(in.mass)));
  const std::array<std::pair<const char*, double>, 6> entries = {
      {{"ixx", in.ixx}, {"ixy", in.ixy}, {"ixz", in.ixz}, {"iyy", in.iyy}, {"iyz", in.iyz}, {"izz", in.izz}}};
  for (const auto& [name, v] : entries) CheckFinite(file, element, fmt::format("<inertia {}>", name), v);
  Eigen::Matrix3d I_C;
  I_C << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const std::string inertia_text =
      fmt::format("<inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\">", Num(in.ixx),
                  Num(in.ixy), Num(in.ixz), Num(in.iyy), Num(in.iyz), Num(in.izz));
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I_C).eigenvalues();
  if (!(moments.minCoeff() > 0.0)) {
    Fail(file, element,
         fmt::format("{}: not positive definite (principal moments {} {} {} kg m^2)", inertia_text, Num(moments[0]),
                     Num(moments[1]), Num(moments[2])));
  }
  const double slack = 1e-12 * moments.sum();
  for (int k = 0; k < 3; ++k) {
    if (moments[k] > moments[(k + 1) % 3] + moments[(k + 2) % 3] + slack) {
      Fail(file, element,
           fmt::format("{}: no rigid body has these principal moments ({} {} {} kg m^2): each must be at most the "
                       "sum of the other two",
                       inertia_text, Num(moments[0]), Num(moments[1]), Num(moments[2])));
    }
  }
  const Eigen::Isometry3d X_FC = X_LF.inverse() * ToIsometry(in.origin);
  RigidBodyParameters b;
  b.mass = in.mass;
  b.p_com = X_FC.translation();
  b.I_com = X_FC.linear() * I_C * X_FC.linear().transpose();
  return b;
}

void ReadJoint(const std::string& file, const urdf::Joint& j, int index, WamConfig* c) {
  const std::string element = JointName(j);
  if (j.type != urdf::Joint::REVOLUTE) {
    Fail(file, element,
         fmt::format("joint {} of the arm's chain is not revolute: palpate's arm model takes 7 revolute joints "
                     "(with limits) from the root link",
                     index + 1));
  }
  CheckFinite(file, element, "<axis xyz>", j.axis.x);
  CheckFinite(file, element, "<axis xyz>", j.axis.y);
  CheckFinite(file, element, "<axis xyz>", j.axis.z);
  const double norm = std::sqrt(j.axis.x * j.axis.x + j.axis.y * j.axis.y + j.axis.z * j.axis.z);
  if (!(norm > 0.0) || std::abs(j.axis.x / norm) > kZero || std::abs(j.axis.y / norm) > kZero || j.axis.z < 0.0) {
    Fail(file, element,
         fmt::format("<axis xyz=\"{}\">: must be \"0 0 1\": each link frame is a DH frame turned about its joint's "
                     "z axis (docs/robot-description.md)",
                     Xyz(j.axis)));
  }
  if (!j.limits) Fail(file, element, "has no <limit>: give lower, upper, effort and velocity");
  const urdf::JointLimits& l = *j.limits;
  CheckFinite(file, element, "<limit lower>", l.lower);
  CheckFinite(file, element, "<limit upper>", l.upper);
  CheckFinite(file, element, "<limit effort>", l.effort);
  CheckFinite(file, element, "<limit velocity>", l.velocity);
  if (!(l.lower < l.upper))
    Fail(file, element,
         fmt::format("<limit lower=\"{}\" upper=\"{}\">: lower must be below upper (rad)", Num(l.lower), Num(l.upper)));
  if (!(l.effort > 0.0))
    Fail(file, element,
         fmt::format("<limit effort=\"{}\">: must be > 0 (N m, the drive's continuous torque)", Num(l.effort)));
  if (!(l.velocity > 0.0))
    Fail(file, element, fmt::format("<limit velocity=\"{}\">: must be > 0 (rad/s)", Num(l.velocity)));
  const std::size_t k = static_cast<std::size_t>(index);
  c->q_min[k] = l.lower;
  c->q_max[k] = l.upper;
  c->continuous_torque[k] = l.effort;
  c->velocity_limit[k] = l.velocity;
  c->viscous_friction[k] = 0.0;
  c->coulomb_friction[k] = 0.0;
  if (j.dynamics) {
    CheckFinite(file, element, "<dynamics damping>", j.dynamics->damping);
    CheckFinite(file, element, "<dynamics friction>", j.dynamics->friction);
    if (j.dynamics->damping < 0.0)
      Fail(file, element, fmt::format("<dynamics damping=\"{}\">: must be >= 0 (N m s/rad)", Num(j.dynamics->damping)));
    if (j.dynamics->friction < 0.0)
      Fail(file, element, fmt::format("<dynamics friction=\"{}\">: must be >= 0 (N m)", Num(j.dynamics->friction)));
    c->viscous_friction[k] = j.dynamics->damping;
    c->coulomb_friction[k] = j.dynamics->friction;
  }
}

// The tool below the tool plate: bodies (links with an <inertial>) welded to link 7, every link a frame.
void ReadTool(const std::string& file, const urdf::ModelInterface& model, const urdf::Link& link,
              const Eigen::Isometry3d& X_7L, const std::string& body, const Eigen::Isometry3d& X_7Body,
              WamToolDescription* tool) {
  for (const auto& joint : link.child_joints) {
    const std::string element = JointName(*joint);
    if (joint->type != urdf::Joint::FIXED) {
      Fail(file, element,
           "below the tool plate every joint must be fixed (palpate's finger and BioTac do not move; a joint of "
           "the hand is modelled at a fixed angle)");
    }
    CheckPose(file, element, joint->parent_to_joint_origin_transform);
    const urdf::Link& child = *model.getLink(joint->child_link_name);
    const Eigen::Isometry3d X_7C = X_7L * ToIsometry(joint->parent_to_joint_origin_transform);
    std::string child_body = body;
    Eigen::Isometry3d X_7ChildBody = X_7Body;
    if (child.inertial) {
      WeldedBody b;
      b.name = child.name;
      b.X_LB = X_7C;
      b.inertia = InertialIn(file, child, Eigen::Isometry3d::Identity());
      tool->bodies.push_back(b);
      child_body = child.name;
      X_7ChildBody = X_7C;
    }
    tool->frames.push_back({child.name, child_body, X_7ChildBody.inverse() * X_7C});
    ReadTool(file, model, child, X_7C, child_body, X_7ChildBody, tool);
  }
}

// The numbers urdfdom reads, read here first and strictly: urdfdom takes "1.8x" as 0 and gives no line. Each
// attribute is whitespace-separated decimal numbers (`count` of them); an error says FILE:LINE, the element and
// the attribute.
void CheckNumbers(const std::string& file, const std::string& owner, const TiXmlElement& e, const char* attribute,
                  int count) {
  const char* text = e.Attribute(attribute);
  if (!text) return;  // urdfdom decides whether it is required
  const std::string where = fmt::format("{}:{}: {}: <{} {}=\"{}\">", file, e.Row(), owner, e.Value(), attribute, text);
  std::istringstream words{std::string(text)};
  std::string word;
  int n = 0;
  while (words >> word) {
    ++n;
    try {
      ParseDouble(word, where);
    } catch (const ParseError& err) { throw std::invalid_argument(err.what()); }
  }
  if (n != count) throw std::invalid_argument(fmt::format("{}: {} numbers where {} are needed", where, n, count));
}

// The joints' tree, checked before urdfdom sees it: a link that two joints take as their child, a joint that is its
// own parent or a loop of joints is refused here naming the joint (urdfdom's tree of shared pointers would close
// the loop and never free it).
void CheckTreeOfFile(const std::string& file, const TiXmlElement& robot) {
  struct Edge {
    std::string joint, parent;
    int row = 0;
  };
  std::map<std::string, Edge> parent_of;  // child link -> the joint that holds it
  for (const TiXmlElement* j = robot.FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* p = j->FirstChildElement("parent");
    const TiXmlElement* c = j->FirstChildElement("child");
    if (!p || !c || !p->Attribute("link") || !c->Attribute("link")) continue;  // urdfdom names what is missing
    const std::string joint = j->Attribute("name") ? j->Attribute("name") : "";
    const std::string parent = p->Attribute("link"), child = c->Attribute("link");
    const std::string where = fmt::format("{}:{}: <joint name=\"{}\">", file, j->Row(), joint);
    if (parent == child)
      throw std::invalid_argument(fmt::format("{}: <parent link=\"{}\"> is its own child", where, parent));
    const auto [it, added] = parent_of.emplace(child, Edge{joint, parent, j->Row()});
    if (!added) {
      throw std::invalid_argument(
          fmt::format("{}: <child link=\"{}\">: the link is already the child of <joint "
                      "name=\"{}\"> (line {}); a link has one parent joint",
                      where, child, it->second.joint, it->second.row));
    }
  }
  // Up from every link: a walk that comes back to where it started is a loop (a link below a loop walks around it
  // without coming back; the loop's own links find it).
  for (const auto& [start, edge] : parent_of) {
    std::string link = start;
    for (std::size_t steps = 0; steps <= parent_of.size() && parent_of.count(link) > 0; ++steps) {
      link = parent_of.at(link).parent;
      if (link == start) {
        throw std::invalid_argument(
            fmt::format("{}:{}: <joint name=\"{}\">: <parent link=\"{}\"> closes a loop of "
                        "joints back to link \"{}\"; a URDF is a tree",
                        file, edge.row, edge.joint, edge.parent, start));
      }
    }
  }
}

void CheckNumbersOfFile(const std::string& file, const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw std::invalid_argument(fmt::format("{}:{}: not XML: {}", file, doc.ErrorRow(), doc.ErrorDesc()));
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    throw std::invalid_argument(fmt::format("{}: not a URDF: its root element is not <robot>", file));
  auto child = [](const TiXmlElement& e, const char* name) { return e.FirstChildElement(name); };
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string owner = fmt::format("<joint name=\"{}\">", j->Attribute("name") ? j->Attribute("name") : "");
    if (const TiXmlElement* o = child(*j, "origin")) {
      CheckNumbers(file, owner, *o, "xyz", 3);
      CheckNumbers(file, owner, *o, "rpy", 3);
    }
    if (const TiXmlElement* a = child(*j, "axis")) CheckNumbers(file, owner, *a, "xyz", 3);
    if (const TiXmlElement* l = child(*j, "limit"))
      for (const char* name : {"lower", "upper", "effort", "velocity"}) CheckNumbers(file, owner, *l, name, 1);
    if (const TiXmlElement* d = child(*j, "dynamics"))
      for (const char* name : {"damping", "friction"}) CheckNumbers(file, owner, *d, name, 1);
  }
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const TiXmlElement* in = child(*l, "inertial");
    if (!in) continue;
    const std::string owner =
        fmt::format("<link name=\"{}\">: <inertial>", l->Attribute("name") ? l->Attribute("name") : "");
    if (const TiXmlElement* o = child(*in, "origin")) {
      CheckNumbers(file, owner, *o, "xyz", 3);
      CheckNumbers(file, owner, *o, "rpy", 3);
    }
    if (const TiXmlElement* m = child(*in, "mass")) CheckNumbers(file, owner, *m, "value", 1);
    if (const TiXmlElement* i = child(*in, "inertia"))
      for (const char* name : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) CheckNumbers(file, owner, *i, name, 1);
  }
  CheckTreeOfFile(file, *robot);
}

// --- the drive file ---

std::string At(const std::string& file, const YAML::Node& node) {
  return fmt::format("{}:{}", file, node.Mark().line + 1);
}

// The keys of a map node, each once and each one of `allowed`; returns them in order.
std::vector<std::pair<std::string, YAML::Node>> MapEntries(const std::string& file, const YAML::Node& node,
                                                           const std::string& what,
                                                           const std::vector<std::string>& allowed) {
  if (!node.IsMap()) throw std::invalid_argument(fmt::format("{}: {}: must be a map of keys", At(file, node), what));
  std::vector<std::pair<std::string, YAML::Node>> out;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const std::string where = what.empty() ? key : what + "/" + key;
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw std::invalid_argument(
          fmt::format("{}: {}: unknown key (allowed: {})", At(file, kv.first), where, fmt::join(allowed, ", ")));
    }
    if (!seen.insert(key).second)
      throw std::invalid_argument(fmt::format("{}: {}: given twice", At(file, kv.first), where));
    out.emplace_back(key, kv.second);
  }
  for (const std::string& key : allowed) {
    if (!seen.count(key)) {
      throw std::invalid_argument(
          fmt::format("{}: {}: key '{}' is missing", At(file, node), what.empty() ? "the file" : what, key));
    }
  }
  return out;
}

double DriveNumber(const std::string& file, const YAML::Node& node, const std::string& what, const ValueRange& range) {
  if (!node.IsScalar()) throw std::invalid_argument(fmt::format("{}: {}: must be a number", At(file, node), what));
  try {
    return ParseDouble(node.Scalar(), fmt::format("{}: {}", At(file, node), what), range);
  } catch (const ParseError& e) { throw std::invalid_argument(e.what()); }
}

void ReadDriveFile(const std::string& file, const std::array<std::string, 7>& joints, WamConfig* c) {
  YAML::Node root;
  {
    std::ifstream in(file);
    if (!in) {
      throw std::invalid_argument(
          fmt::format("{}: cannot be read: the drive file of a URDF (its path with .urdf replaced by .drives.yaml) "
                      "holds what URDF has no element for (docs/robot-description.md)",
                      file));
    }
    try {
      root = YAML::Load(in);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(fmt::format("{}:{}: not YAML: {}", file, e.mark.line + 1, e.msg));
    }
  }
  const std::vector<std::string> top = {"gravity_m_per_s2", "coulomb_velocity_scale_rad_per_s", "cable_damping_ratio",
                                        "joints"};
  const std::vector<std::string> per_joint = {
      "reflected_inertia_kg_m2", "cable_stiffness_N_m_per_rad", "cable_soft_stiffness_N_m_per_rad",
      "cable_slack_torque_N_m",  "cable_seat_torque_N_m",       "hold_kp_N_m_per_rad",
      "hold_kd_N_m_s_per_rad"};
  for (const auto& [key, value] : MapEntries(file, root, "", top)) {
    if (key == "gravity_m_per_s2") c->gravity = DriveNumber(file, value, key, ValueRange::Closed(0.0, 100.0));
    if (key == "coulomb_velocity_scale_rad_per_s")
      c->coulomb_velocity_scale = DriveNumber(file, value, key, ValueRange::Positive());
    if (key == "cable_damping_ratio") c->cable_damping_ratio = DriveNumber(file, value, key, ValueRange::Closed(0, 10));
    if (key == "joints") {
      for (const auto& [joint, drive] :
           MapEntries(file, value, "joints", std::vector<std::string>(joints.begin(), joints.end()))) {
        const std::size_t k = static_cast<std::size_t>(std::find(joints.begin(), joints.end(), joint) - joints.begin());
        std::string soft_at;
        for (const auto& [name, v] : MapEntries(file, drive, "joints/" + joint, per_joint)) {
          const std::string what = "joints/" + joint + "/" + name;
          if (name == "reflected_inertia_kg_m2")
            c->reflected_inertia[k] = DriveNumber(file, v, what, ValueRange::Positive());
          if (name == "cable_stiffness_N_m_per_rad")
            c->cable_stiffness[k] = DriveNumber(file, v, what, ValueRange::Positive());
          if (name == "cable_soft_stiffness_N_m_per_rad") {
            c->cable_soft_stiffness[k] = DriveNumber(file, v, what, ValueRange::Positive());
            soft_at = At(file, v);
          }
          if (name == "cable_slack_torque_N_m")
            c->cable_slack_torque[k] = DriveNumber(file, v, what, ValueRange::NonNegative());
          if (name == "cable_seat_torque_N_m")
            c->cable_seat_torque[k] = DriveNumber(file, v, what, ValueRange::Closed(-1e4, 1e4));
          if (name == "hold_kp_N_m_per_rad") c->kp[k] = DriveNumber(file, v, what, ValueRange::NonNegative());
          if (name == "hold_kd_N_m_s_per_rad") c->kd[k] = DriveNumber(file, v, what, ValueRange::NonNegative());
        }
        // The law (CableSpringTorque, wam_parameters.h) stiffens from k_lo to k_hi; a k_lo above k_hi would soften.
        if (c->cable_soft_stiffness[k] > c->cable_stiffness[k]) {
          throw std::invalid_argument(fmt::format(
              "{}: joints/{}/cable_soft_stiffness_N_m_per_rad: {} must not exceed cable_stiffness_N_m_per_rad ({}): "
              "the drive is soft at small stretch and stiffens under load",
              soft_at, joint, Num(c->cable_soft_stiffness[k]), Num(c->cable_stiffness[k])));
        }
      }
    }
  }
}

}  // namespace

std::string UrdfDriveFilePath(const std::string& urdf_path) {
  const std::string ext = ".urdf";
  if (urdf_path.size() > ext.size() && urdf_path.compare(urdf_path.size() - ext.size(), ext.size(), ext) == 0)
    return urdf_path.substr(0, urdf_path.size() - ext.size()) + ".drives.yaml";
  return urdf_path + ".drives.yaml";
}

WamConfig LoadUrdfRobot(const std::string& file) {
  std::string xml;
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::invalid_argument(fmt::format("{}: cannot be read", file));
    std::ostringstream text;
    text << in.rdbuf();
    xml = text.str();
  }
  CheckNumbersOfFile(file, xml);
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(ParseMutex());
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (...) {
      console_bridge::restorePreviousOutputHandler();
      throw;
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
  }
  if (!model) {
    throw std::invalid_argument(
        fmt::format("{}: not a URDF that urdfdom can read: {}", file,
                    messages.empty() ? "no reason given" : fmt::format("{}", fmt::join(messages, "; "))));
  }

  // Starts from the built-in WAM only for the finger and BioTac dimensions the viewer draws; every number of the
  // dynamics is set below from the file.
  WamConfig c = DefaultWamConfig();
  c.tool.emplace();
  const urdf::Link& root = *model->getRoot();
  if (root.inertial) {
    Fail(file, LinkName(root) + ": <inertial>",
         "the root link is the arm's base (frame 0), fixed to the world: a mass there would never move; remove its "
         "<inertial>");
  }
  std::array<const urdf::Link*, 7> links{};
  std::array<std::string, 7> joint_names;
  const urdf::Link* parent = &root;
  for (int i = 0; i < 7; ++i) {
    if (parent->child_joints.size() != 1) {
      Fail(file, LinkName(*parent),
           fmt::format("has {} child joints where the arm's chain needs exactly one (joint {} of 7 revolute joints "
                       "from the root)",
                       parent->child_joints.size(), i + 1));
    }
    const urdf::Joint& j = *parent->child_joints[0];
    ReadJoint(file, j, i, &c);
    joint_names[static_cast<std::size_t>(i)] = j.name;
    const urdf::Pose& origin = j.parent_to_joint_origin_transform;
    if (i == 0) {
      CheckPose(file, JointName(j), origin);
      if (!ToIsometry(origin).isApprox(Eigen::Isometry3d::Identity(), kZero)) {
        Fail(file, JointName(j),
             fmt::format("{}: the first joint's origin must be the identity (the base frame's z is joint 1's axis; "
                         "docs/robot-description.md)",
                         OriginText(origin)));
      }
    } else {
      c.dh[static_cast<std::size_t>(i - 1)] = DhRowOf(file, JointName(j), origin);
    }
    parent = model->getLink(j.child_link_name).get();
    links[static_cast<std::size_t>(i)] = parent;
  }
  const urdf::Link& link7 = *links[6];
  if (link7.child_joints.size() != 1 || link7.child_joints[0]->type != urdf::Joint::FIXED) {
    Fail(file, LinkName(link7),
         "the last arm link needs exactly one child joint, a fixed one to the tool plate (DH frame 7), its origin "
         "xyz=\"a_7 0 d_7\" rpy=\"alpha_7 0 0\"");
  }
  const urdf::Joint& plate_joint = *link7.child_joints[0];
  c.dh[6] = DhRowOf(file, JointName(plate_joint), plate_joint.parent_to_joint_origin_transform);
  const urdf::Link& plate = *model->getLink(plate_joint.child_link_name);
  if (plate.inertial) {
    Fail(file, LinkName(plate) + ": <inertial>",
         "the tool plate is DH frame 7, a frame without mass: put the tool's masses on the links below it");
  }
  for (std::size_t i = 0; i < 7; ++i) c.links[i] = InertialIn(file, *links[i], DhFixedPart(c.dh[i]));

  ReadTool(file, *model, plate, Eigen::Isometry3d::Identity(), "", Eigen::Isometry3d::Identity(), &*c.tool);
  c.include_hand = !c.tool->frames.empty();
  if (c.include_hand) {
    bool biotac = false, facet = false;
    for (const WeldedBody& b : c.tool->bodies) biotac = biotac || b.name == "biotac";
    for (const ToolFrame& f : c.tool->frames) facet = facet || f.name == "facet";
    if (!biotac || !facet) {
      Fail(file, LinkName(plate),
           "the tool below it needs a link \"biotac\" with an <inertial> (the BioTac body, in the frame of its "
           "electrodes) and a link \"facet\" (the facet frame the controllers servo); a bare arm has no link below "
           "the tool plate");
    }
  }
  ReadDriveFile(UrdfDriveFilePath(file), joint_names, &c);
  return c;
}

}  // namespace palpate
