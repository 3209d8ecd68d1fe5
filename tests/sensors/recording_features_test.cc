#include "systems/sensors/recording_features.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "systems/sensors/biotac_geometry.h"
#include "tests/support/shared_data.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kObjects = {"bouncy_foam", "cork", "metal_bar"};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The penn-bolt recordings (tests may read ../shared): finger 0 or 1 of every run of an object.
std::vector<std::string> Runs(const std::string& object, int finger) {
  const fs::path dir = fs::path(PALPATE_SHARED_DIR) / "data/recordings/penn-bolt" / object;
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  const std::string suffix = "_finger_" + std::to_string(finger) + ".csv.gz";
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Every recording read once for all tests of this file.
struct PennBolt {
  std::map<std::string, std::vector<BioTacRecording>> finger[2];
  static const PennBolt& Get() {
    static const PennBolt data = [] {
      PennBolt d;
      for (int f = 0; f < 2; ++f)
        for (const auto& o : kObjects)
          for (const auto& p : Runs(o, f)) d.finger[f][o].push_back(BioTacRecording::Read(p));
      return d;
    }();
    return data;
  }
};

class PennBoltTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (Runs("cork", 0).empty()) {
      if (test::SharedDataRequired()) GTEST_FAIL() << "penn-bolt recordings not found under " << PALPATE_SHARED_DIR;
      GTEST_SKIP() << "penn-bolt recordings not found under " << PALPATE_SHARED_DIR;
    }
  }
};

// E_rest (mean of the frames before contact) against an independent robust estimate of the resting value: the
// median of the last second of frames before the contact onset. Both must agree within 2 counts on every electrode
// of every run: a tare that included contact frames, or an onset detected too late, would fail this (the electrodes
// fall by tens to hundreds of counts once touched).
TEST_F(PennBoltTest, TaringFindsTheRestingValuesWithinTwoCounts) {
  double worst = 0.0;
  std::string worst_run;
  int runs = 0;
  for (int f = 0; f < 2; ++f) {
    for (const auto& [object, recs] : PennBolt::Get().finger[f]) {
      for (const auto& rec : recs) {
        const RecordingRest rest = RecordingRest::Find(rec);
        ASSERT_TRUE(rest.contact_detected) << rec.source;
        const double t1 = rest.contact_onset_s;
        for (int i = 0; i < 19; ++i) {
          std::vector<double> pre;
          for (const auto& row : rec.rows)
            if (row.t >= t1 - 1.0 && row.t < t1) pre.push_back(row.E[i]);
          ASSERT_GT(pre.size(), 50u) << rec.source;
          const double err = std::abs(rest.E_rest[i] - Median(pre));
          EXPECT_LE(err, 2.0) << rec.source << " " << BioTacGeometry::ElectrodeName(i);
          if (err > worst) worst = err, worst_run = rec.source + " " + BioTacGeometry::ElectrodeName(i);
        }
        ++runs;
      }
    }
  }
  std::printf("tare vs median of the last 1 s before contact: worst %.2f counts (%s) over %d runs\n", worst,
              worst_run.c_str(), runs);
  EXPECT_EQ(runs, 90);
}

TEST_F(PennBoltTest, ContactOnsetIsDetectedInEveryRunAndTheElectrodesFollow) {
  for (int f = 0; f < 2; ++f) {
    for (const auto& [object, recs] : PennBolt::Get().finger[f]) {
      std::vector<double> onsets;
      for (const auto& rec : recs) {
        const RecordingRest rest = RecordingRest::Find(rec);
        ASSERT_TRUE(rest.contact_detected) << rec.source;
        EXPECT_GT(rest.contact_onset_s, 0.5) << rec.source;  // the first ~0.5 s are before contact
        onsets.push_back(rest.contact_onset_s);
        // Within 0.5 s of the onset some electrode has fallen by 10 counts: PDC did not fire on noise.
        double max_drop = 0.0;
        for (int k = rest.onset_index; k < rec.size() && rec.rows[k].t < rest.contact_onset_s + 0.5; ++k)
          for (int i = 0; i < 19; ++i) max_drop = std::max(max_drop, rest.E_rest[i] - rec.rows[k].E[i]);
        EXPECT_GT(max_drop, 10.0) << rec.source;
        // ... and before the onset none has (the tare window is clean).
        double pre_drop = 0.0;
        for (int k = 0; k < rest.tare_end; ++k)
          for (int i = 0; i < 19; ++i) pre_drop = std::max(pre_drop, rest.E_rest[i] - rec.rows[k].E[i]);
        EXPECT_LT(pre_drop, 8.0) << rec.source;
      }
      std::printf("finger_%d %-12s contact onset median %.2f s (min %.2f, max %.2f)\n", f, object.c_str(),
                  Median(onsets), *std::min_element(onsets.begin(), onsets.end()),
                  *std::max_element(onsets.begin(), onsets.end()));
    }
  }
}

