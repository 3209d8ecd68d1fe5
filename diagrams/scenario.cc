#include "diagrams/scenario.h"

#include "diagrams/object_spec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "plant/materials.h"
#include "systems/analysis/integrator.h"
#include "systems/common/text_parse.h"

namespace palpate {
namespace {

// What values a field allows (the `allowed` column of PALPATE_SCENARIO_FIELDS).
struct Rule {
  enum class Kind { kRange, kWhole, kUnsigned, kOneOf, kObject, kKnotRate, kFlag, kRobotFile };
  Kind kind = Kind::kRange;
  ValueRange range;                                 // kRange: the number, or each number of a pair
  std::int64_t lo = 0, hi = 0;                      // kWhole
  std::function<std::vector<std::string>()> names;  // kOneOf
};

Rule Range(const ValueRange& r) {
  Rule rule;
  rule.range = r;
  return rule;
}
Rule Whole(std::int64_t lo, std::int64_t hi) {
  Rule rule;
  rule.kind = Rule::Kind::kWhole;
  rule.lo = lo;
  rule.hi = hi;
  return rule;
}
Rule AnyUnsigned() {
  Rule rule;
  rule.kind = Rule::Kind::kUnsigned;
  return rule;
}
Rule OneOf(std::function<std::vector<std::string>()> names) {
  Rule rule;
  rule.kind = Rule::Kind::kOneOf;
  rule.names = std::move(names);
  return rule;
}
Rule OneOf(std::vector<std::string> (*names)()) { return OneOf(std::function<std::vector<std::string>()>(names)); }
Rule OneOf(const std::vector<std::string>& (*names)()) {
  return OneOf(std::function<std::vector<std::string>()>([names] { return names(); }));
}
Rule OneOf(std::vector<std::string> fixed) {
  return OneOf(std::function<std::vector<std::string>()>([fixed] { return fixed; }));
}
Rule ObjectShape() {
  Rule rule;
  rule.kind = Rule::Kind::kObject;
  return rule;
}
Rule KnotRate() {
  Rule rule;
  rule.kind = Rule::Kind::kKnotRate;
  rule.range = ValueRange::Closed(0.0, 100.0 * BioTacSensor::kMaxKnotsPerFrame);
  return rule;
}
Rule RobotFile() {
  Rule rule;
  rule.kind = Rule::Kind::kRobotFile;
  return rule;
}
Rule Flag() {
  Rule rule;
  rule.kind = Rule::Kind::kFlag;
  return rule;
}

// Sphere and cylinder radii (mm).
const ValueRange kRadiusRange = ValueRange::Closed(5.0, 500.0);

// Shortest text that reads back to the same double, with -0 written as 0.
std::string Num(double v) { return fmt::format("{}", v == 0.0 ? 0.0 : v); }

// Checks an object shape; the lump must lie inside a slab of thickness_mm.
void CheckObject(const std::string& o, double thickness_mm, std::string_view what) {
  // The syntax is the one object parser's (diagrams/object_spec.h); the ranges that depend on the scenario are here.
  const ObjectSpec spec = ParseObjectSpec(o, what);
  switch (spec.shape) {
    case ObjectSpec::Shape::kSlab:
      return;
    case ObjectSpec::Shape::kSphere:
    case ObjectSpec::Shape::kCylinder:
      CheckValue(spec.radius_mm, fmt::format("{}: radius of '{}' (mm)", what, o), kRadiusRange);
      return;
    case ObjectSpec::Shape::kLump:
      if (!(spec.depth_mm > spec.radius_mm && spec.depth_mm + spec.radius_mm < thickness_mm))
        throw ParseError(
            fmt::format("{}: lump radius {} mm at depth {} mm must lie inside the {} mm slab (R < D and "
                        "D + R < thickness_mm)",
                        what, Num(spec.radius_mm), Num(spec.depth_mm), Num(thickness_mm)));
      return;
  }
}

// A robot description: empty, or a .urdf path; `readable` also asks that the file can be opened (the file itself is
// read when the press is built, and a bad one is a bad input file).
void CheckRobotFile(const std::string& path, std::string_view what, bool readable) {
  if (path.empty()) return;
  const std::string ext = ".urdf";
  const bool urdf = path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  if (!urdf || std::any_of(path.begin(), path.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    throw ParseError(fmt::format("{}: '{}' is not the path of a .urdf file", what, path));
  if (readable && !std::ifstream(path).good())
    throw ParseError(fmt::format("{}: '{}' cannot be read (a URDF, with its .drives.yaml beside it)", what, path));
}

void CheckKnotRate(double v, std::string_view what, const ValueRange& range) {
  CheckValue(v, what, range);
  if (v != 0.0 && !BioTacSensor::IsValidKnotRate(v))
    throw ParseError(fmt::format("{}: {} Hz is not 0 or a multiple of 100 Hz up to {} Hz", what, Num(v),
                                 100 * BioTacSensor::kMaxKnotsPerFrame));
}

// One row of the table: its description, its rule and the member it reads and writes (exactly one is set).
struct Field {
  ScenarioFieldInfo info;
  Rule rule;
  std::string Scenario::*text = nullptr;
  double Scenario::*number = nullptr;
  ScenarioPair Scenario::*pair = nullptr;
  int Scenario::*integer = nullptr;
  std::uint64_t Scenario::*unsigned_integer = nullptr;
  bool Scenario::*flag = nullptr;

  // The value of s as text: a pair as "A,B" (option syntax) or "[A, B]" (YAML).
  std::string Text(const Scenario& s, bool yaml) const {
    if (text) return yaml && (s.*text).empty() ? "\"\"" : s.*text;  // YAML reads a bare empty value as null
    if (number) return Num(s.*number);
    if (pair) return fmt::format(yaml ? "[{}, {}]" : "{},{}", Num((s.*pair)[0]), Num((s.*pair)[1]));
    if (integer) return fmt::format("{}", s.*integer);
    if (unsigned_integer) return fmt::format("{}", s.*unsigned_integer);
    return s.*flag ? "true" : "false";
  }

  nlohmann::json Json(const Scenario& s) const {
    if (text) return s.*text;
    if (number) return s.*number;
    if (pair) return nlohmann::json::array({(s.*pair)[0], (s.*pair)[1]});
    if (integer) return s.*integer;
    if (unsigned_integer) return s.*unsigned_integer;
    return s.*flag;
  }

  std::string Allowed() const {
    switch (rule.kind) {
      case Rule::Kind::kRange:
        return pair ? "each " + rule.range.Describe() : rule.range.Describe();
      case Rule::Kind::kWhole:
        return fmt::format("a whole number in [{}, {}]", rule.lo, rule.hi);
      case Rule::Kind::kUnsigned:
        return "a whole number >= 0";
      case Rule::Kind::kOneOf:
        return fmt::format("{}", fmt::join(rule.names(), " | "));
      case Rule::Kind::kObject:
        return fmt::format("slab | sphere:R | cylinder:R (R {}) | lump:R:D (0 < R < D, D + R < thickness_mm)",
                           kRadiusRange.Describe());
      case Rule::Kind::kKnotRate:
        return fmt::format("0, or a multiple of 100 up to {}", 100 * BioTacSensor::kMaxKnotsPerFrame);
      case Rule::Kind::kFlag:
        return "true | false";
      case Rule::Kind::kRobotFile:
        return "empty, or the path of a .urdf file";
    }
    return "";
  }

  // Sets the field from one scalar's text (for a pair: "A,B", or one element when `element` is 0 or 1).
  void Set(Scenario& s, std::string_view value, std::string_view what, int element = -1) const {
    if (text) {
      if (rule.kind == Rule::Kind::kObject) {
        CheckObject(std::string(value), s.thickness_mm, what);
        s.*text = std::string(value);
      } else if (rule.kind == Rule::Kind::kRobotFile) {
        CheckRobotFile(std::string(value), what, false);
        s.*text = std::string(value);
      } else {
        s.*text = ParseChoice(value, what, rule.names());
      }
    } else if (number) {
      const double v = ParseDouble(value, what, rule.range);
      if (rule.kind == Rule::Kind::kKnotRate) CheckKnotRate(v, what, rule.range);
      s.*number = v;
    } else if (pair) {
      if (element >= 0) {
        (s.*pair)[element] = ParseDouble(value, what, rule.range);
      } else {
        const std::vector<double> v = ParseDoubleList(value, ',', 2, what, rule.range);
        s.*pair = {v[0], v[1]};
      }
    } else if (integer) {
      s.*integer = static_cast<int>(ParseInteger(value, what, rule.lo, rule.hi));
    } else if (unsigned_integer) {
      s.*unsigned_integer = ParseUnsigned(value, what);
    } else {
      s.*flag = ParseChoice(value, what, {"true", "false"}) == "true";
    }
  }

  // Checks the value s holds (a scenario filled in code).
  void Check(const Scenario& s, std::string_view what) const {
    if (text) {
      if (rule.kind == Rule::Kind::kObject)
        CheckObject(s.*text, s.thickness_mm, what);
      else if (rule.kind == Rule::Kind::kRobotFile)
        CheckRobotFile(s.*text, what, true);
      else
        ParseChoice(s.*text, what, rule.names());
    } else if (number) {
      if (rule.kind == Rule::Kind::kKnotRate)
        CheckKnotRate(s.*number, what, rule.range);
      else
        CheckValue(s.*number, what, rule.range);
    } else if (pair) {
      for (int k = 0; k < 2; ++k) CheckValue((s.*pair)[k], fmt::format("{} (value {} of 2)", what, k + 1), rule.range);
    } else if (integer) {
      if (s.*integer < rule.lo || s.*integer > rule.hi)
        throw ParseError(fmt::format("{}: {} is out of range (allowed: {})", what, s.*integer, Allowed()));
    }
  }
};

Field MakeField(const char* group, const char* name, const char* unit, Rule rule, const char* doc) {
  Field f;
  f.info.group = group;
  f.info.name = name;
  f.info.unit = unit;
  f.info.doc = doc;
  f.rule = std::move(rule);
  return f;
}
Field MakeField(const char* g, const char* n, std::string Scenario::*m, const char* u, Rule r, const char* d) {
  Field f = MakeField(g, n, u, std::move(r), d);
  f.text = m;
  f.info.type = "name";
  return f;
}
Field MakeField(const char* g, const char* n, double Scenario::*m, const char* u, Rule r, const char* d) {
  Field f = MakeField(g, n, u, std::move(r), d);
  f.number = m;
  f.info.type = "number";
  return f;
}
Field MakeField(const char* g, const char* n, ScenarioPair Scenario::*m, const char* u, Rule r, const char* d) {
  Field f = MakeField(g, n, u, std::move(r), d);
  f.pair = m;
  f.info.type = "[A, B]";
  return f;
}
Field MakeField(const char* g, const char* n, int Scenario::*m, const char* u, Rule r, const char* d) {
  Field f = MakeField(g, n, u, std::move(r), d);
  f.integer = m;
  f.info.type = "integer";
  return f;
}
Field MakeField(const char* g, const char* n, std::uint64_t Scenario::*m, const char* u, Rule r, const char* d) {
  Field f = MakeField(g, n, u, std::move(r), d);
  f.unsigned_integer = m;
  f.info.type = "integer";
  return f;
}
Field MakeField(const char* g, const char* n, bool Scenario::*m, const char* u, Rule r, const char* d) {
  Field f = MakeField(g, n, u, std::move(r), d);
  f.flag = m;
  f.info.type = "true | false";
  return f;
}

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = [] {
    std::vector<Field> out = {
#define PALPATE_SCENARIO_FIELD_ROW(group, type, name, default_value, unit, allowed, doc) \
  MakeField(#group, #name, &Scenario::name, unit, allowed, doc),
        PALPATE_SCENARIO_FIELDS(PALPATE_SCENARIO_FIELD_ROW)
#undef PALPATE_SCENARIO_FIELD_ROW
    };
    const Scenario defaults;
    for (Field& f : out) {
      f.info.allowed = f.Allowed();
      f.info.default_text = f.Text(defaults, true);
    }
    return out;
  }();
  return fields;
}

const Field* FindField(std::string_view name) {
  for (const Field& f : Fields())
    if (f.info.name == name) return &f;
  return nullptr;
}

std::string FieldNames() {
  std::vector<std::string> names;
  for (const Field& f : Fields()) names.push_back(f.info.name);
  return fmt::format("{}", fmt::join(names, ", "));
}

std::string Where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return file;
  return fmt::format("{}:{}", file, mark.line + 1);
}

// Sets field f from its YAML value, naming file, line and field on every error.
void ReadField(const std::string& file, const Field& f, const YAML::Node& key, const YAML::Node& v, Scenario& s) {
  const std::string what = fmt::format("{}: field '{}'", Where(file, v.IsNull() ? key : v), f.info.name);
  if (f.pair) {
    if (!v.IsSequence() || v.size() != 2)
      throw ParseError(
          fmt::format("{}: expected a list of two numbers, e.g. [10, -5] (allowed: {})", what, f.Allowed()));
    for (int k = 0; k < 2; ++k) {
      const YAML::Node& e = v[k];
      const std::string ewhat = fmt::format("{}: field '{}' (value {} of 2)", Where(file, e), f.info.name, k + 1);
      if (!e.IsScalar()) throw ParseError(fmt::format("{}: expected a number, got a list or map", ewhat));
      f.Set(s, e.Scalar(), ewhat, k);
    }
    return;
  }
  if (v.IsNull()) throw ParseError(fmt::format("{}: no value given (allowed: {})", what, f.Allowed()));
  if (!v.IsScalar())
    throw ParseError(fmt::format("{}: expected one value, got a {} (allowed: {})", what,
                                 v.IsSequence() ? "list" : "map", f.Allowed()));
  f.Set(s, v.Scalar(), what);
}

// Escapes the pipes of a Markdown table cell.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string ObjectSyntaxHelp() {
  return "slab | sphere:R | cylinder:R | lump:R:D (R = radius in mm, D = depth of a rigid lump's centre in mm)";
}

const ScenarioFieldInfo& ScenarioFieldByName(std::string_view name) {
  for (const ScenarioFieldInfo& f : ScenarioFields())
    if (f.name == name) return f;
  throw std::invalid_argument(fmt::format("no scenario field '{}' (fields: {})", name, FieldNames()));
}

const std::vector<ScenarioFieldInfo>& ScenarioFields() {
  static const std::vector<ScenarioFieldInfo> infos = [] {
    std::vector<ScenarioFieldInfo> out;
    for (const Field& f : Fields()) out.push_back(f.info);
    return out;
  }();
  return infos;
}

void SetScenarioField(Scenario& s, std::string_view name, std::string_view text, std::string_view what) {
  const Field* f = FindField(name);
  if (!f) throw std::invalid_argument(fmt::format("no scenario field '{}' (fields: {})", name, FieldNames()));
  f->Set(s, text, what);
}

std::string ScenarioFieldHelp(std::string_view name) {
  const Field* f = FindField(name);
  if (!f) throw std::invalid_argument(fmt::format("no scenario field '{}' (fields: {})", name, FieldNames()));
  const Scenario defaults;
  return fmt::format("{}{}{}; {}; default {} (scenario field {})", f->pair ? "A,B: " : "", f->info.doc,
                     f->info.unit.empty() ? "" : " (" + f->info.unit + ")", f->info.allowed, f->Text(defaults, false),
                     f->info.name);
}

nlohmann::json ScenarioToJson(const Scenario& s, const std::vector<std::string>& except) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field& f : Fields())
    if (std::find(except.begin(), except.end(), f.info.name) == except.end()) j[f.info.name] = f.Json(s);
  return j;
}

