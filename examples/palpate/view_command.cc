// `palpate view DIR [--out FILE.html]`: one self-contained HTML page of a press or deploy folder (docs/viewer.md).
// It reads DIR/trace.csv (required), DIR/summary.json and DIR/view.json (a simulated press's true poses, object and
// skin load; diagrams/view_frames.h), keeps at most 60 rows per simulated second, and writes the page: the viewer's
// HTML, CSS and bundled JavaScript (three.js included) from the viewer asset folder, with the data inlined as JSON.
// Nothing is fetched when the page is opened. What the folder lacks is listed on the page.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "diagrams/view_frames.h"
#include "examples/palpate/commands.h"
#include "systems/common/text_parse.h"
#include "systems/controllers/exploration_supervisor.h"
#include "systems/robot/wam_parameters.h"
#include "systems/sensors/biotac_geometry.h"

#ifndef PALPATE_VIEWER_DIR
#define PALPATE_VIEWER_DIR ""
#endif

namespace palpate {
namespace {

namespace fs = std::filesystem;

struct ViewOptions {
  std::string dir, out;
  double max_rate_hz = 60.0;
};

std::string ReadText(const fs::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("palpate view: cannot read {} '{}'", what, path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The trace's numeric columns the page uses, by name; every other column (text ones such as phase_name
// included) is skipped.
bool Wanted(const std::string& name) {
  static const std::set<std::string> names = [] {
    std::set<std::string> n = {"t_s",
                               "PDC",
                               "phase",
                               "stop_reason",
                               "F_normal_true",
                               "F_lateral_true",
                               "Fx_ref",
                               "Fy_ref",
                               "Fz_ref",
                               "F_est_Px",
                               "F_est_Py",
                               "F_est_Pz",
                               "F_des_Pz",
                               "force_N",
                               "true_normal_force_N",
                               "indentation_encoder_mm",
                               "object_indentation_max_mm",
                               "tilt_error_deg"};
    for (int i = 1; i <= 19; ++i) n.insert(fmt::format("E{}", i));
    for (int i = 1; i <= 7; ++i) n.insert(fmt::format("q{}", i));
    return n;
  }();
  return names.count(name) > 0;
}

struct Trace {
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;
  const std::vector<double>* get(const std::string& name) const {
    auto it = columns.find(name);
    return it == columns.end() ? nullptr : &it->second;
  }
};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

Trace ReadTrace(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("palpate view: cannot read the trace '{}'", path.string()));
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw std::runtime_error(fmt::format("palpate view: {}: empty file, no header line", path.string()));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitCsv(line);
  Trace t;
  std::vector<std::vector<double>*> target(header.size(), nullptr);
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (!Wanted(header[c])) continue;
    if (t.columns.count(header[c]))
      throw std::runtime_error(fmt::format("palpate view: {}:1: column '{}' appears twice", path.string(), header[c]));
    target[c] = &t.columns[header[c]];
  }
  if (!t.get("t_s")) throw std::runtime_error(fmt::format("palpate view: {}:1: no t_s column", path.string()));
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != header.size())
      throw std::runtime_error(fmt::format("palpate view: {}:{}: {} cells, the header has {}", path.string(), line_no,
                                           cells.size(), header.size()));
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (target[c])
        target[c]->push_back(ParseDouble(cells[c], fmt::format("{}:{} column {}", path.string(), line_no, header[c])));
    ++t.rows;
  }
  const std::vector<double>& time = *t.get("t_s");
  for (std::size_t i = 1; i < time.size(); ++i)
    if (!(time[i] > time[i - 1]))
      throw std::runtime_error(fmt::format("palpate view: {}:{}: t_s {} does not increase (previous {})", path.string(),
                                           i + 2, time[i], time[i - 1]));
  if (t.rows == 0) throw std::runtime_error(fmt::format("palpate view: {}: no rows", path.string()));
  return t;
}

double R(double v, double scale) { return std::round(v * scale) / scale; }

