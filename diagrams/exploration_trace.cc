#include "diagrams/exploration_trace.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "systems/framework/context.h"
#include "systems/sensors/biotac_geometry.h"

namespace palpate {

struct ExplorationTrace::Storage {
  std::vector<TraceRow> rows;
  bool pressing = false;  // the press has begun: p0, n0 hold the facet where it did
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), n0 = Eigen::Vector3d::Zero();
  std::shared_ptr<std::FILE> file;
  std::string path;
};

ExplorationTrace::ExplorationTrace(ExplorationTraceOptions options, std::shared_ptr<const RobotModel> model)
    : options_(std::move(options)), model_(std::move(model), "facet", "ExplorationTrace") {
  in_frame_ = DeclareAbstractInputPort<BioTacFrame>("frame");
  in_enc_ = DeclareVectorInputPort("encoders", 14);
  in_fp_ = DeclareVectorInputPort("force_P_est", 3);
  in_fb_ = DeclareVectorInputPort("force_B_est", 3);
  in_phase_ = DeclareVectorInputPort("phase", 1);
  in_reason_ = DeclareVectorInputPort("stop_reason", 1);
  in_fd_ = DeclareVectorInputPort("force_d", 3);
  in_angles_ = DeclareVectorInputPort("servo_angles", 2);
  in_wrench_ = DeclareVectorInputPort("contact_wrench_B", 6);
  in_indent_ = DeclareVectorInputPort("object_indentation", 2);
  in_normal_ = DeclareVectorInputPort("contact_normal_W", 3);
  in_pose_ = DeclareAbstractInputPort<Eigen::Isometry3d>("biotac_pose");
  Storage storage;
  storage.rows.reserve(static_cast<std::size_t>(options_.reserve_rows));
  storage.path = options_.csv_path;
  storage_ = DeclareCacheEntry<Storage>(std::move(storage), nullptr);
  DeclarePeriodicPublish(1.0 / options_.rate_hz, 0.0, [this](const LeafContext& c) { Record(c); });
}

ExplorationTrace::~ExplorationTrace() = default;

const std::vector<TraceRow>& ExplorationTrace::rows(const Context& root) const {
  return root.mutable_cache_value(root.leaf_index(*this), storage_).get<Storage>().rows;
}

void ExplorationTrace::Flush(const Context& root) const {
  const Storage& s = root.mutable_cache_value(root.leaf_index(*this), storage_).get<Storage>();
  if (s.file) std::fflush(s.file.get());
}

namespace {

// The formats of the columns AsWritten rounds, shared with Record.
constexpr const char* kTimeFormat = "{:.4f}";
constexpr const char* kForceFormat = ",{:.5f}";
constexpr const char* kIndentationFormat = ",{:.5f}";  // mm

// v formatted as trace.csv writes it and read back (correctly rounded, as every reader of the file does).
double Rounded(double v, const char* format) {
  char buf[64];
  const auto end = fmt::format_to_n(buf, sizeof(buf) - 1, fmt::runtime(format), v).out;
  *end = '\0';
  return std::strtod(*buf == ',' ? buf + 1 : buf, nullptr);
}

}  // namespace

TraceRow ExplorationTrace::AsWritten(const TraceRow& row) {
  TraceRow r = row;
  r.t = Rounded(row.t, kTimeFormat);
  for (int i = 0; i < 3; ++i) r.F_est_P[i] = Rounded(row.F_est_P[i], kForceFormat);
  r.indentation_encoder = Rounded(row.indentation_encoder * 1e3, kIndentationFormat) * 1e-3;
  return r;
}

std::string ExplorationTrace::CsvHeader() {
  std::string h = "t_s";
  for (int i = 1; i <= 19; ++i) h += fmt::format(",E{}", i);
  h += ",PDC,PAC,TDC,TAC,Fx_ref,Fy_ref,Fz_ref";
  h += ",phase,stop_reason,F_normal_true,F_lateral_true,F_axial_true,F_est_Px,F_est_Py,F_est_Pz,F_est_Bx,F_est_By,"
       "F_est_Bz,F_des_Pz,pitch_beta_deg,roll_gamma_deg,E8_minus_E9,E7_minus_E10,facet_x,facet_y,facet_z,facet_nx,"
       "facet_ny,facet_nz,tilt_error_deg,tilt_error_encoders_deg,indentation_encoder_mm,object_indentation_max_mm,"
       "object_indentation_mean_mm";
  for (int i = 1; i <= 7; ++i) h += fmt::format(",q{}", i);
  return h;
}

