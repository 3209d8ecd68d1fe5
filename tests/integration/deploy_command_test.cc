// `palpate deploy` as a process on the emulated world, and what its outputs are good for: its trace is a BioTac
// recording that `palpate features` reads, a `palpate calibrate`-format file given with --calibration is the one
// the estimator uses (summary.json names it and the held force changes with it), and `--tactile replay:FILE.csv`
// drives the controller from a recording (here the first deploy's own trace, frame for frame). Every deploy runs
// in lockstep, so the numbers do not depend on the machine's speed.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hardware/deploy_trace.h"
#include "systems/common/subprocess.h"
#include "systems/sensors/biotac_recording.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

SubprocessResult Palpate(const std::vector<std::string>& args, double timeout_s = 300.0) {
  std::vector<std::string> argv = {PALPATE_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  SubprocessOptions o;
  o.timeout_s = timeout_s;
  return RunSubprocess(argv, o);
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in, nullptr, false);
}

// One default deploy (aluminium, its hold at 10 N), shared by the tests below; its folder is removed at the end.
class DeployCommandOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char tmpl[] = "/tmp/pdcXXXXXX";
    const char* p = mkdtemp(tmpl);
    ASSERT_NE(p, nullptr);
    dir_ = new std::string(p);
    result_ = new SubprocessResult(Palpate({"deploy", "--lockstep", "--material", "aluminum", "--out", Out()}));
  }
  static void TearDownTestSuite() {
    if (dir_ != nullptr) fs::remove_all(*dir_);
    delete dir_;
    delete result_;
    dir_ = nullptr;
    result_ = nullptr;
  }
  static std::string Out() { return *dir_ + "/default"; }
  static const SubprocessResult& Result() { return *result_; }

  static std::string* dir_;
  static SubprocessResult* result_;
};

std::string* DeployCommandOutputs::dir_ = nullptr;
SubprocessResult* DeployCommandOutputs::result_ = nullptr;

TEST_F(DeployCommandOutputs, TheTraceIsARecordingThatFeaturesReads) {
  ASSERT_EQ(Result().exit_code, 0) << Result().output;
  // The progress lines: phase and force, about once a second of the run.
  EXPECT_NE(Result().output.find("phase approach"), std::string::npos) << Result().output;
  EXPECT_NE(Result().output.find("phase hold"), std::string::npos) << Result().output;
  EXPECT_NE(Result().output.find("N estimated"), std::string::npos) << Result().output;
  const nlohmann::json summary = ReadJson(Out() + "/summary.json");
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary["calibration"]["source"], "simulated force plate");
  EXPECT_TRUE(summary["calibration"]["path"].is_null());
  EXPECT_EQ(summary["seed"], 1);
  EXPECT_TRUE(summary["held_target"].get<bool>()) << summary.dump(2);

  // The trace reads as a recording: the 23 channels at every tick, time increasing.
  const BioTacRecording rec = BioTacRecording::Read(Out() + "/trace.csv");
  ASSERT_GT(rec.size(), 5000);  // 12 s at 2 ms
  double pdc_min = 4095.0, pdc_max = 0.0;
  for (const BioTacRecordingRow& r : rec.rows) {
    pdc_min = std::min(pdc_min, r.pdc);
    pdc_max = std::max(pdc_max, r.pdc);
  }
  EXPECT_GT(pdc_max - pdc_min, 50.0);  // the press raised the fluid pressure

  const SubprocessResult f = Palpate({"features", "--recording", Out() + "/trace.csv"}, 60.0);
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const nlohmann::json j = nlohmann::json::parse(f.output.substr(f.output.find('{')), nullptr, false);
  ASSERT_TRUE(j.is_object()) << f.output;
  ASSERT_TRUE(j["contact_detected"].get<bool>()) << j.dump(2);
  // The onset the recording shows is where the supervisor saw the contact (its press phase), within 0.2 s.
  const DeployPress press = AnalyzeDeployTrace(ReadDeployTrace(Out() + "/trace.csv"), 10.0);
  ASSERT_GT(press.contact_time_s, 0.0);
  EXPECT_NEAR(j["contact_onset_s"].get<double>(), press.contact_time_s, 0.2) << j.dump(2);
  EXPECT_GT(j["pdc_rise"].get<double>(), 50.0) << j.dump(2);
  EXPECT_TRUE(j.contains("compliance_index")) << j.dump(2);
}

