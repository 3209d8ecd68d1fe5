#include "diagrams/scenario.h"

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "plant/materials.h"
#include "plant/wam_multibody.h"
#include "systems/analysis/integrator.h"
#include "systems/sensors/biotac_sensor.h"

namespace palpate {
namespace {

std::string Where(const std::string& file, const YAML::Node& node) {
  return fmt::format("{}:{}", file, node.Mark().line + 1);
}

template <typename T>
T Read(const std::string& file, const std::string& key, const YAML::Node& node, const char* type) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(fmt::format("{}: field '{}': expected {}, got '{}'", Where(file, node), key, type,
                                            node.IsScalar() ? node.Scalar() : "a list or map"));
  }
}

void ReadPair(const std::string& file, const std::string& key, const YAML::Node& node, double out[2]) {
  if (!node.IsSequence() || node.size() != 2)
    throw std::invalid_argument(fmt::format("{}: field '{}': expected a list of two numbers, e.g. [10, -5]",
                                            Where(file, node), key));
  out[0] = Read<double>(file, key, node[0], "a number");
  out[1] = Read<double>(file, key, node[1], "a number");
}

}  // namespace

std::string ObjectSyntaxHelp() {
  return "slab | sphere:R | cylinder:R | lump:R:D (R = radius in mm, D = depth of a rigid lump's centre in mm)";
}

Scenario LoadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open the scenario file", path));
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("{}:{}: malformed YAML: {}", path, e.mark.line + 1, e.msg));
  }
  Scenario s;
  s.source = path;
  if (root.IsNull()) return s;
  if (!root.IsMap())
    throw std::invalid_argument(fmt::format("{}: a scenario is a map of fields (key: value), see "
                                            "diagrams/scenarios/paper.yaml",
                                            path));
  static const std::set<std::string> known = {
      "material", "modulus_MPa", "object", "thickness_mm", "tilt_deg", "offset_mm", "surface_gap_mm",
      "target_force_N", "force_rate_N_per_s", "hold_s", "duration_s", "seed", "patches", "estimator_frame", "estimator_pdc_fusion", "dynamics_patches", "plant", "integrator", "rtol",
      "atol", "max_step", "trace_rate_hz", "pac_knot_rate_hz", "control_rate_hz", "servo_step_deg", "servo_deadband_counts",
      "align_imbalance", "align_max_wait_s", "force_ki", "force_window_s"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument(fmt::format("{}: unknown field '{}' (known fields: {})", Where(path, kv.first),
                                              key, list));
    }
    if (key == "material") s.material = Read<std::string>(path, key, v, "a material name");
    else if (key == "modulus_MPa") s.modulus_MPa = Read<double>(path, key, v, "a number");
    else if (key == "object") s.object = Read<std::string>(path, key, v, "an object shape");
    else if (key == "thickness_mm") s.thickness_mm = Read<double>(path, key, v, "a number");
    else if (key == "tilt_deg") ReadPair(path, key, v, s.tilt_deg);
    else if (key == "offset_mm") ReadPair(path, key, v, s.offset_mm);
    else if (key == "surface_gap_mm") s.surface_gap_mm = Read<double>(path, key, v, "a number");
    else if (key == "target_force_N") s.target_force_N = Read<double>(path, key, v, "a number");
    else if (key == "force_rate_N_per_s") s.force_rate_N_per_s = Read<double>(path, key, v, "a number");
    else if (key == "hold_s") s.hold_s = Read<double>(path, key, v, "a number");
    else if (key == "duration_s") s.duration_s = Read<double>(path, key, v, "a number");
    else if (key == "seed") s.seed = Read<std::uint64_t>(path, key, v, "a non-negative integer");
    else if (key == "patches") s.patches = Read<int>(path, key, v, "an integer");
    else if (key == "estimator_frame") s.estimator_frame = Read<std::string>(path, key, v, "B or P");
    else if (key == "estimator_pdc_fusion") s.estimator_pdc_fusion = Read<bool>(path, key, v, "true or false");
    else if (key == "dynamics_patches") s.dynamics_patches = Read<int>(path, key, v, "an integer");
    else if (key == "plant") s.plant = Read<std::string>(path, key, v, "simbody or fast");
    else if (key == "integrator") s.integrator = Read<std::string>(path, key, v, "an integrator name");
    else if (key == "rtol") s.rtol = Read<double>(path, key, v, "a number");
    else if (key == "atol") s.atol = Read<double>(path, key, v, "a number");
    else if (key == "max_step") s.max_step = Read<double>(path, key, v, "a number");
    else if (key == "trace_rate_hz") s.trace_rate_hz = Read<double>(path, key, v, "a number");
    else if (key == "pac_knot_rate_hz") s.pac_knot_rate_hz = Read<double>(path, key, v, "a number");
    else if (key == "control_rate_hz") s.control_rate_hz = Read<double>(path, key, v, "a number");
    else if (key == "servo_step_deg") s.servo_step_deg = Read<double>(path, key, v, "a number");
    else if (key == "servo_deadband_counts") s.servo_deadband_counts = Read<double>(path, key, v, "a number");
    else if (key == "force_ki") s.force_ki = Read<double>(path, key, v, "a number");
    else if (key == "align_imbalance") s.align_imbalance = Read<double>(path, key, v, "a number");
    else if (key == "align_max_wait_s") s.align_max_wait_s = Read<double>(path, key, v, "a number");
    else if (key == "force_window_s") s.force_window_s = Read<double>(path, key, v, "a number");
  }
  try {
    ValidateScenario(s);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path, e.what()));
  }
  return s;
}

