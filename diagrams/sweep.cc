#include "diagrams/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "diagrams/exploration_diagram.h"
#include "diagrams/object_spec.h"
#include "diagrams/press_samples.h"
#include "plant/materials.h"
#include "systems/common/text_parse.h"
#include "systems/perception/press_features.h"

namespace palpate {
namespace fs = std::filesystem;
namespace {

// Shortest text that reads back to the same double (fmt's default), with -0 written as 0.
std::string Num(double v) { return fmt::format("{}", v == 0.0 ? 0.0 : v); }

std::string Join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

// Validates s and rethrows a scenario error under the command-line option that set the value.
void Check(const Scenario& s, const std::string& option, const std::string& value) {
  try {
    ValidateScenario(s);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: '{}': {}", option, value, e.what()));
  }
}

std::string ObjectIdPart(const std::string& object) {
  std::string out;
  for (char c : object)
    if (c != ':') out += c;
  return out;
}

// The summary.json fields of results.csv: column name and JSON pointer into ToJson(PressSummary).
struct SummaryColumn {
  const char* name;
  const char* pointer;
};
const SummaryColumn kSummaryColumns[] = {
    {"reached_target", "/reached_target"},
    {"time_to_target_s", "/time_to_target_s"},
    {"contact_time_s", "/contact_time_s"},
    {"align_paused_s", "/align/paused_s"},
    {"align_servo_turn_press_deg", "/align/servo_turn_press_deg"},
    {"align_servo_turn_hold_deg", "/align/servo_turn_hold_deg"},
    {"hold_normal_force_true_N", "/hold/normal_force_true_N"},
    {"hold_normal_force_est_N", "/hold/normal_force_est_N"},
    {"hold_lateral_force_true_N", "/hold/lateral_force_true_N"},
    {"hold_axial_tangential_true_N", "/hold/axial_tangential_true_N"},
    {"hold_facet_tilt_error_deg", "/hold/facet_tilt_error_deg"},
    {"hold_facet_tilt_error_encoders_deg", "/hold/facet_tilt_error_encoders_deg"},
    {"hold_duration_s", "/hold/duration_s"},
    {"indentation_encoder_mm", "/indentation_encoder_mm"},
    {"indentation_encoder_at_5N_mm", "/indentation_encoder_at_5N_mm"},
    {"object_indentation_true_mm", "/object_indentation_true_mm"},
    {"pdc_rise_counts", "/pdc_rise_counts"},
    {"e17_drop_counts", "/e17_drop_counts"},
    {"e7_10_drop_counts", "/e7_10_drop_counts"},
    {"compliance_index", "/compliance_index"},
    {"final_phase", "/final_phase"},
    {"stop_reason", "/stop_reason"},
    {"sim_simulated_s", "/sim/simulated_s"},
    {"sim_wall_s", "/sim/wall_s"},
    {"sim_realtime_factor", "/sim/realtime_factor"},
    {"sim_steps", "/sim/steps"},
    {"sim_rhs_evals", "/sim/rhs_evals"},
    {"sim_rejected_steps", "/sim/rejected_steps"},
    {"sim_restarts", "/sim/restarts"},
};
const char* const kInputColumns[] = {"run_index", "run_id",     "status",         "material",    "modulus_MPa",
                                     "object",    "tilt_a_deg", "tilt_b_deg",     "offset_x_mm", "offset_y_mm",
                                     "repeat",    "seed",       "target_force_N", "integrator",  "rtol"};

std::string JsonText(const nlohmann::json& v) {
  if (v.is_null()) return "nan";  // a number summary.json could not hold (NaN is written as null)
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number()) return Num(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

nlohmann::json SpecJsonOfRuns(const std::vector<SweepRun>& runs, int repeats);

// The hash columns at the end of every results.csv row.
const char* const kHashColumns[] = {"spec_hash", "trace_hash", "row_hash"};

std::string Hex(std::uint64_t h) { return fmt::format("{:016x}", h); }

std::string FileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}'", path.string()));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string FileHash(const fs::path& path) { return Hex(Fnv1a64(FileText(path))); }

// Every field of a resolved scenario except where it came from: two presses with equal JSON are the same press.
nlohmann::json ScenarioJson(const Scenario& s) {
  return {{"material", s.material},
          {"modulus_MPa", s.modulus_MPa},
          {"object", s.object},
          {"thickness_mm", s.thickness_mm},
          {"tilt_deg", {s.tilt_deg[0], s.tilt_deg[1]}},
          {"offset_mm", {s.offset_mm[0], s.offset_mm[1]}},
          {"surface_gap_mm", s.surface_gap_mm},
          {"target_force_N", s.target_force_N},
          {"force_rate_N_per_s", s.force_rate_N_per_s},
          {"hold_s", s.hold_s},
          {"duration_s", s.duration_s},
          {"seed", s.seed},
          {"patches", s.patches},
          {"estimator_frame", s.estimator_frame},
          {"estimator_pdc_fusion", s.estimator_pdc_fusion},
          {"dynamics_patches", s.dynamics_patches},
          {"integrator", s.integrator},
          {"rtol", s.rtol},
          {"atol", s.atol},
          {"max_step", s.max_step},
          {"trace_rate_hz", s.trace_rate_hz},
          {"pac_knot_rate_hz", s.pac_knot_rate_hz},
          {"control_rate_hz", s.control_rate_hz},
          {"servo_step_deg", s.servo_step_deg},
          {"servo_deadband_counts", s.servo_deadband_counts},
          {"align_imbalance", s.align_imbalance},
          {"align_max_wait_s", s.align_max_wait_s},
          {"force_ki", s.force_ki},
          {"force_window_s", s.force_window_s}};
}

// The hash of a row's cells before its row_hash (so an edited cell is seen).
std::string RowHash(const std::vector<std::string>& row) {
  return Hex(Fnv1a64(CsvLine(std::vector<std::string>(row.begin(), row.end() - 1))));
}

// Fills the hash columns of a row whose other cells are set.
void FinishRow(std::vector<std::string>& row, const SweepRun& run, const std::string& trace_hash) {
  row.resize(SweepColumns().size());
  const std::size_t n = row.size();
  row[n - 3] = run.spec_hash;
  row[n - 2] = trace_hash;
  row[n - 1] = RowHash(row);
}

std::vector<std::string> InputFields(const SweepRun& run, const std::string& status) {
  const Scenario& s = run.scenario;
  const double modulus = s.modulus_MPa > 0 ? s.modulus_MPa : ScenarioMaterial(s).youngs_modulus * 1e-6;
  return {fmt::format("{}", run.index),
          run.id,
          status,
          run.material,
          Num(modulus),
          s.object,
          Num(s.tilt_deg[0]),
          Num(s.tilt_deg[1]),
          Num(s.offset_mm[0]),
          Num(s.offset_mm[1]),
          fmt::format("{}", run.repeat),
          fmt::format("{}", run.seed),
          Num(s.target_force_N),
          s.integrator,
          Num(s.rtol)};
}

std::string FormatDuration(double s) {
  if (s < 0 || !std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

// The folder of one run: its id must be one safe path component, and the folder must lie under DIR/runs (also
// after symbolic links are followed) before anything is written into it or deleted.
fs::path RunDir(const fs::path& dir, const SweepRun& run) {
  if (!IsSafePathComponent(run.id))
    throw std::invalid_argument(fmt::format("run id '{}' is not a safe folder name", run.id));
  const fs::path runs = fs::weakly_canonical(dir / "runs");
  const fs::path d = fs::weakly_canonical(runs / run.id);
  if (d.parent_path() != runs)
    throw std::invalid_argument(
        fmt::format("the folder of run '{}' ({}) does not lie under {}", run.id, d.string(), runs.string()));
  return d;
}

// run.json of a finished press: the spec it was run for and the hashes of the files it wrote.
struct RunRecord {
  std::string spec_hash, trace_hash, summary_hash;
};

// The run's run.json; false if there is none. Throws std::runtime_error (naming the file) if it cannot be read.
bool ReadRunRecord(const fs::path& run_dir, RunRecord* r) {
  const fs::path path = run_dir / "run.json";
  if (!fs::exists(path)) return false;
  const nlohmann::json j = ReadJsonFile(path);
  try {
    r->spec_hash = j.at("spec_hash").get<std::string>();
    r->trace_hash = j.at("trace_hash").get<std::string>();
    r->summary_hash = j.at("summary_hash").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(
        fmt::format("{}: fields spec_hash, trace_hash, summary_hash expected ({})", path.string(), e.what()));
  }
  return true;
}

}  // namespace

std::uint64_t Fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::array<double, 2> ParseSweepPair(const std::string& text, const std::string& option) {
  const std::size_t colon = text.find(':');
  auto bad = [&] {
    const char* form = option == "--offsets" ? "X:Y in mm, e.g. 3:-2" : "A:B in degrees, e.g. 10:-5";
    return ParseError(fmt::format("{}: '{}' is not a pair of numbers {}", option, text, form));
  };
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) throw bad();
  std::array<double, 2> out{};
  const std::string parts[2] = {text.substr(0, colon), text.substr(colon + 1)};
  for (int i = 0; i < 2; ++i) {
    try {
      out[i] = ParseDouble(parts[i], option);  // the whole part, finite ("0x10" and "1e400" refused)
    } catch (const ParseError&) { throw bad(); }
  }
  return out;
}

SweepShard ParseSweepShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  SweepShard s;
  auto bad = [&](const std::string& why) {
    return ParseError(fmt::format("--shard: '{}' {} (expected k/K with 1 <= k <= K, e.g. 1/4)", text, why));
  };
  if (slash == std::string::npos) throw bad("is not k/K");
  // Whole decimal numbers ("+1", " 1", "1.0" refused).
  for (const std::string& part : {text.substr(0, slash), text.substr(slash + 1)})
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) throw bad("is not k/K");
  try {
    s.k = static_cast<int>(ParseInteger(text.substr(0, slash), "--shard", 1, 1000000));
    s.K = static_cast<int>(ParseInteger(text.substr(slash + 1), "--shard", 1, 1000000));
  } catch (const ParseError&) { throw bad("is out of range"); }
  if (s.K < 1 || s.k < 1 || s.k > s.K) throw bad("is out of range");
  return s;
}

