// Sweeps (diagrams/sweep.h): parsing and expansion, input-derived ids and seeds, shard partitions, resume, failures.
// The merge of shards is tested in sweep_merge_test.cc. Most tests substitute a cheap press (SyntheticPress,
// tests/diagrams/sweep_test_support.h) for RunPress so that the sweep machinery is
// tested on many runs; one test runs three short real presses (2 N, 200 patches) to show that a sharded, partly
// resumed, merged sweep gives exactly the unsharded sweep's rows.
#include "diagrams/sweep.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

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

TEST(SweepTest, PairsAndShardsAreParsedAndBadOnesNamed) {
  EXPECT_EQ(ParseSweepPair("10:-5", "--tilts"), (std::array<double, 2>{10, -5}));
  EXPECT_EQ(ParseSweepPair("2.5:0", "--offsets"), (std::array<double, 2>{2.5, 0}));
  for (const char* bad : {"10:x", "10", "1:2:3", ":3", "4:", "1e999:0", "0x10:0", "1:2 ", "inf:0", "1:nan"}) {
    const std::string e = ErrorOf([&] { ParseSweepPair(bad, "--tilts"); });
    EXPECT_NE(e.find("--tilts"), std::string::npos) << bad;
    EXPECT_NE(e.find("A:B"), std::string::npos) << bad;
  }
  const SweepShard s = ParseSweepShard("2/3");
  EXPECT_EQ(s.k, 2);
  EXPECT_EQ(s.K, 3);
  for (const char* bad : {"3/2", "0/2", "1/0", "a/b", "2", "1/2x", "+1/2", " 1/2", "1/+2", "1.0/2", "1/99999999999"})
    EXPECT_NE(ErrorOf([&] { ParseSweepShard(bad); }).find("--shard"), std::string::npos) << bad;
}

TEST(SweepTest, ExpansionIsTheOrderedCartesianProduct) {
  const std::vector<SweepRun> runs = ExpandSweep(SmallSpec());
  ASSERT_EQ(runs.size(), 24u);
  for (int i = 0; i < 24; ++i) EXPECT_EQ(runs[i].index, i);
  EXPECT_EQ(runs[0].id, "aluminum.slab.t0_0.o0_0.r0");
  EXPECT_EQ(runs[1].id, "aluminum.slab.t0_0.o0_0.r1");
  EXPECT_EQ(runs[2].id, "aluminum.slab.t10_-5.o0_0.r0");
  EXPECT_EQ(runs[4].id, "aluminum.sphere20.t0_0.o0_0.r0");
  EXPECT_EQ(runs[23].id, "E1.7MPa.sphere20.t10_-5.o0_0.r1");
  EXPECT_EQ(runs[23].material, "E=1.7MPa");
  EXPECT_EQ(runs[23].scenario.modulus_MPa, 1.7);
  EXPECT_EQ(runs[23].scenario.object, "sphere:20");
  EXPECT_EQ(runs[23].scenario.tilt_deg[0], 10.0);
  EXPECT_EQ(runs[23].scenario.tilt_deg[1], -5.0);
  EXPECT_EQ(runs[8].scenario.material, "polyurethane_30oo");
  EXPECT_EQ(runs[8].scenario.modulus_MPa, 0.0);
  // Overrides reach every run; empty axes take the base scenario's value.
  SweepSpec spec;
  spec.base.offset_mm[0] = 3;
  spec.target_force_N = 6;
  spec.integrator = "cvode-bdf";
  const auto one = ExpandSweep(spec);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].id, "polyurethane_30a.slab.t0_0.o3_0.r0");
  EXPECT_EQ(one[0].scenario.target_force_N, 6.0);
  EXPECT_EQ(one[0].scenario.integrator, "cvode-bdf");
  // sweep.json compares sweeps as expanded: an axis given as its default value is the same sweep.
  SweepSpec explicit_axes = spec;
  explicit_axes.tilts_deg = {{0, 0}};
  explicit_axes.materials = {"polyurethane_30a"};
  EXPECT_EQ(SweepSpecToJson(explicit_axes), SweepSpecToJson(spec));
  explicit_axes.base.hold_s = 1.0;
  EXPECT_NE(SweepSpecToJson(explicit_axes), SweepSpecToJson(spec));
}