void ExplorationTrace::Record(const LeafContext& c) const {
  const Context& root = c.root();
  Storage& s = root.mutable_cache_value(root.leaf_index(*this), storage_).get_mutable<Storage>();
  TraceRow r;
  r.t = c.time();
  r.frame = EvalAbstractInput<BioTacFrame>(c, in_frame_);
  const auto enc = EvalVectorInput(c, in_enc_);
  r.q = enc.head<7>();
  const auto wrench = EvalVectorInput(c, in_wrench_);
  r.F_ref_B = -wrench.tail<3>();
  // Facet frame P in B (docs/conventions.md): x_P = y_B, y_P = (0.866, 0, 0.5), z_P = (0.5, 0, -0.866).
  const Eigen::Vector3d x_P(0, 1, 0), y_P(0.866, 0, 0.5), z_P(0.5, 0, -0.866);
  r.F_true_P << x_P.dot(r.F_ref_B), y_P.dot(r.F_ref_B), z_P.dot(r.F_ref_B);
  r.F_est_P = EvalVectorInput(c, in_fp_);
  r.F_est_B = EvalVectorInput(c, in_fb_);
  r.phase = EvalVectorInput(c, in_phase_)[0];
  r.stop_reason = EvalVectorInput(c, in_reason_)[0];
  r.F_des_P = EvalVectorInput(c, in_fd_);
  const auto angles = EvalVectorInput(c, in_angles_);
  r.beta = angles[0];
  r.gamma = angles[1];
  Eigen::Isometry3d X_WP;
  Matrix67d J;
  model_.Update(enc.head<7>(), enc.tail<7>(), &X_WP, &J);
  r.p_WP_encoders = X_WP.translation();
  r.z_P_encoders = X_WP.linear().col(2);
  if (!s.pressing && r.phase >= 2.0 && r.phase < 4.0) {
    s.pressing = true;
    s.p0 = r.p_WP_encoders;
    s.n0 = r.z_P_encoders;
  }
  if (s.pressing) r.indentation_encoder = (r.p_WP_encoders - s.p0).dot(s.n0);
  const auto indentation = EvalVectorInput(c, in_indent_);
  r.object_indentation_max = indentation[0];
  r.object_indentation_mean = indentation[1];
  // Tilt errors against the true surface normal under the contact: of the true facet (the links' pose), and of the
  // facet the robot believes (forward kinematics of the drive-side encoders), which the cable stretch turns away.
  const Eigen::Vector3d n_W = EvalVectorInput(c, in_normal_).normalized();
  r.X_WB = EvalAbstractInput<Eigen::Isometry3d>(c, in_pose_);
  const Eigen::Vector3d z_P_true = r.X_WB.linear() * BioTacGeometry::R_BP().col(2);
  r.tilt_error_deg = std::acos(std::clamp(-z_P_true.dot(n_W), -1.0, 1.0)) * 180.0 / M_PI;
  r.tilt_error_encoders_deg = std::acos(std::clamp(-r.z_P_encoders.dot(n_W), -1.0, 1.0)) * 180.0 / M_PI;
  s.rows.push_back(r);

  if (s.path.empty()) return;
  if (!s.file) {
    std::FILE* f = std::fopen(s.path.c_str(), "w");
    if (!f) throw std::runtime_error(fmt::format("cannot write the trace '{}': {}", s.path, std::strerror(errno)));
    s.file.reset(f, [](std::FILE* p) { std::fclose(p); });
    std::fputs(CsvHeader().c_str(), f);
    std::fputc('\n', f);
  }
  // One row, formatted into a fixed buffer.
  char buf[2048];
  char* p = buf;
  char* end = buf + sizeof(buf) - 64;
  auto put = [&](double v, const char* fmt_spec) {
    if (p < end) p = fmt::format_to_n(p, static_cast<std::size_t>(end - p), fmt::runtime(fmt_spec), v).out;
  };
  put(r.t, kTimeFormat);
  for (int i = 0; i < 19; ++i) put(r.frame.electrodes[i], ",{}");
  put(r.frame.pdc, ",{}");
  put(r.frame.pac[0], ",{}");
  put(r.frame.tdc, ",{}");
  put(r.frame.tac, ",{}");
  for (int i = 0; i < 3; ++i) put(r.F_ref_B[i], ",{:.5f}");
  put(r.phase, ",{}");
  put(r.stop_reason, ",{}");
  put(r.F_true_P.z(), ",{:.5f}");
  put(r.F_true_P.x(), ",{:.5f}");
  put(r.F_ref_B.x(), ",{:.5f}");
  for (int i = 0; i < 3; ++i) put(r.F_est_P[i], kForceFormat);
  for (int i = 0; i < 3; ++i) put(r.F_est_B[i], ",{:.5f}");
  put(r.F_des_P.z(), ",{:.5f}");
  put(r.beta * 180.0 / M_PI, ",{:.5f}");
  put(r.gamma * 180.0 / M_PI, ",{:.5f}");
  put(static_cast<double>(r.frame.E(8)) - r.frame.E(9), ",{}");
  put(static_cast<double>(r.frame.E(7)) - r.frame.E(10), ",{}");
  for (int i = 0; i < 3; ++i) put(r.p_WP_encoders[i], ",{:.7f}");
  for (int i = 0; i < 3; ++i) put(r.z_P_encoders[i], ",{:.6f}");
  put(r.tilt_error_deg, ",{:.4f}");
  put(r.tilt_error_encoders_deg, ",{:.4f}");
  put(r.indentation_encoder * 1e3, kIndentationFormat);
  put(r.object_indentation_max * 1e3, ",{:.5f}");
  put(r.object_indentation_mean * 1e3, ",{:.5f}");
  for (int i = 0; i < 7; ++i) put(r.q[i], ",{:.6f}");
  *p++ = '\n';
  std::fwrite(buf, 1, static_cast<std::size_t>(p - buf), s.file.get());
}

}  // namespace palpate
