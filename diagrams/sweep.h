#pragma once
// A sweep of simulated presses: the cartesian product of materials, poses, objects and repeats, run in
// parallel, resumably and shardably, into one results table.
//
//   DIR/sweep.json            the spec and its hash (spec_hash); a resumed or merged sweep must match it
//   DIR/runs/<id>/trace.csv   per press (RunPress), summary.json, and run.json written last: the run's spec hash
//                             and the hashes of its trace.csv and summary.json
//   DIR/results.csv           one row per finished press: inputs, seed, summary fields, PressFeatures columns,
//                             then spec_hash, trace_hash (of the trace the row was computed from) and row_hash (of
//                             the row's other cells); appended as presses finish, rewritten in run order at the end
//   DIR/failures.csv          run_index,run_id,error of the presses that threw
//
// Each run's id and seed are functions of its inputs only (not of its position in the list, the shard or the
// machine), so a run is the same press wherever it runs and a shard's rows equal the unsharded sweep's.
//
// Resume: a run folder whose run.json records another spec hash is refused (nothing is written or deleted); a
// finished press whose files changed since is run again; a results row is kept only if its run index and hashes
// match its press, else it is rebuilt from the run's folder. So a killed, resumed or edited sweep never reports a
// row of another spec. Run folder names come from values (material, object, tilt, offset): each must be one safe
// path component (IsSafePathComponent) and the folder must lie under DIR/runs.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "diagrams/press.h"
#include "diagrams/scenario.h"
#include "diagrams/sweep_table.h"

namespace palpate {

/// What to sweep. Empty axes take the base scenario's value (one entry).
struct SweepSpec {
  std::vector<std::string> materials;             ///< named materials (plant/materials.h)
  std::vector<double> moduli_MPa;                 ///< rubbers given by modulus alone, after the named ones
  std::vector<std::array<double, 2>> tilts_deg;   ///< A:B pairs (palpate press --tilt-deg)
  std::vector<std::array<double, 2>> offsets_mm;  ///< X:Y pairs (palpate press --offset-mm)
  std::vector<std::string> objects;               ///< slab | sphere:R | cylinder:R (mm)
  int repeats = 1;                                ///< runs per combination, each with its own seed
  double target_force_N = 0;                      ///< > 0: overrides base.target_force_N
  std::string integrator;                         ///< non-empty: overrides base.integrator
  double rtol = 0;                                ///< > 0: overrides base.rtol
  Scenario base;                                  ///< everything else of each press
};

/// One press of a sweep.
struct SweepRun {
  int index = 0;          ///< position in the full (unsharded) run list
  std::string id;         ///< stable, filesystem-safe, from the inputs, e.g. "neoprene_50a.sphere20.t10_-5.o0_0.r0"
  std::string canonical;  ///< the input string the seed is hashed from
  std::string material;   ///< the material's name, or "E=<MPa>MPa"
  int repeat = 0;
  std::uint64_t seed = 0;
  Scenario scenario;  ///< base with this run's inputs and seed
  /// Hex FNV-1a of the sweep's settings (SweepSpecToJson) and this run's resolved scenario and inputs: results rows
  /// and run folders carry it, so a resume never takes another spec's press for this run.
  std::string spec_hash;
};

/// Shard k of K (1-based): the runs with index % K == k - 1. {1, 1}: all runs.
struct SweepShard {
  int k = 1, K = 1;
};

/// 64-bit FNV-1a: a hash that is the same on every machine and compiler (std::hash is not).
std::uint64_t Fnv1a64(const std::string& text);

/// Fills the axes' defaults, applies the overrides, validates every run's scenario and expands the cartesian
/// product in a fixed order: material (named, then moduli), object, tilt, offset, repeat (innermost). Throws
/// std::invalid_argument naming the option (--materials, --tilts, ...) and what is allowed.
std::vector<SweepRun> ExpandSweep(const SweepSpec& spec);
/// The runs of one shard, in index order. Throws std::invalid_argument unless 1 <= k <= K.
std::vector<SweepRun> ShardRuns(const std::vector<SweepRun>& runs, SweepShard shard);

// Command-line syntax (palpate sweep). Errors name `option` and show what is allowed.
/// "A:B" -> {A, B}; "10:x" throws.
std::array<double, 2> ParseSweepPair(const std::string& text, const std::string& option);
/// "k/K" with 1 <= k <= K.
SweepShard ParseSweepShard(const std::string& text);
/// The spec as JSON (sweep.json) and back; the canonical form two sweeps are compared by.
nlohmann::json SweepSpecToJson(const SweepSpec& spec);

/// The press function RunSweep calls (RunPress by default; tests substitute a cheap one).
using SweepPressFunction = std::function<void(const Scenario& s, const std::string& run_dir)>;

struct SweepOptions {
  int jobs = 0;  ///< worker threads; 0: one per core
  SweepShard shard;
  bool progress = true;      ///< a progress line on stderr as each press finishes
  SweepPressFunction press;  ///< empty: RunPress (writes run_dir/trace.csv and summary.json)
};

struct SweepReport {
  int total = 0;    ///< runs in this shard
  int ran = 0;      ///< presses run now (including failed ones)
  int skipped = 0;  ///< already done (summary.json present)
  int rebuilt = 0;  ///< of those, rows rebuilt from the run directory because results.csv lacked them
  int failed = 0;
  double wall_s = 0;
};

/// Runs (the shard of) the sweep into out_dir; see the top of this file. A press that throws is recorded in
/// failures.csv and as a row with status "failed" and does not stop the sweep; it is retried on the next resume.
/// Throws std::invalid_argument if out_dir holds a different sweep (another spec or shard).
SweepReport RunSweep(const SweepSpec& spec, const std::string& out_dir, const SweepOptions& options = {});

/// The columns of results.csv, in order.
const std::vector<std::string>& SweepColumns();
/// Columns that depend on the machine's speed, and row_hash, which hashes them (left out when two sweeps' rows are
/// compared).
const std::vector<std::string>& SweepWallClockColumns();

/// The row_hash a results.csv row must carry in its last cell: the hash of its other cells.
std::string SweepRowHash(const std::vector<std::string>& row);

/// The results.csv row of a finished run, from run_dir/summary.json and run_dir/trace.csv only (the features are
/// computed from the trace as written, so a rebuilt row equals the one written when the press finished).
std::vector<std::string> SweepResultRow(const SweepRun& run, const std::string& run_dir);

/// What a merge found missing (filled also when it refuses).
struct SweepMergeReport {
  int rows = 0;                     ///< rows merged
  int runs = 0;                     ///< runs of the whole sweep
  int shards = 0;                   ///< K of the K-way split
  std::vector<int> missing_shards;  ///< k of the shards not given, ascending
  int missing_runs = 0;             ///< runs without a row (in missing or unfinished shards)
};

/// Merges shard directories of one sweep into out_dir/results.csv (and failures.csv, sweep.json), rows ordered by
/// run index. Throws std::invalid_argument if the shards come from different sweeps or overlap (a run in two of
/// them), and, unless `partial`, if a shard of the K-way split is not given (naming the missing ones: "shards 2, 3
/// of 4 are missing") or a given shard lacks rows of its runs (an unfinished shard). With `partial` the merge
/// writes what there is and its sweep.json says what is missing. Returns the number of rows.
int MergeSweepResults(const std::vector<std::string>& shard_dirs, const std::string& out_dir, bool partial = false,
                      SweepMergeReport* report = nullptr);
/// "shard 2 of 4" / "shards 2, 3 and 5 of 8": the missing shards of a report, for messages.
std::string DescribeMissingShards(const SweepMergeReport& report);

}  // namespace palpate