TEST(SweepTest, SeedsAreInputDerivedAndTheSameEverywhere) {
  // FNV-1a 64 reference values (Fowler, Noll, Vo test suite).
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
  const auto runs = ExpandSweep(SmallSpec());
  std::set<std::uint64_t> seeds;
  for (const auto& r : runs) {
    seeds.insert(r.seed);
    EXPECT_EQ(r.scenario.seed, r.seed);
    EXPECT_LT(r.seed, 1ULL << 32);
    const std::uint64_t h = Fnv1a64(r.canonical);
    EXPECT_EQ(r.seed, (h ^ (h >> 32)) & 0xffffffffULL);
  }
  EXPECT_EQ(seeds.size(), runs.size());  // repeats and every input change the seed
  EXPECT_EQ(runs[0].canonical, "material=aluminum;object=slab;tilt_deg=0,0;offset_mm=0,0;repeat=0");
  // A run keeps its id and seed in another sweep (other axes, other position in the list).
  SweepSpec other;
  other.materials = {"neoprene_50a", "aluminum"};
  other.objects = {"cylinder:40", "slab"};
  const auto more = ExpandSweep(other);
  ASSERT_EQ(more.size(), 4u);
  EXPECT_EQ(more[3].id, runs[0].id);
  EXPECT_EQ(more[3].seed, runs[0].seed);
  EXPECT_NE(more[3].index, runs[0].index);
}

TEST(SweepTest, BadInputNamesTheOptionAndWhatIsAllowed) {
  auto error = [](auto edit) {
    SweepSpec spec = SmallSpec();
    edit(spec);
    return ErrorOf([&] { ExpandSweep(spec); });
  };
  std::string e = error([](SweepSpec& s) { s.materials = {"steel"}; });
  EXPECT_NE(e.find("--materials"), std::string::npos) << e;
  EXPECT_NE(e.find("steel"), std::string::npos) << e;
  EXPECT_NE(e.find("neoprene_50a"), std::string::npos) << e;  // the allowed names
  e = error([](SweepSpec& s) { s.tilts_deg = {{40, 0}}; });
  EXPECT_NE(e.find("--tilts"), std::string::npos) << e;
  EXPECT_NE(e.find("in [-30, 30]"), std::string::npos) << e;
  e = error([](SweepSpec& s) { s.objects = {"cube"}; });
  EXPECT_NE(e.find("--objects"), std::string::npos) << e;
  EXPECT_NE(e.find("sphere:R"), std::string::npos) << e;
  EXPECT_NE(error([](SweepSpec& s) { s.objects = {"sphere:2"}; }).find("--objects"), std::string::npos);
  EXPECT_NE(error([](SweepSpec& s) { s.offsets_mm = {{0, 80}}; }).find("--offsets"), std::string::npos);
  EXPECT_NE(error([](SweepSpec& s) { s.moduli_MPa = {-1}; }).find("--moduli"), std::string::npos);
  EXPECT_NE(error([](SweepSpec& s) { s.repeats = 0; }).find("--repeats"), std::string::npos);
  EXPECT_NE(error([](SweepSpec& s) { s.target_force_N = 50; }).find("--target-force"), std::string::npos);
  EXPECT_NE(error([](SweepSpec& s) { s.integrator = "leapfrog"; }).find("--integrator"), std::string::npos);
  EXPECT_NE(error([](SweepSpec& s) { s.materials = {"aluminum", "aluminum"}; }).find("twice"), std::string::npos);
}

TEST(SweepTest, ShardsPartitionTheRunsExactlyOnce) {
  const auto runs = ExpandSweep(SmallSpec());
  for (int K = 1; K <= 5; ++K) {
    std::vector<int> seen(runs.size(), 0);
    for (int k = 1; k <= K; ++k) {
      const auto shard = ShardRuns(runs, {k, K});
      for (std::size_t i = 0; i < shard.size(); ++i) {
        ++seen[shard[i].index];
        EXPECT_EQ(shard[i].index % K, k - 1);
        if (i > 0) { EXPECT_LT(shard[i - 1].index, shard[i].index); }
      }
    }
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(seen[i], 1) << "K " << K << " run " << i;
  }
  EXPECT_THROW(ShardRuns(runs, {3, 2}), std::invalid_argument);
}