TEST_F(DeployCommandOutputs, ACalibrationFileIsTheOneTheEstimatorUses) {
  ASSERT_EQ(Result().exit_code, 0) << Result().output;
  const nlohmann::json first = ReadJson(Out() + "/summary.json");
  ASSERT_TRUE(first.is_object());
  // The simulated calibration with its electrode scales 1.3 times larger, in the format `palpate calibrate` writes:
  // the estimator then reads the same skin as 1.3 times the force (the PDC fusion adds next to nothing on aluminium,
  // whose PDC rise stays at the fusion's knee), so the 10 N it holds are about 10 / 1.3 N true. (Doubled scales
  // double the force loop's gain, and the press overshoots into the force limit.)
  const nlohmann::json& c = first["calibration"];
  constexpr double kScale = 1.3;
  nlohmann::json cal = {
      {"format", "palpate.force_calibration"},
      {"version", 1},
      {"S", {kScale * c["S"][0].get<double>(), kScale * c["S"][1].get<double>(), kScale * c["S"][2].get<double>()}},
      {"frame", c["frame"]},
      {"fitted_from", "the simulated force plate's, scaled by 1.3"}};
  if (c["pdc_fusion"].get<bool>()) {
    cal["pdc_knee_counts"] = c["pdc_knee_counts"];
    cal["pdc_scale_N_per_count"] = c["pdc_scale_N_per_count"];
  }
  const std::string cal_path = *dir_ + "/scaled.json";
  std::ofstream(cal_path) << cal.dump(2);
  const std::string out = *dir_ + "/calibrated";
  const SubprocessResult r =
      Palpate({"deploy", "--lockstep", "--material", "aluminum", "--calibration", cal_path, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(cal_path), std::string::npos) << r.output;
  const nlohmann::json second = ReadJson(out + "/summary.json");
  ASSERT_TRUE(second.is_object());
  EXPECT_EQ(second["calibration"]["source"], "file");
  EXPECT_EQ(second["calibration"]["path"], cal_path);
  EXPECT_DOUBLE_EQ(second["calibration"]["S"][2].get<double>(), kScale * c["S"][2].get<double>());
  const double est1 = first["hold"]["normal_force_est_N"], true1 = first["hold"]["normal_force_true_N"];
  const double est2 = second["hold"]["normal_force_est_N"], true2 = second["hold"]["normal_force_true_N"];
  std::printf("hold: simulated calibration %.2f N estimated, %.2f N true; S x 1.3 %.2f N estimated, %.2f N true\n",
              est1, true1, est2, true2);
  EXPECT_NEAR(est1, 10.0, 0.5);
  EXPECT_NEAR(est2, 10.0, 0.5);
  EXPECT_NEAR(true1, 10.0, 1.0);
  EXPECT_NEAR(true2 / true1, 1.0 / kScale, 0.08);
}

// The first deploy's trace, 1 s shorter at its start: its contact comes at 1.81 s instead of 2.81 s. Replayed, it
// is what the controller sees (the emulated arm still moves in the emulated world, which it reaches later): the
// supervisor's contact comes with the recording's, and tick k sees the recording's row k.
TEST_F(DeployCommandOutputs, AReplayedRecordingDrivesTheController) {
  ASSERT_EQ(Result().exit_code, 0) << Result().output;
  const nlohmann::json first = ReadJson(Out() + "/summary.json");
  ASSERT_TRUE(first.is_object());
  constexpr double kShiftS = 1.0;
  constexpr int kShiftRows = 500;  // 1 s of 2 ms ticks
  const std::string source = *dir_ + "/shifted.csv";
  {
    std::ifstream in(Out() + "/trace.csv");
    std::ofstream out(source);
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    int row = 0;
    while (std::getline(in, line)) {
      if (row++ < kShiftRows) continue;
      const std::size_t comma = line.find(',');
      out << fmt::format("{:.4f}", std::stod(line.substr(0, comma)) - kShiftS) << line.substr(comma) << "\n";
    }
  }
  const std::string out = *dir_ + "/replay";
  const SubprocessResult r = Palpate({"deploy", "--lockstep", "--material", "aluminum", "--duration", "8", "--tactile",
                                      "replay:" + source, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("tactile replay:" + source), std::string::npos) << r.output;
  const nlohmann::json summary = ReadJson(out + "/summary.json");
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary["tactile"], "replay:" + source);
  EXPECT_TRUE(summary["replay"]["paced_by_ticks"].get<bool>());
  EXPECT_GT(summary["replay"]["frames_played"].get<long>(), 3900);  // 8 s of 2 ms rows
  const double recorded_contact = first["contact_time_s"].get<double>();
  const double replayed_contact = summary["contact_time_s"].get<double>();
  std::printf("contact: %.3f s in the world's own frames, %.3f s with the recording 1 s shorter at its start\n",
              recorded_contact, replayed_contact);
  EXPECT_NEAR(replayed_contact, recorded_contact - kShiftS, 0.05) << summary.dump(2);
  // Paced by the ticks, tick k read row k of the replayed file: the frames the controller saw are the recording's.
  const BioTacRecording played = BioTacRecording::Read(out + "/trace.csv");
  const BioTacRecording recorded = BioTacRecording::Read(Out() + "/trace.csv");
  ASSERT_GT(played.size(), 3900);
  ASSERT_GT(recorded.size(), 3900 + kShiftRows);
  for (int k = 0; k < 3900; ++k) {
    const BioTacRecordingRow& a = played.rows[static_cast<std::size_t>(k)];
    const BioTacRecordingRow& b = recorded.rows[static_cast<std::size_t>(k + kShiftRows)];
    ASSERT_EQ(a.pdc, b.pdc) << "tick " << k;
    ASSERT_EQ(a.E[16], b.E[16]) << "tick " << k;
    ASSERT_EQ(a.E[7], b.E[7]) << "tick " << k;
  }
}

}  // namespace
}  // namespace palpate
