#include "hardware/deploy_trace.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "hardware/trace_writer.h"
#include "systems/controllers/exploration_supervisor.h"

namespace palpate {
namespace {

// A deploy-like trace through the TraceWriter itself: 500 Hz rows of t, stopping, force and the supervisor's phase
// with its name. force(t) is 2 N before the hold, 9.8 N in the first 1.9 s of the 3 s hold phase and 10.2 N in its
// last 1.1 s, then 12 N in a (made-up) retract that would be the plateau: the hold must be 10.2 N, from the phase.
std::string WriteTrace(const std::string& name, bool with_phase, double hold_end_s) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::vector<std::string> cols{"t_s", "stopping", "force_N"};
  std::vector<ColumnLabel> labels{nullptr, nullptr, nullptr};
  if (with_phase) {
    cols.insert(cols.end(), {"phase", "phase_name"});
    labels.insert(labels.end(), {nullptr, &PhaseName});
  }
  {
    TraceWriter w(path, cols, 8192, labels);
    const double hold_start = hold_end_s - 3.0;
    for (int k = 0; k < 4000; ++k) {  // 8 s
      const double t = 0.002 * k;
      const bool hold = t >= hold_start && t < hold_end_s;
      const double phase = t < hold_start ? 2.0 : hold ? 3.0 : 4.0;
      const double f = !hold ? (t < hold_start ? 2.0 : 12.0) : (t < hold_end_s - 1.1 ? 9.8 : 10.2);
      const double row[5] = {t, t > 7.9 ? 1.0 : 0.0, f, phase, phase};
      while (!w.Push(row)) w.Flush();
    }
    w.Stop();
  }
  return path;
}

TEST(DeployTrace, HoldIsTheLastSecondOfTheHoldPhase) {
  const std::string path = WriteTrace("deploy_phase.csv", true, 6.0);
  // The label column holds the names.
  std::ifstream in(path);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "t_s,stopping,force_N,phase,phase_name");
  EXPECT_EQ(first, "0,0,2,2,press");

  const DeployTrace trace = ReadDeployTrace(path);
  ASSERT_EQ(trace.rows, 4000u);
  ASSERT_NE(trace.get("phase_name"), nullptr);
  EXPECT_TRUE(std::isnan((*trace.get("phase_name"))[0]));  // text reads as NaN
  const DeployPress p = AnalyzeDeployTrace(trace, 10.0);
  EXPECT_EQ(p.hold_from, "hold_phase");
  EXPECT_NEAR(p.normal_force_est_N, 10.2, 1e-9);
  EXPECT_NEAR(p.window_start_s, 5.0, 0.0021);
  EXPECT_NEAR(p.window_s, 1.0, 0.0021);
  EXPECT_TRUE(p.reached_target);
  EXPECT_EQ(p.final_phase, "retract");  // the last row that ran the diagram
  EXPECT_NEAR(p.contact_time_s, 0.0, 1e-12);
  EXPECT_FALSE(p.has_truth);
}

TEST(DeployTrace, WithoutAPhaseTheHoldIsThePlateau) {
  const DeployTrace trace = ReadDeployTrace(WriteTrace("deploy_nophase.csv", false, 6.0));
  const DeployPress p = AnalyzeDeployTrace(trace, 10.0);
  EXPECT_EQ(p.hold_from, "plateau");
  EXPECT_NEAR(p.normal_force_est_N, 12.0, 1e-9);  // the made-up retract is the highest second
  EXPECT_FALSE(p.reached_target);
  EXPECT_EQ(p.final_phase, "unknown");
}

// With the truth columns (the emulator's): the tilt error is averaged over the hold rows in contact only. Here the
// true facet faces the object exactly while touching, and turns 90 degrees away in rows with no contact (where the
// contact reports +z_W as its normal); a window with no contact at all has no tilt error.
std::string WriteTruthTrace(const std::string& name, bool any_contact) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::vector<std::string> cols{"t_s",
                                "stopping",
                                "force_N",
                                "phase",
                                "true_normal_force_N",
                                "true_normal_W_x",
                                "true_normal_W_y",
                                "true_normal_W_z",
                                "true_facet_z_W_x",
                                "true_facet_z_W_y",
                                "true_facet_z_W_z"};
  for (int i = 1; i <= 7; ++i) cols.push_back("q" + std::to_string(i));
  {
    TraceWriter w(path, cols, 8192, std::vector<ColumnLabel>(cols.size(), nullptr));
    for (int k = 0; k < 2000; ++k) {  // 4 s, the hold phase from 1 s
      const double t = 0.002 * k;
      const bool touching = any_contact && k % 2 == 0;
      std::vector<double> row{t,
                              0.0,
                              10.0,
                              t >= 1.0 ? 3.0 : 2.0,
                              touching ? 10.0 : 0.0,
                              0.0,
                              0.0,
                              1.0,
                              touching ? 0.0 : 1.0,
                              0.0,
                              touching ? -1.0 : 0.0};
      for (int i = 0; i < 7; ++i) row.push_back(0.1 * i);
      while (!w.Push(row.data())) w.Flush();
    }
    w.Stop();
  }
  return path;
}

TEST(DeployTrace, TiltErrorOnlyWhereTheFacetTouches) {
  const DeployPress touching = AnalyzeDeployTrace(ReadDeployTrace(WriteTruthTrace("truth_half.csv", true)), 10.0);
  ASSERT_TRUE(touching.has_truth);
  EXPECT_NEAR(touching.facet_tilt_error_deg, 0.0, 1e-6);  // the rows out of contact (90 degrees) are left out
  EXPECT_NEAR(touching.normal_force_true_N, 5.0, 0.01);   // the force still averages every row
  const DeployPress never = AnalyzeDeployTrace(ReadDeployTrace(WriteTruthTrace("truth_none.csv", false)), 10.0);
  ASSERT_TRUE(never.has_truth);
  EXPECT_TRUE(std::isnan(never.facet_tilt_error_deg));
  EXPECT_TRUE(std::isnan(never.facet_tilt_error_encoders_deg));
}

TEST(DeployTrace, AMissingTraceHasNoHold) {
  const DeployPress p = AnalyzeDeployTrace(ReadDeployTrace(::testing::TempDir() + "/no_such_trace.csv"), 10.0);
  EXPECT_EQ(p.hold_from, "none");
  EXPECT_FALSE(p.reached_target);
}

}  // namespace
}  // namespace palpate