std::vector<SweepRun> ExpandSweep(const SweepSpec& spec) {
  Scenario base = spec.base;
  if (spec.target_force_N > 0) base.target_force_N = spec.target_force_N;
  if (!spec.integrator.empty()) base.integrator = spec.integrator;
  if (spec.rtol > 0) base.rtol = spec.rtol;
  if (spec.target_force_N < 0) throw std::invalid_argument("--target-force: must be > 0 N");
  if (spec.rtol < 0) throw std::invalid_argument("--rtol: must be > 0");
  Check(spec.base, "--scenario", spec.base.source.empty() ? "defaults" : spec.base.source);
  {
    Scenario s = spec.base;
    s.target_force_N = base.target_force_N;
    Check(s, "--target-force", Num(s.target_force_N));
    s.integrator = base.integrator;
    Check(s, "--integrator", s.integrator);
    s.rtol = base.rtol;
    Check(s, "--rtol", Num(s.rtol));
  }
  if (spec.repeats < 1 || spec.repeats > 100000)
    throw std::invalid_argument(fmt::format("--repeats: {} must be in [1, 100000]", spec.repeats));

  // Materials: (label, name, modulus) with modulus 0 for a named one.
  struct M {
    std::string label, name;
    double modulus;
  };
  std::vector<M> materials;
  for (const auto& m : spec.materials) {
    Scenario s = base;
    s.material = m;
    s.modulus_MPa = 0;
    try {
      MaterialByName(m);
    } catch (const std::exception&) {
      throw std::invalid_argument(
          fmt::format("--materials: unknown material '{}' (allowed: {})", m, Join(KnownMaterialNames())));
    }
    Check(s, "--materials", m);
    materials.push_back({m, m, 0.0});
  }
  for (double e : spec.moduli_MPa) {
    if (!(e > 0) || !std::isfinite(e))
      throw std::invalid_argument(fmt::format("--moduli: '{}' must be a Young's modulus > 0 in MPa (e.g. 1.7)", e));
    Scenario s = base;
    s.modulus_MPa = e;
    Check(s, "--moduli", Num(e));
    materials.push_back({"E=" + Num(e) + "MPa", "", e});
  }
  if (materials.empty())
    materials.push_back(base.modulus_MPa > 0 ? M{"E=" + Num(base.modulus_MPa) + "MPa", "", base.modulus_MPa}
                                             : M{base.material, base.material, 0.0});
  std::vector<std::string> objects = spec.objects.empty() ? std::vector<std::string>{base.object} : spec.objects;
  for (const auto& o : objects) {
    // Strictly (the object's text becomes part of each run's folder name).
    const std::string option = spec.objects.empty() ? "--scenario: field 'object'" : "--objects";
    if (spec.objects.empty()) {
      try {
        ParseObjectSpec(o, fmt::format("{}: field 'object'", base.source.empty() ? "the scenario" : base.source));
      } catch (const ParseError& e) {
        throw std::runtime_error(e.what());  // a bad scenario file, not a bad option
      }
    } else {
      ParseObjectSpec(o, option);
    }
    Scenario s = base;
    s.object = o;
    Check(s, option, o);
  }
  auto tilts = spec.tilts_deg.empty() ? std::vector<std::array<double, 2>>{{base.tilt_deg[0], base.tilt_deg[1]}}
                                      : spec.tilts_deg;
  for (const auto& t : tilts) {
    Scenario s = base;
    s.tilt_deg[0] = t[0], s.tilt_deg[1] = t[1];
    Check(s, "--tilts", Num(t[0]) + ":" + Num(t[1]));
  }
  auto offsets = spec.offsets_mm.empty() ? std::vector<std::array<double, 2>>{{base.offset_mm[0], base.offset_mm[1]}}
                                         : spec.offsets_mm;
  for (const auto& x : offsets) {
    Scenario s = base;
    s.offset_mm[0] = x[0], s.offset_mm[1] = x[1];
    Check(s, "--offsets", Num(x[0]) + ":" + Num(x[1]));
  }

  std::vector<SweepRun> runs;
  std::set<std::string> ids;
  for (const M& m : materials)
    for (const auto& o : objects)
      for (const auto& t : tilts)
        for (const auto& x : offsets)
          for (int r = 0; r < spec.repeats; ++r) {
            SweepRun run;
            run.index = static_cast<int>(runs.size());
            run.material = m.label;
            run.repeat = r;
            run.scenario = base;
            Scenario& s = run.scenario;
            s.material = m.modulus > 0 ? base.material : m.name;
            s.modulus_MPa = m.modulus;
            s.object = o;
            s.tilt_deg[0] = t[0], s.tilt_deg[1] = t[1];
            s.offset_mm[0] = x[0], s.offset_mm[1] = x[1];
            const std::string mat = m.modulus > 0 ? "modulus_MPa=" + Num(m.modulus) : "material=" + m.name;
            run.canonical = fmt::format("{};object={};tilt_deg={},{};offset_mm={},{};repeat={}", mat, o, Num(t[0]),
                                        Num(t[1]), Num(x[0]), Num(x[1]), r);
            // Folded to 32 bits so that `palpate press --seed` can replay the run.
            const std::uint64_t h = Fnv1a64(run.canonical);
            run.seed = (h ^ (h >> 32)) & 0xffffffffULL;
            s.seed = run.seed;
            run.id = fmt::format("{}.{}.t{}_{}.o{}_{}.r{}", m.modulus > 0 ? "E" + Num(m.modulus) + "MPa" : m.name,
                                 ObjectIdPart(o), Num(t[0]), Num(t[1]), Num(x[0]), Num(x[1]), r);
            if (!IsSafePathComponent(run.id))
              throw std::invalid_argument(
                  fmt::format("run id '{}' (from its material, object, tilt and offset) is "
                              "not a safe folder name",
                              run.id));
            if (!ids.insert(run.id).second)
              throw std::invalid_argument(
                  fmt::format("the sweep has run '{}' twice: is a value listed twice in "
                              "--materials/--moduli/--objects/--tilts/--offsets?",
                              run.id));
            runs.push_back(std::move(run));
          }
  // Each run's spec hash: the sweep's settings and the run's resolved scenario. A run folder or results row with
  // another hash belongs to another press, whatever its id says.
  const nlohmann::json sweep = SpecJsonOfRuns(runs, spec.repeats);
  for (SweepRun& run : runs) {
    const nlohmann::json j = {{"sweep", sweep},
                              {"run",
                               {{"index", run.index},
                                {"id", run.id},
                                {"material", run.material},
                                {"repeat", run.repeat},
                                {"canonical", run.canonical}}},
                              {"scenario", ScenarioJson(run.scenario)}};
    run.spec_hash = Hex(Fnv1a64(j.dump()));
  }
  return runs;
}