TEST(SweepTest, ResumeSkipsDoneRunsAndRebuildsLostRows) {
  const std::string dir = Dir("resume");
  SweepSpec spec = SmallSpec();
  spec.repeats = 1;  // 12 runs
  std::atomic<int> calls{0};
  SweepOptions o;
  o.jobs = 3;
  o.progress = false;
  o.press = [&](const Scenario& s, const std::string& d) {
    ++calls;
    SyntheticPress(s, d);
  };
  SweepReport r = RunSweep(spec, dir, o);
  EXPECT_EQ(calls.load(), 12);
  EXPECT_EQ(r.ran, 12);
  EXPECT_EQ(r.failed, 0);
  const SweepTable first = ReadSweepTable(dir + "/results.csv");
  EXPECT_EQ(first.header, SweepColumns());
  ASSERT_EQ(first.rows.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(first.rows[i][0], std::to_string(i));  // rewritten in run order at the end
    EXPECT_EQ(first.rows[i][first.Column("status")], "ok");
  }
  // The features are computed: the synthetic press indents the soft foam more than aluminium.
  const int ind = first.Column("feat_indentation_per_N_mm");
  ASSERT_GE(ind, 0);
  EXPECT_GT(std::stod(first.rows[4][ind]), 5 * std::stod(first.rows[0][ind]));

  // Everything done: nothing runs.
  r = RunSweep(spec, dir, o);
  EXPECT_EQ(calls.load(), 12);
  EXPECT_EQ(r.skipped, 12);
  EXPECT_EQ(r.rebuilt, 0);

  // A row lost from results.csv (a crash between summary.json and the append) and a run whose press never finished.
  {
    std::string text, line;
    std::ifstream in(dir + "/results.csv");
    for (int n = 0; std::getline(in, line); ++n)
      if (n != 4) text += line + "\n";  // row of run 3
    in.close();
    std::ofstream(dir + "/results.csv") << text << "7,cut-short";  // and a half-written last line
  }
  const SweepRun run5 = ExpandSweep(spec)[5];
  fs::remove(fs::path(dir) / "runs" / run5.id / "summary.json");
  r = RunSweep(spec, dir, o);
  EXPECT_EQ(calls.load(), 13);  // only run 5 again
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(r.skipped, 11);
  EXPECT_EQ(r.rebuilt, 1);
  const SweepTable again = ReadSweepTable(dir + "/results.csv");
  EXPECT_EQ(Comparable(again), Comparable(first));  // no row lost or duplicated, rebuilt ones equal
  EXPECT_EQ(again.rows[3], first.rows[3]);          // the rebuilt row even in its wall-clock fields

  // Another sweep in the same directory is refused.
  spec.repeats = 2;
  const std::string e = ErrorOf([&] { RunSweep(spec, dir, o); });
  EXPECT_NE(e.find("another sweep"), std::string::npos) << e;
  EXPECT_NE(e.find("/spec/repeats: 1 then, 2 now"), std::string::npos) << e;
}

// Reads a whole file.
SweepOptions CountingOptions(std::atomic<int>* calls) {
  SweepOptions o;
  o.jobs = 2;
  o.progress = false;
  o.press = [calls](const Scenario& s, const std::string& d) {
    ++*calls;
    SyntheticPress(s, d);
  };
  return o;
}

TEST(SweepTest, AResumeWithoutSweepJsonNeverRelabelsAnotherSpecsPresses) {
  // sweep.json deleted, then the sweep started with --target-force 5: the 10 N presses in runs/ are not its
  // presses (their ids are the same: the target force is not part of a run's id).
  const std::string dir = Dir("relabel");
  SweepSpec spec = SmallSpec();
  spec.repeats = 1;
  std::atomic<int> calls{0};
  const SweepOptions o = CountingOptions(&calls);
  RunSweep(spec, dir, o);
  const std::string results = Slurp(fs::path(dir) / "results.csv");
  fs::remove(fs::path(dir) / "sweep.json");
  spec.target_force_N = 5;
  const std::string e = ErrorOf([&] { RunSweep(spec, dir, o); });
  EXPECT_NE(e.find("of another spec"), std::string::npos) << e;
  EXPECT_NE(e.find("run.json"), std::string::npos) << e;
  EXPECT_EQ(calls.load(), 12);                               // nothing run or deleted
  EXPECT_EQ(Slurp(fs::path(dir) / "results.csv"), results);  // no row labelled 5 N
  EXPECT_FALSE(fs::exists(fs::path(dir) / "sweep.json"));
  // Only rows of 10 N presses, ever.
  const SweepTable t = ReadSweepTable(dir + "/results.csv");
  for (const auto& row : t.rows) EXPECT_EQ(row[t.Column("target_force_N")], "10");
  // With the options it was run with, it resumes (sweep.json written again, nothing re-run).
  spec.target_force_N = 10;
  const SweepReport r = RunSweep(spec, dir, o);
  EXPECT_EQ(r.skipped, 12);
  EXPECT_EQ(calls.load(), 12);
  EXPECT_TRUE(fs::exists(fs::path(dir) / "sweep.json"));
}

