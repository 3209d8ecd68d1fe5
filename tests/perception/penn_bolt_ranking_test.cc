// The compliance index on real BioTac recordings (../shared/data/recordings/penn-bolt, test-only data): the median
// over runs ranks bouncy_foam > cork > metal_bar, as `palpate features --recording` reports it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "systems/perception/compliance_index.h"
#include "systems/perception/recording_press_samples.h"
#include "tests/support/shared_data.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Runs(const std::string& object) {
  std::vector<std::string> out;
  const fs::path dir = fs::path(PALPATE_SHARED_DIR) / "data/recordings/penn-bolt" / object;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().string().size() > 7 && e.path().string().rfind(".csv.gz") == e.path().string().size() - 7)
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST(PennBoltRankingTest, MedianIndexRanksFoamCorkMetal) {
  std::map<std::string, double> median;
  for (const std::string object : {"bouncy_foam", "cork", "metal_bar"}) {
    const std::vector<std::string> runs = Runs(object);
    if (runs.empty()) {
      if (test::SharedDataRequired()) GTEST_FAIL() << "penn-bolt recordings not found under " << PALPATE_SHARED_DIR;
      GTEST_SKIP() << "penn-bolt recordings not found under " << PALPATE_SHARED_DIR;
    }
    std::vector<double> index;
    for (const std::string& path : runs) {
      const PressFeatures f = ComputePressFeatures(PressSamplesFromRecording(BioTacRecording::Read(path)), 0.0);
      EXPECT_TRUE(std::isnan(f.compliance_index)) << path;  // no force, no encoders: only the recording index
      EXPECT_TRUE(std::isnan(f.slope_N_per_mm)) << path;    // no encoders
      if (std::isfinite(f.recording_compliance_index)) index.push_back(f.recording_compliance_index);
    }
    EXPECT_GE(index.size(), runs.size() - 1) << object;
    median[object] = Median(index);
    RecordProperty("median_index_" + object, std::to_string(median[object]));
  }
  EXPECT_GT(median["bouncy_foam"], median["cork"]);
  EXPECT_GT(median["cork"], median["metal_bar"]);
  std::printf("median recording compliance index: bouncy_foam %.3f, cork %.3f, metal_bar %.3f\n", median["bouncy_foam"],
              median["cork"], median["metal_bar"]);
}

}  // namespace
}  // namespace palpate
