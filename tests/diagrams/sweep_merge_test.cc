// MergeSweepResults (diagrams/sweep.h, diagrams/sweep_merge.cc): the shards of one sweep merged into the unsharded
// sweep's rows in run order, and shards that do not belong together, rows that do not belong to their shard and
// edited cells or metadata refused naming the file, line and field.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "diagrams/sweep.h"
#include "tests/diagrams/sweep_test_support.h"

namespace palpate {
namespace {
namespace fs = std::filesystem;
using test::Comparable;
using test::Dir;
using test::ErrorOf;
using test::Slurp;
using test::SmallSpec;
using test::SyntheticPress;

TEST(SweepMergeTest, MergedShardsEqualTheUnshardedSweep) {
  const SweepSpec spec = SmallSpec();
  SweepOptions o;
  o.progress = false;
  o.press = SyntheticPress;
  o.jobs = 3;
  const std::string whole = Dir("whole");
  RunSweep(spec, whole, o);
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(Dir(fmt::format("shard{}", k)));
    o.shard = {k, 3};
    o.jobs = 2;
    EXPECT_EQ(RunSweep(spec, shards.back(), o).total, 8);
  }
  const std::string merged = Dir("merged");
  EXPECT_EQ(MergeSweepResults({shards[2], shards[0], shards[1]}, merged), 24);
  EXPECT_EQ(Comparable(ReadSweepTable(merged + "/results.csv")), Comparable(ReadSweepTable(whole + "/results.csv")));
  // Refused: a shard twice, a shard of another sweep, all shards but a run missing.
  EXPECT_NE(ErrorOf([&] { MergeSweepResults({shards[0], shards[0]}, Dir("m2")); }).find("twice"), std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              MergeSweepResults({shards[0], whole}, Dir("m3"));
            }).find("another sweep"),
            std::string::npos);
  fs::remove(fs::path(shards[1]) / "results.csv");
  std::ofstream(fs::path(shards[1]) / "results.csv") << fmt::format("{}\n", fmt::join(SweepColumns(), ","));
  EXPECT_NE(ErrorOf([&] { MergeSweepResults(shards, Dir("m4")); }).find("resume"), std::string::npos);
  // A shard not given: refused, naming it, unless the merge is partial; then sweep.json says what is missing.
  SweepMergeReport report;
  const std::string m5 = Dir("m5");
  EXPECT_NE(ErrorOf([&] {
              MergeSweepResults({shards[0], shards[2]}, m5, false, &report);
            }).find("sweep-merge: shard 2 of 3 is missing: 16 of the 24 runs have rows"),
            std::string::npos);
  EXPECT_EQ(report.missing_shards, std::vector<int>{2});
  EXPECT_FALSE(fs::exists(fs::path(m5) / "results.csv"));
  EXPECT_EQ(MergeSweepResults({shards[0], shards[2]}, m5, true, &report), 16);
  EXPECT_EQ(report.missing_runs, 8);
  const nlohmann::json meta = ReadJsonFile(fs::path(m5) / "sweep.json");
  EXPECT_EQ(meta.at("partial").at("missing_shards"), nlohmann::json::array({2}));
  EXPECT_EQ(meta.at("partial").at("missing_runs"), 8);
  EXPECT_NE(ErrorOf([&] { MergeSweepResults({shards[1]}, Dir("m6")); }).find("shards 1 and 3 of 3 are missing"),
            std::string::npos);
}

TEST(SweepMergeTest, MergeRefusesBadRunIndicesAndFieldsNamingFileLineAndField) {
  SweepSpec spec = SmallSpec();
  spec.repeats = 1;  // 12 runs
  SweepOptions o;
  o.progress = false;
  o.press = SyntheticPress;
  o.shard = {1, 2};
  const std::string shard = Dir("merge_bad");
  RunSweep(spec, shard, o);
  const fs::path results = fs::path(shard) / "results.csv";
  const std::string good = Slurp(results);
  // Replaces the first row's run_index cell and writes the file.
  auto with_index = [&](const std::string& index) {
    const std::size_t row = good.find('\n') + 1;
    std::ofstream(results) << good.substr(0, row) + index + good.substr(good.find(',', row));
  };
  const std::string where = results.string() + ":2: field 'run_index'";
  for (const auto& [index, says] : std::vector<std::pair<std::string, std::string>>{
           {"12", "12 is out of range (allowed: a whole number in [0, 11])"},
           {"-4", "-4 is out of range"},
           {"7", "run 7 is not in shard 1/2"},
           {"x7", "'x7' is not a whole number"},
           {"99999999999", "is out of range"}}) {
    with_index(index);
    const std::string e = ErrorOf([&] { MergeSweepResults({shard}, Dir("merge_bad_out")); });
    EXPECT_NE(e.find(where), std::string::npos) << index << ": " << e;
    EXPECT_NE(e.find(says), std::string::npos) << index << ": " << e;
  }
  // An edited cell is seen by the row's hash.
  std::string edited = good;
  edited.replace(edited.find(",ok,"), 4, ",ok ,");
  std::ofstream(results) << edited;
  EXPECT_NE(ErrorOf([&] {
              MergeSweepResults({shard}, Dir("merge_bad_out"));
            }).find(results.string() + ":2: field 'row_hash'"),
            std::string::npos);
  std::ofstream(results) << good;
  EXPECT_EQ(MergeSweepResults({shard}, Dir("merge_bad_out"), true), 6);  // shard 1 of 2 alone: a partial merge
  // sweep.json without its shard, or with runs of another type.
  const fs::path meta = fs::path(shard) / "sweep.json";
  const std::string meta_text = Slurp(meta);
  nlohmann::json j = nlohmann::json::parse(meta_text);
  j.erase("shard");
  std::ofstream(meta) << j.dump();
  std::string e = ErrorOf([&] { MergeSweepResults({shard}, Dir("merge_bad_out")); });
  EXPECT_NE(e.find(meta.string() + ": field 'shard' is missing"), std::string::npos) << e;
  j = nlohmann::json::parse(meta_text);
  j["spec"]["runs"] = "twelve";
  std::ofstream(meta) << j.dump();
  e = ErrorOf([&] { MergeSweepResults({shard}, Dir("merge_bad_out")); });
  EXPECT_NE(e.find(meta.string() + ": field 'spec/runs' is missing or not a number"), std::string::npos) << e;
}

}  // namespace
}  // namespace palpate