std::vector<SweepRun> ShardRuns(const std::vector<SweepRun>& runs, SweepShard shard) {
  if (shard.K < 1 || shard.k < 1 || shard.k > shard.K)
    throw std::invalid_argument(
        fmt::format("--shard: {}/{} is out of range (expected k/K with 1 <= k <= K)", shard.k, shard.K));
  std::vector<SweepRun> out;
  for (const auto& r : runs)
    if (r.index % shard.K == shard.k - 1) out.push_back(r);
  return out;
}

nlohmann::json SweepSpecToJson(const SweepSpec& spec) { return SpecJsonOfRuns(ExpandSweep(spec), spec.repeats); }

namespace {

nlohmann::json SpecJsonOfRuns(const std::vector<SweepRun>& runs, int repeats) {
  // The axes as expanded (defaults filled in, so "--tilts 0:0" and no --tilts are the same sweep) and the base
  // scenario's other fields, so that a resumed sweep with, say, another hold time is refused.
  const Scenario& b = runs.front().scenario;
  auto unique = [&](auto value) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : runs) {
      const nlohmann::json v = value(r);
      if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
    }
    return out;
  };
  nlohmann::json j;
  j["materials"] = unique([](const SweepRun& r) { return r.material; });
  j["objects"] = unique([](const SweepRun& r) { return r.scenario.object; });
  j["tilts_deg"] = unique([](const SweepRun& r) {
    return std::vector<double>{r.scenario.tilt_deg[0], r.scenario.tilt_deg[1]};
  });
  j["offsets_mm"] = unique([](const SweepRun& r) {
    return std::vector<double>{r.scenario.offset_mm[0], r.scenario.offset_mm[1]};
  });
  j["repeats"] = repeats;
  j["runs"] = runs.size();
  // Every scenario field but the axes' (the runs' own inputs and seeds).
  j["scenario"] = ScenarioToJson(b, {"material", "modulus_MPa", "object", "tilt_deg", "offset_mm", "seed"});
  return j;
}

}  // namespace