std::string ScenarioFieldTableMarkdown() {
  std::string out = "| group | field | type | default | unit | allowed | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const ScenarioFieldInfo& f : ScenarioFields()) {
    out += fmt::format("| {} | `{}` | {} | {} | {} | {} | {} |\n", f.group, f.name, Cell(f.type), Cell(f.default_text),
                       f.unit, Cell(f.allowed), Cell(f.doc));
  }
  return out;
}

// The line after a '---' marker (in column 0) that starts a second document, or 0: a marker before any content
// starts the first document and is allowed.
static int SecondDocumentLine(const std::string& text) {
  bool content = false, marker = false;
  int line = 0;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view l(text.data() + start, end - start);
    ++line;
    const bool is_marker = l.rfind("---", 0) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (is_marker) {
      if (content || marker) return line + 1;
      marker = true;
    } else {
      const std::size_t first = l.find_first_not_of(" \t\r");
      if (first != std::string_view::npos && l[first] != '#') content = true;
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return 0;
}

Scenario LoadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open the scenario file", path));
  Scenario s;
  s.source = path;
  try {
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // A second document is found by its '---' marker, not by YAML::LoadAll: yaml-cpp 0.7's LoadAll loops forever
    // on some malformed input (found by tests/fuzz/scenario_fuzzer), while Load returns or throws.
    if (const int line = SecondDocumentLine(text); line > 0)
      throw std::invalid_argument(
          fmt::format("{}:{}: a second YAML document (after '---'): a scenario file holds one "
                      "map of fields",
                      path, line));
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(fmt::format("{}:{}: malformed YAML: {}", path, e.mark.line + 1, e.msg));
    }
    if (!root.IsDefined()) return s;
    if (root.IsNull()) return s;
    if (!root.IsMap())
      throw std::invalid_argument(
          fmt::format("{}: a scenario is a map of fields (key: value), see "
                      "diagrams/scenarios/paper.yaml",
                      Where(path, root)));
    std::map<std::string, int> seen;  // field -> line of its first appearance
    for (const auto& kv : root) {
      if (!kv.first.IsScalar())
        throw std::invalid_argument(
            fmt::format("{}: a field's name must be a plain word (fields: {})", Where(path, kv.first), FieldNames()));
      const std::string key = kv.first.Scalar();
      const Field* f = FindField(key);
      if (!f)
        throw std::invalid_argument(
            fmt::format("{}: unknown field '{}' (known fields: {})", Where(path, kv.first), key, FieldNames()));
      const int line = kv.first.Mark().line + 1;
      const auto [it, first] = seen.emplace(key, line);
      if (!first)
        throw std::invalid_argument(fmt::format("{}: field '{}' is given twice (first on line {}); give it once",
                                                Where(path, kv.first), key, it->second));
      ReadField(path, *f, kv.first, kv.second, s);
    }
  } catch (const YAML::Exception& e) {
    // Anything yaml-cpp throws while walking the document becomes an error naming the file and line.
    throw std::invalid_argument(fmt::format("{}:{}: cannot read the scenario: {}", path, e.mark.line + 1, e.msg));
  }
  // A relative robot file is the scenario file's neighbour, wherever the program runs.
  if (!s.robot.empty() && s.robot.front() != '/') {
    const std::size_t slash = path.rfind('/');
    if (slash != std::string::npos) s.robot = path.substr(0, slash + 1) + s.robot;
  }
  try {
    ValidateScenario(s);
  } catch (const std::invalid_argument& e) { throw std::invalid_argument(fmt::format("{}: {}", path, e.what())); }
  return s;
}

void ValidateScenario(const Scenario& s) {
  for (const Field& f : Fields()) f.Check(s, fmt::format("field '{}'", f.info.name));
  // Checks between fields.
  if (!(s.dynamics_patches == 0 || (s.dynamics_patches >= 50 && s.dynamics_patches <= s.patches)))
    throw std::invalid_argument(
        fmt::format("field 'dynamics_patches': {} must be 0 (the sensor's mesh) or in [50, "
                    "patches = {}]",
                    s.dynamics_patches, s.patches));
}

}  // namespace palpate