// A column subsampled at rows `keep`, rounded; nullptr column: no entry.
void PutSeries(nlohmann::json* series, const char* name, const std::vector<double>* column,
               const std::vector<int>& keep, double scale) {
  if (!column) return;
  nlohmann::json a = nlohmann::json::array();
  for (int i : keep) a.push_back(R((*column)[i], scale));
  (*series)[name] = std::move(a);
}

// The environment's PALPATE_VIEWER_DIR, else the build tree's viewer folder (compiled in), else the installed one:
// share/palpate/viewer next to the program's bin/ (cmake --install, docs/install.md).
fs::path ViewerDir() {
  if (const char* env = std::getenv("PALPATE_VIEWER_DIR"); env && *env) return env;
  const fs::path built = PALPATE_VIEWER_DIR;
  if (!built.empty() && fs::exists(built / "viewer.bundle.js")) return built;
  std::error_code ec;
  const fs::path installed =
      fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path() / "share" / "palpate" / "viewer";
  if (!ec && fs::exists(installed / "viewer.bundle.js")) return installed;
  return built;
}

// The data object the page reads (docs/viewer.md lists its fields).
nlohmann::json MakePageData(const ViewOptions& o, const Trace& trace, const nlohmann::json* summary,
                            const nlohmann::json* frames) {
  nlohmann::json d;
  std::vector<std::string> missing, notes;
  const std::vector<int> keep = SubsampleRows(*trace.get("t_s"), o.max_rate_hz);
  d["folder"] = fs::absolute(o.dir).lexically_normal().string();
  d["trace_rows"] = trace.rows;
  d["max_rate_hz"] = o.max_rate_hz;
  if (summary)
    d["summary"] = *summary;
  else
    missing.push_back("summary.json (no material, pose or results)");
  nlohmann::json& s = d["series"];
  PutSeries(&s, "t", trace.get("t_s"), keep, 1e4);
  // The true normal force: a simulated press's F_normal_true, an emulated deploy's true_normal_force_N.
  const std::vector<double>* f_true =
      trace.get("F_normal_true") ? trace.get("F_normal_true") : trace.get("true_normal_force_N");
  PutSeries(&s, "F_true", f_true, keep, 1e5);
  PutSeries(&s, "F_est", trace.get("F_est_Pz") ? trace.get("F_est_Pz") : trace.get("force_N"), keep, 1e5);
  PutSeries(&s, "F_des", trace.get("F_des_Pz"), keep, 1e5);
  PutSeries(&s, "indent_enc_mm", trace.get("indentation_encoder_mm"), keep, 1e5);
  PutSeries(&s, "indent_obj_mm", trace.get("object_indentation_max_mm"), keep, 1e5);
  PutSeries(&s, "PDC", trace.get("PDC"), keep, 1);
  PutSeries(&s, "E17", trace.get("E17"), keep, 1);
  PutSeries(&s, "tilt_error_deg", trace.get("tilt_error_deg"), keep, 1e4);
  if (!f_true) missing.push_back("the true contact force (F_normal_true)");
  if (!trace.get("F_est_Pz") && !trace.get("force_N")) missing.push_back("the estimated force (F_est_Pz)");
  if (!trace.get("indentation_encoder_mm")) missing.push_back("the encoder indentation");
  if (!trace.get("PDC")) missing.push_back("PDC");
  if (!trace.get("E17")) missing.push_back("the electrodes (E1..E19)");
  // The supervisor's phase, as names.
  if (const auto* phase = trace.get("phase")) {
    nlohmann::json names = nlohmann::json::array();
    for (int i : keep) names.push_back(PhaseName((*phase)[i]));
    d["phase"] = std::move(names);
  } else {
    missing.push_back("the supervisor's phase");
  }
  // Electrodes: the change from rest (the mean of the rows of the first 0.5 s, as the press summary takes it).
  bool electrodes = true;
  for (int e = 1; e <= 19; ++e) electrodes = electrodes && trace.get(fmt::format("E{}", e));
  if (electrodes) {
    const std::vector<double>& t = *trace.get("t_s");
    nlohmann::json rest = nlohmann::json::array(), delta = nlohmann::json::array();
    std::vector<double> rest_v(19, 0.0);
    for (int e = 0; e < 19; ++e) {
      const std::vector<double>& E = *trace.get(fmt::format("E{}", e + 1));
      int n = 0;
      for (std::size_t i = 0; i < t.size() && (t[i] <= t[0] + 0.5 || n == 0); ++i, ++n) rest_v[e] += E[i];
      rest_v[e] /= n;
      rest.push_back(R(rest_v[e], 10));
    }
    for (int i : keep)
      for (int e = 0; e < 19; ++e) delta.push_back(R((*trace.get(fmt::format("E{}", e + 1)))[i] - rest_v[e], 10));
    d["electrodes"] = {{"rest", rest}, {"delta", delta}};
  }
  // BioTac geometry in B: the electrodes, the facet frame, the core.
  const WamConfig config = DefaultWamConfig();
  {
    nlohmann::json pos = nlohmann::json::array(), nrm = nlohmann::json::array();
    for (int e = 0; e < 19; ++e)
      for (int k = 0; k < 3; ++k) {
        pos.push_back(R(BioTacGeometry::electrode_position(e)[k], 1e7));
        nrm.push_back(R(BioTacGeometry::electrode_normal(e)[k], 1e4));
      }
    const Eigen::Isometry3d X_BP = BioTacGeometry::X_BP();
    const Eigen::Quaterniond q(X_BP.linear());
    d["biotac"] = {
        {"electrode_position_B_m", pos},
        {"electrode_normal_B", nrm},
        {"X_BP", {X_BP.translation().x(), X_BP.translation().y(), X_BP.translation().z(), q.w(), q.x(), q.y(), q.z()}},
        {"core_radius_m", config.biotac.core_radius},
        {"skin_thickness_m", config.biotac.skin_thickness},
        {"length_m", config.biotac.length}};
    d["finger"] = {{"inner_length_m", config.finger.A2}, {"distal_length_m", config.finger.A3}};
  }
  // Forces in the facet frame P: true (the trace's force in B turned into P) and estimated.
  const auto *fx = trace.get("Fx_ref"), *fy = trace.get("Fy_ref"), *fz = trace.get("Fz_ref");
  if (fx && fy && fz) {
    const Eigen::Matrix3d R_PB = BioTacGeometry::R_BP().transpose();
    nlohmann::json a = nlohmann::json::array();
    for (int i : keep) {
      const Eigen::Vector3d F_P = R_PB * Eigen::Vector3d((*fx)[i], (*fy)[i], (*fz)[i]);
      for (int k = 0; k < 3; ++k) a.push_back(R(F_P[k], 1e4));
    }
    d["force_true_P"] = std::move(a);
  }
  const auto *ex = trace.get("F_est_Px"), *ey = trace.get("F_est_Py"), *ez = trace.get("F_est_Pz");
  if (ex && ey && ez) {
    nlohmann::json a = nlohmann::json::array();
    for (int i : keep)
      for (const auto* c : {ex, ey, ez}) a.push_back(R((*c)[i], 1e4));
    d["force_est_P"] = std::move(a);
  }
  // The arm: link angles from view.json (the links' true side), else the trace's encoder angles.
  std::vector<Eigen::Matrix<double, 7, 1>> q(keep.size(), Eigen::Matrix<double, 7, 1>::Zero());
  std::string arm_source;
  const std::vector<double>& t = *trace.get("t_s");
  std::vector<int> frame_of(keep.size(), -1);  // the view.json frame at each page frame
  if (frames) {
    const nlohmann::json& f = (*frames)["frames"];
    std::size_t j = 0;
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const double tk = t[keep[k]];
      while (j + 1 < f.size() && std::abs(f[j + 1]["t"].get<double>() - tk) <= std::abs(f[j]["t"].get<double>() - tk))
        ++j;
      if (f.empty() || std::abs(f[j]["t"].get<double>() - tk) > 0.5 / o.max_rate_hz) continue;
      frame_of[k] = static_cast<int>(j);
      for (int i = 0; i < 7; ++i) q[k][i] = f[j]["q"][i].get<double>();
    }
    arm_source = "the links' true pose (view.json: the encoders' angles corrected to the true BioTac pose)";
  } else if (trace.get("q1")) {
    for (std::size_t k = 0; k < keep.size(); ++k)
      for (int i = 0; i < 7; ++i) q[k][i] = (*trace.get(fmt::format("q{}", i + 1)))[keep[k]];
    arm_source = "the encoders' joint angles (trace.csv q1..q7; the true link pose is not recorded here)";
    missing.push_back("view.json: the true poses, the object and the skin's load (only a simulated press writes it)");
  } else {
    missing.push_back("the arm's joint angles (no q1..q7 and no view.json)");
  }
  if (!arm_source.empty()) {
    ArmBodies bodies(config);
    nlohmann::json poses = nlohmann::json::array();
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const std::vector<Eigen::Isometry3d> X = bodies.Poses(q[k]);
      for (std::size_t b = 0; b < X.size(); ++b) {
        Eigen::Isometry3d Xb = X[b];
        // The BioTac at its recorded true pose where view.json has it (the IK lands within its error of it).
        if (bodies.names[b] == "biotac" && frame_of[k] >= 0) {
          const nlohmann::json& p = (*frames)["frames"][frame_of[k]]["X_WB"];
          Xb.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
          Xb.linear() =
              Eigen::Quaterniond(p[3].get<double>(), p[4].get<double>(), p[5].get<double>(), p[6].get<double>())
                  .normalized()
                  .toRotationMatrix();
        }
        const Eigen::Quaterniond r(Xb.linear());
        for (double v : {Xb.translation().x(), Xb.translation().y(), Xb.translation().z()}) poses.push_back(R(v, 1e6));
        for (double v : {r.w(), r.x(), r.y(), r.z()}) poses.push_back(R(v, 1e5));
      }
    }
    d["arm"] = {{"names", bodies.names}, {"poses", std::move(poses)}, {"source", arm_source}};
  }
  if (frames) {
    d["mesh"] = (*frames)["mesh"];
    d["object"] = (*frames)["object"];
    nlohmann::json patches = nlohmann::json::array(), f_model = nlohmann::json::array();
    for (std::size_t k = 0; k < keep.size(); ++k) {
      if (frame_of[k] < 0) {
        patches.push_back(nlohmann::json::array());
        f_model.push_back(nullptr);
        continue;
      }
      const nlohmann::json& f = (*frames)["frames"][frame_of[k]];
      patches.push_back(f["patches"]);
      f_model.push_back(f["F_model_N"]);
    }
    d["patches"] = std::move(patches);
    d["series"]["F_model"] = std::move(f_model);
    notes.push_back(
        "Skin pressures and the object's indentation are the plant's skin contact solved again at each "
        "frame's true pose, at rest (no damping, no shear); F_model is its normal force.");
  } else {
    missing.push_back("the object and its deformation");
    missing.push_back("the skin patches' pressures");
  }
  d["missing"] = missing;
  d["notes"] = notes;
  return d;
}