const std::vector<std::string>& SweepColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c(std::begin(kInputColumns), std::end(kInputColumns));
    for (const auto& s : kSummaryColumns) c.push_back(s.name);
    for (const auto& f : PressFeatures::Names()) c.push_back(f);
    for (const char* h : kHashColumns) c.push_back(h);
    return c;
  }();
  return columns;
}

const std::vector<std::string>& SweepWallClockColumns() {
  // row_hash too: it hashes the row's cells, the wall-clock ones included.
  static const std::vector<std::string> columns = {"sim_wall_s", "sim_realtime_factor", "row_hash"};
  return columns;
}

std::string SweepRowHash(const std::vector<std::string>& row) { return row.empty() ? "" : RowHash(row); }

std::vector<std::string> SweepResultRow(const SweepRun& run, const std::string& run_dir) {
  const nlohmann::json j = ReadJsonFile(fs::path(run_dir) / "summary.json");
  std::vector<std::string> row = InputFields(run, "ok");
  for (const auto& c : kSummaryColumns) {
    const nlohmann::json::json_pointer ptr(c.pointer);
    if (!j.contains(ptr))
      throw std::runtime_error(fmt::format("{}/summary.json: field '{}' missing", run_dir, c.pointer + 1));
    row.push_back(JsonText(j.at(ptr)));
  }
  const fs::path trace = fs::path(run_dir) / "trace.csv";
  const std::vector<TraceRow> rows = ReadTraceCsv(trace.string());
  const PressFeatures f = ComputePressFeatures(ToPressSamples(rows), run.scenario.target_force_N);
  for (double v : f.Values()) row.push_back(Num(v));
  FinishRow(row, run, FileHash(trace));
  return row;
}

