#include "systems/perception/recording_press_samples.h"

#include <cmath>

#include <gtest/gtest.h>

namespace palpate {
namespace {

BioTacRecording TraceLike() {
  BioTacRecording rec;
  rec.source = "trace.csv";
  rec.extra_columns = {"phase", "F_est_Pz", "indentation_encoder_mm", "F_normal_true"};
  for (int i = 0; i < 3; ++i) {
    BioTacRecordingRow r;
    r.t = 0.01 * i;
    r.pdc = 850 + i;
    r.E.fill(3000 + i);
    r.F_ref = Eigen::Vector3d(0, 0, 99);  // truth: never read
    rec.rows.push_back(r);
    for (const std::string& v :
         {std::to_string(i), std::to_string(2.5 * i), std::to_string(0.5 * i), std::string("99")})
      rec.extra_values.push_back(v);
  }
  return rec;
}

TEST(RecordingPressSamplesTest, RecordingHasNoForceNoEncodersNoPhase) {
  const std::vector<PressSample> s = PressSamplesFromRecording(TraceLike());
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[2].pdc, 852);
  EXPECT_DOUBLE_EQ(s[2].E[18], 3002);
  EXPECT_TRUE(std::isnan(s[1].force_normal_est_N));
  EXPECT_TRUE(std::isnan(s[1].indentation_m));
  EXPECT_EQ(s[1].phase, -1);
}

TEST(RecordingPressSamplesTest, TraceColumnsAreMeasuredOnes) {
  const std::vector<PressSample> s = PressSamplesFromRecording(TraceLike(), true);
  EXPECT_DOUBLE_EQ(s[2].force_normal_est_N, 5.0);  // F_est_Pz, not the true force (99)
  EXPECT_DOUBLE_EQ(s[2].indentation_m, 1e-3);
  EXPECT_EQ(s[2].phase, 2);
  BioTacRecording bad = TraceLike();
  bad.extra_values[5] = "x";  // row 1, F_est_Pz
  try {
    PressSamplesFromRecording(bad, true);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("F_est_Pz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace palpate
