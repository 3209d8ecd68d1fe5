// Fuzz target: the files of a sweep folder as sweep-merge and a resume read them: sweep.json (ReadJsonFile and the
// fields MergeSweepResults takes from it), results.csv and failures.csv (ReadSweepTable). One input holds the three
// files, separated by lines "%%%" (fuzz_input.h): sweep.json, then results.csv, then failures.csv (optional). A
// refusal (std::exception) is the expected outcome of bad files; anything else is a defect.
#include <exception>
#include <filesystem>

#include "diagrams/sweep.h"
#include "diagrams/sweep_table.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const std::vector<std::string_view> parts = palpate::fuzz::SplitParts(palpate::fuzz::AsText(data, size));
  const fs::path shard = fs::path(palpate::fuzz::ScratchDir()) / "shard";
  const fs::path merged = fs::path(palpate::fuzz::ScratchDir()) / "merged";
  std::error_code ec;
  fs::remove_all(shard, ec);
  fs::remove_all(merged, ec);
  const std::string json = palpate::fuzz::WriteInput("shard/sweep.json", parts[0]);
  const std::string results = palpate::fuzz::WriteInput("shard/results.csv", parts.size() > 1 ? parts[1] : "");
  if (parts.size() > 2) palpate::fuzz::WriteInput("shard/failures.csv", parts[2]);
  try {
    palpate::ReadJsonFile(json);
  } catch (const std::exception&) {}
  try {
    const palpate::SweepTable t = palpate::ReadSweepTable(results);
    std::size_t cells = 0;
    for (const auto& row : t.rows) cells += row.size();
    volatile std::size_t sink = cells + static_cast<std::size_t>(t.Column("run_id") + 1);
    (void)sink;
  } catch (const std::exception&) {}
  try {
    palpate::MergeSweepResults({shard.string()}, merged.string());
  } catch (const std::exception&) {}
  return 0;
}