// The page: the template's placeholders replaced by the CSS, the script and the data. A "</" in the data (a
// folder name, say) would end the script element: it is written as "<\/", which JSON reads back unchanged.
std::string MakePage(const fs::path& assets, const nlohmann::json& data) {
  std::string page = ReadText(assets / "index.html", "the viewer's page template");
  const std::string css = ReadText(assets / "viewer.css", "the viewer's style sheet");
  std::string js = ReadText(assets / "viewer.bundle.js", "the viewer's script bundle");
  // The same for the script: inside its strings and comments "<\/" reads as "</".
  for (std::size_t p = js.find("</script"); p != std::string::npos; p = js.find("</script", p + 3))
    js.replace(p, 2, "<\\/");
  std::string json = data.dump();
  for (std::size_t p = json.find("</"); p != std::string::npos; p = json.find("</", p + 3)) json.replace(p, 2, "<\\/");
  auto replace = [&](const std::string& key, const std::string& with) {
    const std::size_t p = page.find(key);
    if (p == std::string::npos)
      throw std::runtime_error(
          fmt::format("palpate view: the page template {} has no {}", (assets / "index.html").string(), key));
    page.replace(p, key.size(), with);
  };
  replace("/*PALPATE_STYLE*/", css);
  replace("/*PALPATE_DATA*/", json);
  replace("/*PALPATE_SCRIPT*/", js);
  return page;
}

