// MergeSweepResults (diagrams/sweep.h): the shard directories of one sweep into one results.csv in run order.

#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "diagrams/sweep.h"
#include "systems/common/text_parse.h"

namespace palpate {
namespace fs = std::filesystem;
namespace {

// A field of a shard's sweep.json; a missing field or one of another type is an error naming the file and field.
template <typename T>
T MetaField(const nlohmann::json& meta, const std::string& pointer, const fs::path& file) {
  try {
    return meta.at(nlohmann::json::json_pointer(pointer)).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("sweep-merge: {}: field '{}' is missing or not {} ({})", file.string(),
                                         pointer.substr(1), std::is_same_v<T, std::string> ? "a string" : "a number",
                                         e.what()));
  }
}

}  // namespace

std::string DescribeMissingShards(const SweepMergeReport& report) {
  const std::vector<int>& m = report.missing_shards;
  if (m.empty()) return "no shard";
  if (m.size() == 1) return fmt::format("shard {} of {}", m[0], report.shards);
  const std::vector<int> head(m.begin(), m.end() - 1);
  return fmt::format("shards {} and {} of {}", fmt::join(head, ", "), m.back(), report.shards);
}

int MergeSweepResults(const std::vector<std::string>& shard_dirs, const std::string& out_dir, bool partial,
                      SweepMergeReport* report_out) {
  SweepMergeReport scratch;
  SweepMergeReport& report = report_out ? *report_out : scratch;
  report = SweepMergeReport{};
  if (shard_dirs.empty()) throw std::invalid_argument("sweep-merge: no shard directories given");
  nlohmann::json spec;
  int K = 0;
  std::set<int> shards_seen;
  std::map<int, std::vector<std::string>> rows;
  std::map<int, std::string> from;
  std::string failures = "run_index,run_id,error\n";
  std::vector<std::pair<int, std::string>> failure_rows;
  for (const auto& d : shard_dirs) {
    const fs::path p(d);
    if (!fs::exists(p / "sweep.json") || !fs::exists(p / "results.csv"))
      throw std::invalid_argument(
          fmt::format("sweep-merge: {} is not a sweep directory (no sweep.json and "
                      "results.csv)",
                      d));
    if (fs::exists(out_dir) && fs::equivalent(p, out_dir))
      throw std::invalid_argument(fmt::format("sweep-merge: --out {} is one of the shard directories", out_dir));
    const fs::path meta_file = p / "sweep.json";
    const nlohmann::json meta = ReadJsonFile(meta_file);
    SweepShard shard;
    try {
      shard = ParseSweepShard(MetaField<std::string>(meta, "/shard", meta_file));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("sweep-merge: {}: field 'shard': {}", meta_file.string(), e.what()));
    }
    const int runs = MetaField<int>(meta, "/spec/runs", meta_file);
    if (runs < 1)
      throw std::runtime_error(
          fmt::format("sweep-merge: {}: field 'spec/runs': {} must be >= 1", meta_file.string(), runs));
    if (spec.is_null()) {
      spec = meta.at("spec");
      K = shard.K;
    } else if (meta.at("spec") != spec || shard.K != K) {
      throw std::invalid_argument(
          fmt::format("sweep-merge: {} is from another sweep than {} (different options "
                      "or shard count)",
                      d, shard_dirs.front()));
    }
    if (!shards_seen.insert(shard.k).second)
      throw std::invalid_argument(fmt::format("sweep-merge: shard {}/{} is given twice ({})", shard.k, K, d));
    const std::string results = (p / "results.csv").string();
    const SweepTable t = ReadSweepTable(results);
    if (t.header != SweepColumns())
      throw std::invalid_argument(fmt::format("sweep-merge: {}/results.csv has other columns", d));
    // A run index of this sweep and of this shard (index % K == k - 1), as a whole number.
    auto run_index = [&](const std::string& text, const std::string& file, int line) {
      const std::string where = fmt::format("sweep-merge: {}:{}: field 'run_index'", file, line);
      int index = 0;
      try {
        index = static_cast<int>(ParseInteger(text, where, 0, runs - 1));
      } catch (const ParseError& e) {
        throw std::runtime_error(e.what());  // a bad file, not a bad option
      }
      if (index % K != shard.k - 1)
        throw std::runtime_error(fmt::format("{}: run {} is not in shard {}/{} (its runs have index % {} == {})", where,
                                             index, shard.k, K, K, shard.k - 1));
      return index;
    };
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const auto& r = t.rows[i];
      const int index = run_index(r[0], results, t.lines[i]);
      if (r.back() != SweepRowHash(r))
        throw std::runtime_error(
            fmt::format("sweep-merge: {}:{}: field 'row_hash': the row of run {} was changed "
                        "after it was written (resume the shard's sweep to rebuild it)",
                        results, t.lines[i], index));
      if (!rows.emplace(index, r).second)
        throw std::invalid_argument(
            fmt::format("sweep-merge: run {} ({}) is in both {} and {}", index, r[1], from[index], d));
      from[index] = d;
    }
    if (fs::exists(p / "failures.csv")) {
      const std::string failures_file = (p / "failures.csv").string();
      const SweepTable f = ReadSweepTable(failures_file);
      for (std::size_t i = 0; i < f.rows.size(); ++i)
        failure_rows.emplace_back(run_index(f.rows[i][0], failures_file, f.lines[i]), CsvLine(f.rows[i]));
    }
  }
  const int total = spec.at("runs").get<int>();  // checked above
  report.rows = static_cast<int>(rows.size());
  report.runs = total;
  report.shards = K;
  for (int k = 1; k <= K; ++k)
    if (!shards_seen.count(k)) report.missing_shards.push_back(k);
  report.missing_runs = total - report.rows;
  if (!partial && !report.missing_shards.empty())
    throw std::invalid_argument(fmt::format(
        "sweep-merge: {} {} missing: {} of the {} runs have rows; give every shard's directory (each --out of "
        "`palpate sweep --shard k/{}`), or --partial to merge only these",
        DescribeMissingShards(report), report.missing_shards.size() == 1 ? "is" : "are", rows.size(), total, K));
  if (!partial && report.missing_runs > 0) {
    std::vector<int> missing;
    for (int i = 0; i < total && missing.size() < 5; ++i)
      if (!rows.count(i)) missing.push_back(i);
    throw std::invalid_argument(
        fmt::format("sweep-merge: all {} shards given but {} of {} runs have rows (missing "
                    "e.g. run {}): resume the unfinished shard(s) first, or --partial to merge what there is",
                    K, rows.size(), total, fmt::join(missing, ", ")));
  }
  fs::create_directories(out_dir);
  std::string text = CsvLine(SweepColumns());
  for (const auto& [index, r] : rows) text += CsvLine(r);
  WriteFileAtomically(fs::path(out_dir) / "results.csv", text);
  std::sort(failure_rows.begin(), failure_rows.end());
  for (const auto& f : failure_rows) failures += f.second;
  WriteFileAtomically(fs::path(out_dir) / "failures.csv", failures);
  nlohmann::json meta = {{"spec", spec}, {"shard", "merged"}, {"merged_from", shard_dirs}};
  if (partial) meta["partial"] = {{"missing_shards", report.missing_shards}, {"missing_runs", report.missing_runs}};
  WriteFileAtomically(fs::path(out_dir) / "sweep.json", meta.dump(2) + "\n");
  return static_cast<int>(rows.size());
}

}  // namespace palpate