TEST(SweepTest, TamperedCellsAndTracesAreRebuiltFromTheirPressNeverKept) {
  const std::string dir = Dir("tampered");
  SweepSpec spec = SmallSpec();
  spec.repeats = 1;
  std::atomic<int> calls{0};
  const SweepOptions o = CountingOptions(&calls);
  RunSweep(spec, dir, o);
  const SweepTable first = ReadSweepTable(dir + "/results.csv");
  const int force = first.Column("hold_normal_force_true_N"), ind = first.Column("feat_indentation_per_N_mm");
  ASSERT_GE(force, 0);
  ASSERT_GE(ind, 0);

  // Cells of rows 2 and 6 edited in results.csv: the rows are rebuilt from their presses' files.
  {
    SweepTable t = first;
    t.rows[2][force] = "99";
    t.rows[6][ind] = "0.5";
    std::string text = CsvLine(t.header);
    for (const auto& r : t.rows) text += CsvLine(r);
    std::ofstream(dir + "/results.csv") << text;
  }
  SweepReport r = RunSweep(spec, dir, o);
  EXPECT_EQ(calls.load(), 12);
  EXPECT_EQ(r.rebuilt, 2);
  EXPECT_EQ(ReadSweepTable(dir + "/results.csv").rows, first.rows);

  // A trace edited after its press (one column moved): the press is run again, its row is the fresh press's.
  const SweepRun run7 = ExpandSweep(spec)[7];
  const fs::path trace = fs::path(dir) / "runs" / run7.id / "trace.csv";
  {
    std::ifstream in(trace);
    std::string line, text;
    while (std::getline(in, line)) {
      const std::size_t last = line.rfind(',');
      text += line.substr(last + 1) + "," + line.substr(0, last) + "\n";  // q7 moved to the front
    }
    in.close();
    std::ofstream(trace) << text;
  }
  r = RunSweep(spec, dir, o);
  EXPECT_EQ(calls.load(), 13);
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(Comparable(ReadSweepTable(dir + "/results.csv")), Comparable(first));

  // A press killed after its summary but before its run.json: run again.
  fs::remove(fs::path(dir) / "runs" / ExpandSweep(spec)[3].id / "run.json");
  r = RunSweep(spec, dir, o);
  EXPECT_EQ(calls.load(), 14);
  EXPECT_EQ(Comparable(ReadSweepTable(dir + "/results.csv")), Comparable(first));

  // A run.json that records another spec: refused.
  const fs::path rec = fs::path(dir) / "runs" / ExpandSweep(spec)[1].id / "run.json";
  std::string text = Slurp(rec);
  const std::size_t at = text.find("\"spec_hash\": \"") + 14;
  text[at] = text[at] == '0' ? '1' : '0';
  std::ofstream(rec) << text;
  EXPECT_NE(ErrorOf([&] { RunSweep(spec, dir, o); }).find("of another spec"), std::string::npos);
  EXPECT_EQ(calls.load(), 14);
}

TEST(SweepTest, ObjectsAreParsedStrictlyAndNoRunFolderLeavesOut) {
  SweepSpec spec;
  spec.materials = {"aluminum"};
  for (const std::string bad : {"sphere:20/../../../victim", "sphere:20abc", "sphere:20:30", "cylinder:", "slab:3",
                                "lump:3", "sphere:inf", "sphere:0x10", "box:20"}) {
    spec.objects = {bad};
    const std::string e = ErrorOf([&] { ExpandSweep(spec); });
    EXPECT_NE(e.find("--objects: '" + bad + "' is not slab | sphere:R"), std::string::npos) << bad << ": " << e;
  }
  // Nothing is written or deleted outside --out.
  const std::string root = Dir("traversal");
  const fs::path victim = fs::path(root) / "victim";
  fs::create_directories(victim);
  std::ofstream(victim / "keep.txt") << "precious\n";
  spec.objects = {"sphere:20/../../../victim"};
  SweepOptions o;
  o.progress = false;
  o.press = SyntheticPress;
  EXPECT_NE(ErrorOf([&] { RunSweep(spec, root + "/a/b/out", o); }).find("--objects"), std::string::npos);
  EXPECT_TRUE(fs::exists(victim / "keep.txt"));
  EXPECT_FALSE(fs::exists(fs::path(root) / "a"));
  // Accepted: the whole text is the object.
  spec.objects = {"sphere:20", "cylinder:12.5", "slab"};
  EXPECT_EQ(ExpandSweep(spec).size(), 3u);
}