TEST_F(PennBoltTest, E17RatioRanksFoamAboveCorkAboveMetalOnFinger0) {
  std::map<std::string, double> ratio;
  for (int f = 0; f < 2; ++f) {
    for (const auto& object : kObjects) {
      std::vector<double> r, rise;
      for (const auto& rec : PennBolt::Get().finger[f].at(object)) {
        const RecordingFeatures ft = RecordingFeatures::Extract(rec);
        EXPECT_GT(ft.pdc_rise, 50.0) << rec.source;
        EXPECT_GT(ft.t_pdc_max, ft.rest.contact_onset_s) << rec.source;
        EXPECT_GT(ft.mean_drop_E7_E10, 0.0) << rec.source;
        r.push_back(ft.e17_ratio);
        rise.push_back(ft.pdc_rise);
      }
      std::printf(
          "finger_%d %-12s E17/E7-E10 drop ratio at PDC max: median %.2f over %zu runs (PDC rise median %.0f)\n", f,
          object.c_str(), Median(r), r.size(), Median(rise));
      if (f == 0) ratio[object] = Median(r);
    }
  }
  EXPECT_GT(ratio["bouncy_foam"], ratio["cork"]);
  EXPECT_GT(ratio["cork"], ratio["metal_bar"]);
  // The README's values: about 1.0, 0.4 and 0.3.
  EXPECT_NEAR(ratio["bouncy_foam"], 1.0, 0.3);
  EXPECT_NEAR(ratio["cork"], 0.4, 0.15);
  EXPECT_NEAR(ratio["metal_bar"], 0.3, 0.15);
}

TEST_F(PennBoltTest, ReportsContactCentroidsOfBothFingers) {
  std::map<int, Eigen::Vector3d> mean_P;
  for (int f = 0; f < 2; ++f) {
    Eigen::Vector3d all = Eigen::Vector3d::Zero();
    int n_all = 0;
    for (const auto& object : kObjects) {
      std::vector<double> x, y, z;
      for (const auto& rec : PennBolt::Get().finger[f].at(object)) {
        const RecordingFeatures ft = RecordingFeatures::Extract(rec);
        ASSERT_TRUE(ft.centroid_valid) << rec.source;
        x.push_back(ft.centroid_P.x() * 1e3);
        y.push_back(ft.centroid_P.y() * 1e3);
        z.push_back(ft.centroid_P.z() * 1e3);
        all += ft.centroid_P;
        ++n_all;
      }
      std::printf("finger_%d %-12s contact centroid, facet frame P (mm), median over runs: x %.2f  y %.2f  z %.2f\n", f,
                  object.c_str(), Median(x), Median(y), Median(z));
    }
    mean_P[f] = all / n_all;
  }
  // README: finger_1's contact sits more proximally (toward E10 and E17, i.e. -y_P) than finger_0's.
  EXPECT_LT(mean_P[1].y(), mean_P[0].y() - 0.3e-3);
}

TEST_F(PennBoltTest, FeaturesAsJson) {
  const BioTacRecording& rec = PennBolt::Get().finger[0].at("cork").front();
  const RecordingFeatures ft = RecordingFeatures::Extract(rec);
  const nlohmann::json j = ft;
  EXPECT_TRUE(j.at("contact_detected").get<bool>());
  EXPECT_DOUBLE_EQ(j.at("contact_onset_s").get<double>(), ft.rest.contact_onset_s);
  EXPECT_DOUBLE_EQ(j.at("resting_values").at("E17").get<double>(), ft.rest.E_rest[16]);
  EXPECT_DOUBLE_EQ(j.at("e17_ratio").get<double>(), ft.e17_ratio);
  EXPECT_EQ(j.at("centroid_P_mm").size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("pdc_rise").get<double>(), ft.pdc_rise);
  EXPECT_DOUBLE_EQ(j.at("drops_at_pdc_max").at("E7").get<double>(), ft.drop_E7_E10[0]);
}

// A synthetic press with known numbers: the features are the arithmetic they claim.
TEST(RecordingFeaturesTest, SyntheticPressGivesTheExpectedNumbers) {
  BioTacRecording rec;
  rec.source = "synthetic";
  for (int k = 0; k < 300; ++k) {
    BioTacRecordingRow row;
    row.t = 0.01 * k;
    for (int i = 0; i < 19; ++i) row.E[i] = 3200 + i;
    row.pdc = 850;
    if (k >= 100) {
      const double s = std::min(1.0, (k - 99) / 100.0);  // ramps to full at k = 199, holds
      row.pdc = 850 + 200 * s - (k > 250 ? 10 : 0);
      for (int e = 7; e <= 10; ++e) row.E[BioTacGeometry::Index(e)] -= 100 * s;
      row.E[BioTacGeometry::Index(17)] -= 40 * s;
    }
    rec.rows.push_back(row);
  }
  const RecordingFeatures f = RecordingFeatures::Extract(rec);
  ASSERT_TRUE(f.rest.contact_detected);
  EXPECT_NEAR(f.rest.contact_onset_s, 1.02, 1e-9);  // first frame above 850 + 5 counts: 850 + 200 * 3/100 = 856
  EXPECT_DOUBLE_EQ(f.rest.E_rest[0], 3200);
  EXPECT_DOUBLE_EQ(f.pdc_rise, 200);
  EXPECT_NEAR(f.t_pdc_max, 1.99, 1e-9);
  EXPECT_DOUBLE_EQ(f.mean_drop_E7_E10, 100);
  EXPECT_DOUBLE_EQ(f.e17_ratio, 0.4);
  // Centroid: (E7 + E8 + E9 + E10) * 100 + E17 * 40, over 440.
  Eigen::Vector3d c = 40 * BioTacGeometry::electrode_position(16);
  for (int e = 6; e <= 9; ++e) c += 100 * BioTacGeometry::electrode_position(e);
  EXPECT_TRUE(f.centroid_B.isApprox(c / 440, 1e-12));
  EXPECT_NEAR(f.centroid_P.x(), 0.0, 1e-12);
}

}  // namespace
}  // namespace palpate
