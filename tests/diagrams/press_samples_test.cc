// ToPressSamples (diagrams/press_samples.h): one sample per trace row with what the robot measured (the estimated
// normal force, the encoders' indentation, PDC, electrodes, phase), and no ground-truth column.
#include "diagrams/press_samples.h"

#include <gtest/gtest.h>

namespace palpate {
namespace {

TEST(PressSamplesTest, OneSamplePerRowFromTheMeasuredColumnsOnly) {
  std::vector<TraceRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    TraceRow& r = rows[i];
    r.t = 0.01 * i;
    r.F_est_P = Eigen::Vector3d(0.1, 0.2, 2.0 + i);
    r.F_true_P = Eigen::Vector3d(9, 9, 99);  // truth: never used
    r.indentation_encoder = 1e-4 * i;
    r.object_indentation_max = 5e-3;
    r.frame.pdc = static_cast<std::uint16_t>(2000 + 10 * i);
    for (int k = 0; k < BioTacFrame::kNumElectrodes; ++k)
      r.frame.electrodes[k] = static_cast<std::uint16_t>(3000 - k - i);
    r.phase = 2.9999999 + i;  // a phase read back from a CSV: rounded to the nearest integer
  }
  const std::vector<PressSample> s = ToPressSamples(rows);
  ASSERT_EQ(s.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s[i].t, 0.01 * i);
    EXPECT_EQ(s[i].force_normal_est_N, 2.0 + i);
    EXPECT_EQ(s[i].indentation_m, 1e-4 * i);
    EXPECT_EQ(s[i].pdc, 2000 + 10 * i);
    EXPECT_EQ(s[i].E[0], 3000 - i);
    EXPECT_EQ(s[i].E[18], 3000 - 18 - i);
    EXPECT_EQ(s[i].phase, 3 + i);
  }
  EXPECT_TRUE(ToPressSamples({}).empty());
}

}  // namespace
}  // namespace palpate