int RunView(const ViewOptions& o) {
  const fs::path dir(o.dir);
  const fs::path trace_path = dir / "trace.csv";
  if (!fs::exists(trace_path))
    throw std::runtime_error(
        fmt::format("palpate view: {} has no trace.csv (a press or deploy folder has one)", dir.string()));
  const fs::path assets = ViewerDir();
  if (assets.empty() || !fs::exists(assets / "viewer.bundle.js"))
    throw std::runtime_error(
        fmt::format("palpate view: the viewer's assets are not at '{}' (built by the viewer "
                    "target once `npm ci` has run in viewer/: ./dev.sh build; or set "
                    "PALPATE_VIEWER_DIR)",
                    assets.string()));
  const Trace trace = ReadTrace(trace_path);
  nlohmann::json summary, frames;
  bool has_summary = false, has_frames = false;
  for (auto [name, json, flag] :
       {std::tuple{"summary.json", &summary, &has_summary}, std::tuple{"view.json", &frames, &has_frames}}) {
    const fs::path p = dir / name;
    if (!fs::exists(p)) continue;
    try {
      *json = nlohmann::json::parse(ReadText(p, name));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(fmt::format("palpate view: {}: not valid JSON: {}", p.string(), e.what()));
    }
    *flag = true;
  }
  if (has_frames) {
    if (!frames.is_object() || frames.value("format", "") != kViewFramesFormat || !frames["frames"].is_array() ||
        !frames["mesh"].is_object() || !frames["object"].is_object())
      throw std::runtime_error(fmt::format("palpate view: {}: not a '{}' file (format, mesh, object, frames)",
                                           (dir / "view.json").string(), kViewFramesFormat));
  }
  const nlohmann::json data = MakePageData(o, trace, has_summary ? &summary : nullptr, has_frames ? &frames : nullptr);
  const std::string page = MakePage(assets, data);
  const fs::path out = o.out.empty() ? dir / "view.html" : fs::path(o.out);
  {
    std::ofstream f(out, std::ios::binary);
    f << page;
    if (!f) throw std::runtime_error(fmt::format("palpate view: cannot write '{}'", out.string()));
  }
  fmt::print("palpate view: wrote {} ({:.1f} MB, {} frames of {} trace rows){}\n", out.string(), page.size() / 1e6,
             data["series"]["t"].size(), trace.rows,
             data["missing"].empty() ? "" : fmt::format("; missing: {}", fmt::join(data["missing"], "; ")));
  return 0;
}

}  // namespace

void RegisterViewCommand(CLI::App& app, CommandRegistry* registry) {
  static ViewOptions o;
  auto* v = app.add_subcommand("view",
                               "one self-contained HTML page (3D, plots, timeline) of a press or deploy "
                               "folder; opens offline");
  v->add_option("dir", o.dir, "the folder: trace.csv, and summary.json, view.json where present")
      ->required()
      ->check(CLI::ExistingDirectory);
  v->add_option("--out", o.out, "the page to write (default DIR/view.html)");
  v->add_option("--max-rate", o.max_rate_hz, "frames per simulated second at most (default 60)")
      ->check(CLI::Range(1.0, 1000.0));
  registry->Add(v, [] { return RunView(o); });
}

std::string WriteViewPage(const std::string& dir) {
  ViewOptions o;
  o.dir = dir;
  RunView(o);
  return (fs::path(dir) / "view.html").string();
}

}  // namespace palpate