SweepReport RunSweep(const SweepSpec& spec, const std::string& out_dir, const SweepOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SweepRun> all = ExpandSweep(spec);
  const std::vector<SweepRun> runs = ShardRuns(all, options.shard);
  const fs::path dir(out_dir);
  fs::create_directories(dir / "runs");

  // sweep.json: a directory holds one sweep (one shard of it).
  nlohmann::json meta = {{"spec", SweepSpecToJson(spec)},
                         {"shard", fmt::format("{}/{}", options.shard.k, options.shard.K)}};
  meta["spec_hash"] = Hex(Fnv1a64(meta["spec"].dump()));
  if (fs::exists(dir / "sweep.json")) {
    const nlohmann::json old = ReadJsonFile(dir / "sweep.json");
    // Name what differs: the shard, an axis or a scenario field.
    std::vector<std::string> diffs;
    const nlohmann::json diff = nlohmann::json::diff(old, meta);
    for (const auto& d : diff) {
      const std::string path = d.value("path", "");
      const nlohmann::json::json_pointer ptr(path);
      diffs.push_back(fmt::format("{}: {} then, {} now", path, old.contains(ptr) ? old.at(ptr).dump() : "none",
                                  meta.contains(ptr) ? meta.at(ptr).dump() : "none"));
      if (diffs.size() == 4) break;
    }
    if (!diffs.empty())
      throw std::invalid_argument(
          fmt::format("{}/sweep.json holds another sweep ({}): resume with the same options "
                      "or use a new --out",
                      out_dir, Join(diffs, "; ")));
  }

  // The run folders already there. One that records another spec (sweep.json deleted or replaced, then the sweep
  // started with other options) is refused before anything is written or deleted: its press is not this run's.
  // A finished press whose trace or summary changed since is run again; a row is only ever built from the press
  // of its own spec.
  std::map<std::string, RunRecord> done;  // by run id: presses of this spec whose files are as they were written
  {
    std::vector<std::string> foreign;
    for (const SweepRun& run : runs) {
      const fs::path run_dir = RunDir(dir, run);
      RunRecord rec;
      try {
        if (!ReadRunRecord(run_dir, &rec)) continue;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "sweep: %s: %s: running it again\n", run.id.c_str(), e.what());
        continue;
      }
      if (rec.spec_hash != run.spec_hash) {
        foreign.push_back(
            fmt::format("{}/run.json (spec_hash {}, this run's {})", run_dir.string(), rec.spec_hash, run.spec_hash));
        continue;
      }
      try {
        if (FileHash(run_dir / "trace.csv") != rec.trace_hash || FileHash(run_dir / "summary.json") != rec.summary_hash)
          throw std::runtime_error("its trace.csv or summary.json changed after the press");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "sweep: %s: %s: running it again\n", run.id.c_str(), e.what());
        continue;
      }
      done.emplace(run.id, rec);
    }
    if (!foreign.empty())
      throw std::invalid_argument(
          fmt::format("{} holds {} press{} of another spec (other options or scenario), e.g. "
                      "{}: resume with the options it was run with or use a new --out",
                      out_dir, foreign.size(), foreign.size() == 1 ? "" : "es", foreign.front()));
  }
  if (!fs::exists(dir / "sweep.json")) WriteFileAtomically(dir / "sweep.json", meta.dump(2) + "\n");

  // Rows already written are kept only if they are the row of this spec's press as it is on disk (run index,
  // spec hash, trace hash and the row's own hash of its cells all match); any other row of a finished press is
  // rebuilt from its folder. Failed rows are dropped (the run is retried).
  const std::string header = CsvLine(SweepColumns());
  std::map<std::string, std::vector<std::string>> kept;  // by run id
  if (fs::exists(dir / "results.csv")) {
    const SweepTable old = ReadSweepTable((dir / "results.csv").string());
    if (old.header != SweepColumns())
      throw std::invalid_argument(
          fmt::format("{}/results.csv has other columns than this version of palpate "
                      "writes; move it away to resume",
                      out_dir));
    const int id_col = old.Column("run_id"), status_col = old.Column("status");
    for (const auto& r : old.rows)
      if (r[status_col] == "ok" && done.count(r[id_col])) kept.emplace(r[id_col], r);
  }
  SweepReport report;
  report.total = static_cast<int>(runs.size());
  std::map<int, std::vector<std::string>> rows;  // by run index
  std::vector<const SweepRun*> todo;
  const std::size_t n_columns = SweepColumns().size();
  for (const SweepRun& run : runs) {
    const auto rec = done.find(run.id);
    if (rec != done.end()) {
      const fs::path run_dir = RunDir(dir, run);
      const auto it = kept.find(run.id);
      if (it != kept.end()) {
        const std::vector<std::string>& r = it->second;
        if (r[0] == std::to_string(run.index) && r[n_columns - 3] == run.spec_hash &&
            r[n_columns - 2] == rec->second.trace_hash && r[n_columns - 1] == RowHash(r)) {
          rows[run.index] = r;
          ++report.skipped;
          continue;
        }
        std::fprintf(stderr, "sweep: %s: its results.csv row does not match its press (edited?): rebuilt from %s\n",
                     run.id.c_str(), run_dir.c_str());
      }
      try {
        rows[run.index] = SweepResultRow(run, run_dir.string());
        ++report.skipped;
        ++report.rebuilt;
        continue;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "sweep: %s cannot be read back (%s): running it again\n", run.id.c_str(), e.what());
      }
    }
    todo.push_back(&run);
  }
  std::string text = header;
  for (const auto& [index, r] : rows) text += CsvLine(r);
  WriteFileAtomically(dir / "results.csv", text);
  WriteFileAtomically(dir / "failures.csv", "run_index,run_id,error\n");

  std::FILE* results = std::fopen((dir / "results.csv").c_str(), "a");
  std::FILE* failures = std::fopen((dir / "failures.csv").c_str(), "a");
  if (!results || !failures) {
    if (results) std::fclose(results);
    if (failures) std::fclose(failures);
    throw std::runtime_error(fmt::format("cannot append to {}/results.csv or failures.csv", out_dir));
  }
  const SweepPressFunction press =
      options.press ? options.press : [](const Scenario& s, const std::string& d) { RunPress(s, d); };
  std::mutex mutex;
  std::atomic<int> next{0};
  double press_total_s = 0;  // guarded by mutex
  const int jobs = std::max(1, options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  const std::string shard_text =
      options.shard.K > 1 ? fmt::format(" [shard {}/{}]", options.shard.k, options.shard.K) : "";
  if (options.progress)
    std::fprintf(stderr, "sweep%s: %d runs, %d already done, %d to run on %d thread%s into %s\n", shard_text.c_str(),
                 report.total, report.skipped, static_cast<int>(todo.size()), jobs, jobs == 1 ? "" : "s",
                 out_dir.c_str());
  auto worker = [&] {
    for (int i = next++; i < static_cast<int>(todo.size()); i = next++) {
      const SweepRun& run = *todo[i];
      const auto start = std::chrono::steady_clock::now();
      std::vector<std::string> row;
      std::string error;
      fs::path run_dir;
      try {
        run_dir = RunDir(dir, run);
        fs::remove_all(run_dir);  // a press cut short by a crash or a failure leaves a partial trace
        press(run.scenario, run_dir.string());
        row = SweepResultRow(run, run_dir.string());
        // Last: the record that the folder holds this spec's finished press, with the hashes of what it wrote.
        const nlohmann::json rec = {{"run_id", run.id},
                                    {"run_index", run.index},
                                    {"spec_hash", run.spec_hash},
                                    {"trace_hash", row[n_columns - 2]},
                                    {"summary_hash", FileHash(run_dir / "summary.json")}};
        WriteFileAtomically(run_dir / "run.json", rec.dump(2) + "\n");
      } catch (const std::exception& e) {
        error = e.what();
        std::replace(error.begin(), error.end(), '\n', ' ');  // one line per failure in failures.csv
        row = InputFields(run, "failed");
        FinishRow(row, run, "");
        std::error_code ignored;
        if (!run_dir.empty()) fs::remove(run_dir / "run.json", ignored);  // so that a resume retries it
      }
      const double press_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard<std::mutex> lock(mutex);
      std::fputs(CsvLine(row).c_str(), results);
      std::fflush(results);
      if (!error.empty()) {
        std::fputs(CsvLine({std::to_string(run.index), run.id, error}).c_str(), failures);
        std::fflush(failures);
        ++report.failed;
      }
      rows[run.index] = std::move(row);
      ++report.ran;
      if (options.progress) {
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const int left = static_cast<int>(todo.size()) - report.ran;
        // Presses left times the mean press so far, shared by the workers (elapsed / done overestimates it while
        // the first presses of every worker are still running).
        press_total_s += press_s;
        const double eta = press_total_s / report.ran * left / std::max(1, std::min(jobs, left));
        std::fprintf(stderr, "sweep%s: %d/%d done, %d failed, %s elapsed, ETA %s  (%s %s in %.1f s%s%s)\n",
                     shard_text.c_str(), report.skipped + report.ran, report.total, report.failed,
                     FormatDuration(wall).c_str(), FormatDuration(eta).c_str(), run.id.c_str(),
                     error.empty() ? "ok" : "FAILED", press_s, error.empty() ? "" : ": ", error.c_str());
        std::fflush(stderr);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, std::max<std::size_t>(1, todo.size())); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::fclose(results);
  std::fclose(failures);

  // The finished table in run order.
  text = header;
  for (const auto& [index, r] : rows) text += CsvLine(r);
  WriteFileAtomically(dir / "results.csv", text);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace palpate