void ValidateScenario(const Scenario& s) {
  auto require = [](bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw std::invalid_argument(fmt::format("field '{}': {}", field, what));
  };
  if (s.modulus_MPa <= 0.0) {
    try {
      MaterialByName(s.material);
    } catch (const std::exception& e) {
      throw std::invalid_argument(fmt::format("field 'material': {}", e.what()));
    }
  }
  require(s.modulus_MPa >= 0.0 && s.modulus_MPa < 1e6, "modulus_MPa", "must be >= 0 (0: use 'material')");
  require(std::abs(s.tilt_deg[0]) <= 30 && std::abs(s.tilt_deg[1]) <= 30, "tilt_deg",
          fmt::format("[{}, {}] is beyond what the arm can follow from its pressing pose; each tilt must be within "
                      "+-30 degrees",
                      s.tilt_deg[0], s.tilt_deg[1]));
  require(std::abs(s.offset_mm[0]) <= 50 && std::abs(s.offset_mm[1]) <= 50, "offset_mm",
          "each offset must be within +-50 mm");
  require(s.target_force_N > 0 && s.target_force_N <= 20, "target_force_N", "must be in (0, 20] N");
  require(s.force_rate_N_per_s > 0, "force_rate_N_per_s", "must be > 0");
  require(s.hold_s >= 0, "hold_s", "must be >= 0");
  require(s.duration_s >= 0 && s.duration_s <= 600, "duration_s", "must be in [0, 600] s (0: automatic)");
  require(s.patches >= 50 && s.patches <= 5000, "patches", "must be in [50, 5000]");
  require(s.dynamics_patches == 0 || (s.dynamics_patches >= 50 && s.dynamics_patches <= s.patches),
          "dynamics_patches", "must be 0 (the sensor's mesh) or in [50, patches]");
  require(s.thickness_mm > 1 && s.thickness_mm < 500, "thickness_mm", "must be in (1, 500) mm");
  require(s.surface_gap_mm >= 0 && s.surface_gap_mm < 60, "surface_gap_mm", "must be in [0, 60) mm");
  require(s.rtol > 0 && s.rtol < 1e-1, "rtol", "must be in (0, 0.1)");
  require(s.atol > 0, "atol", "must be > 0");
  require(s.max_step >= 0, "max_step", "must be >= 0 (0: no limit)");
  require(s.trace_rate_hz > 0 && s.trace_rate_hz <= 2200, "trace_rate_hz", "must be in (0, 2200]");
  require(s.pac_knot_rate_hz == 0 || BioTacSensor::IsValidKnotRate(s.pac_knot_rate_hz), "pac_knot_rate_hz",
          fmt::format("must be 0 (the plant at every PAC sample) or a multiple of 100 Hz up to {} Hz",
                      100 * BioTacSensor::kMaxKnotsPerFrame));
  require(s.control_rate_hz >= 100 && s.control_rate_hz <= 2000, "control_rate_hz", "must be in [100, 2000] Hz");
  require(s.servo_step_deg > 0 && s.servo_step_deg < 1, "servo_step_deg", "must be in (0, 1) degrees per tick");
  require(s.servo_deadband_counts >= 0, "servo_deadband_counts", "must be >= 0");
  // |r_a - r_b| / mean(r_a, r_b) of two drops from rest is at most 2.
  require(s.align_imbalance >= 0 && s.align_imbalance <= 2, "align_imbalance",
          "must be in [0, 2] (0: no wait for the facet to align)");
  require(s.align_max_wait_s >= 0 && s.align_max_wait_s <= 30, "align_max_wait_s", "must be in [0, 30] s");
  require(s.force_ki >= 0, "force_ki", "must be >= 0");
  require(s.estimator_frame == "B" || s.estimator_frame == "P", "estimator_frame",
          "must be B (the sensor frame) or P (the facet frame)");
  require(s.force_window_s >= 0.01 && s.force_window_s <= 30.0, "force_window_s", "must be in [0.01, 30] s");
  ParseWamDynamics(s.plant, "field 'plant'");
  const auto& names = IntegratorNames();
  if (std::find(names.begin(), names.end(), s.integrator) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument(fmt::format("field 'integrator': unknown integrator '{}' (known: {})", s.integrator,
                                            list));
  }
  // Object syntax.
  const std::string& o = s.object;
  auto number_after = [&](std::size_t pos) {
    try {
      std::size_t used = 0;
      const double v = std::stod(o.substr(pos), &used);
      return v;
    } catch (...) {
      throw std::invalid_argument(fmt::format("field 'object': '{}' is not {}", o, ObjectSyntaxHelp()));
    }
  };
  if (o == "slab") return;
  if (o.rfind("sphere:", 0) == 0 || o.rfind("cylinder:", 0) == 0) {
    const double r = number_after(o.find(':') + 1);
    require(r >= 5 && r <= 500, "object", fmt::format("radius {} mm must be in [5, 500] mm", r));
    return;
  }
  if (o.rfind("lump:", 0) == 0) {
    const std::size_t second = o.find(':', 5);
    if (second == std::string::npos)
      throw std::invalid_argument(fmt::format("field 'object': '{}' is not {}", o, ObjectSyntaxHelp()));
    const double r = number_after(5);
    const double d = number_after(second + 1);
    require(r > 0 && d > r && d + r < s.thickness_mm, "object",
            fmt::format("lump radius {} mm at depth {} mm must lie inside the {} mm slab", r, d, s.thickness_mm));
    return;
  }
  throw std::invalid_argument(fmt::format("field 'object': '{}' is not {}", o, ObjectSyntaxHelp()));
}

}  // namespace palpate