TEST(SweepTest, AFailedPressIsRecordedAndRetriedOnResume) {
  const std::string dir = Dir("failures");
  SweepSpec spec = SmallSpec();  // 24 runs
  SweepOptions o;
  o.jobs = 2;
  o.progress = false;
  o.press = [](const Scenario& s, const std::string& d) {
    SyntheticPress(s, d);
    if (s.object != "slab" && s.tilt_deg[0] == 10) throw std::runtime_error("simulated integrator failure, t = 3 s");
  };
  SweepReport r = RunSweep(spec, dir, o);
  EXPECT_EQ(r.ran, 24);
  EXPECT_EQ(r.failed, 6);  // 3 materials x sphere x tilt 10 x 2 repeats
  SweepTable t = ReadSweepTable(dir + "/results.csv");
  ASSERT_EQ(t.rows.size(), 24u);
  int failed = 0;
  for (const auto& row : t.rows) failed += row[t.Column("status")] == "failed";
  EXPECT_EQ(failed, 6);
  const SweepTable f = ReadSweepTable(dir + "/failures.csv");
  ASSERT_EQ(f.rows.size(), 6u);
  EXPECT_NE(f.rows[0][2].find("integrator failure, t = 3 s"), std::string::npos);  // comma-quoted field read back

  o.press = SyntheticPress;
  r = RunSweep(spec, dir, o);
  EXPECT_EQ(r.ran, 6);
  EXPECT_EQ(r.skipped, 18);
  EXPECT_EQ(r.failed, 0);
  t = ReadSweepTable(dir + "/results.csv");
  ASSERT_EQ(t.rows.size(), 24u);
  for (const auto& row : t.rows) EXPECT_EQ(row[t.Column("status")], "ok");
  EXPECT_TRUE(ReadSweepTable(dir + "/failures.csv").rows.empty());
}

// Three short real presses: run 0 and 1 of a two-run sweep (a slab and a sphere, run in parallel), then shard 2/2
// presses run 1 again in a fresh directory and shard 1/2 only rebuilds run 0 from a copied run directory. The merge
// equals the unsharded table: RunPress is deterministic given the run's seed, the object reaches the press, and
// rows rebuilt from disk equal rows written live.
TEST(SweepTest, RealPressesShardedResumedAndMergedEqualTheUnshardedSweep) {
  SweepSpec spec;
  spec.materials = {"neoprene_50a"};
  spec.objects = {"slab", "sphere:30"};
  spec.base.patches = 200;
  spec.base.target_force_N = 2.0;
  spec.base.hold_s = 0.3;
  spec.base.surface_gap_mm = 2.0;
  SweepOptions o;
  o.progress = false;
  o.jobs = 2;
  const std::string whole = Dir("real_whole");
  const SweepReport r = RunSweep(spec, whole, o);
  ASSERT_EQ(r.failed, 0);
  const SweepTable w = ReadSweepTable(whole + "/results.csv");
  ASSERT_EQ(w.rows.size(), 2u);
  EXPECT_EQ(w.rows[1][w.Column("object")], "sphere:30");
  for (const auto& row : w.rows) {
    EXPECT_EQ(row[w.Column("status")], "ok");
    EXPECT_GT(std::stod(row[w.Column("pdc_rise_counts")]), 20.0);
    EXPECT_GT(std::stod(row[w.Column("feat_pdc_saturation_counts")]), 20.0);
    EXPECT_GT(std::stod(row[w.Column("sim_wall_s")]), 0.0);
  }
  const auto runs = ExpandSweep(spec);
  const std::string s1 = Dir("real_shard1"), s2 = Dir("real_shard2");
  fs::create_directories(fs::path(s1) / "runs");
  fs::copy(fs::path(whole) / "runs" / runs[0].id, fs::path(s1) / "runs" / runs[0].id, fs::copy_options::recursive);
  o.shard = {1, 2};
  EXPECT_EQ(RunSweep(spec, s1, o).rebuilt, 1);
  o.shard = {2, 2};
  EXPECT_EQ(RunSweep(spec, s2, o).ran, 1);
  const std::string merged = Dir("real_merged");
  EXPECT_EQ(MergeSweepResults({s1, s2}, merged), 2);
  EXPECT_EQ(Comparable(ReadSweepTable(merged + "/results.csv")), Comparable(w));
}

}  // namespace
}  // namespace palpate
