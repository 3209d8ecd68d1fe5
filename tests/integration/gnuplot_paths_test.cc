// The commands that draw with gnuplot (`palpate classify`, `palpate experiment`'s figures) run it without a shell
// and keep every path and name out of the script's commands: output folders and class names holding quotes,
// spaces, $(...) and backquotes create no file, and the outputs land where they were asked for.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "systems/common/subprocess.h"
#include "systems/perception/press_features.h"

#ifndef PALPATE_EXE
#error "PALPATE_EXE (the palpate binary's path) must be defined by tests/CMakeLists.txt"
#endif

namespace palpate {
namespace {

namespace fs = std::filesystem;

// The hostile parts of paths: a shell quote breaking out (`palpate experiment --out "x';touch PWNED;'"` ran touch
// through popen's shell), command substitutions and spaces, and a gnuplot quote breaking out of a '...' string
// into gnuplot's system().
const std::vector<std::string> kHostile = {"x';touch INJECTED;'", "y $(touch INJECTED2) `touch INJECTED3`",
                                           "z');system('touch INJECTED4');print('"};

class GnuplotPathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("palpate_gnuplot_paths_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base_);
    fs::create_directories(base_);
  }
  void TearDown() override { fs::remove_all(base_); }

  // Fails the test if any injected command ran: they would create their files in the program's working folder
  // (base_) or in one of the folders named on the command line.
  void ExpectNothingInjected(const std::vector<fs::path>& folders) {
    std::vector<fs::path> places = folders;
    places.push_back(base_);
    for (const fs::path& p : places)
      for (const char* f : {"INJECTED", "INJECTED2", "INJECTED3", "INJECTED4"})
        EXPECT_FALSE(fs::exists(p / f)) << p / f;
    for (const auto& e : fs::recursive_directory_iterator(base_))
      EXPECT_EQ(e.path().filename().string().rfind("INJECTED", 0), std::string::npos) << e.path();
  }

  SubprocessResult Palpate(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {PALPATE_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    SubprocessOptions o;
    o.working_dir = base_.string();
    o.timeout_s = 900.0;
    return RunSubprocess(argv, o);
  }

  // A sweep's results.csv: two materials (one with a quote in its name), four presses each, separable features.
  void WriteResults(const fs::path& dir, double shift) {
    fs::create_directories(dir);
    std::ofstream f(dir / "results.csv");
    f << "run_id,status,material,modulus_MPa";
    for (const auto& n : PressFeatures::Names()) f << "," << n;
    f << "\n";
    const std::vector<std::pair<std::string, double>> materials = {{"hard", 100.0}, {"so'ft$(touch INJECTED)", 0.1}};
    int id = 0;
    for (const auto& [name, modulus] : materials)
      for (int k = 0; k < 4; ++k) {
        f << "r" << id++ << ",ok,\"" << name << "\"," << modulus;
        for (int i = 0; i < PressFeatures::kNumColumns; ++i)
          f << "," << (modulus > 1 ? 1.0 : 5.0) * (1.0 + 0.05 * i) + 0.01 * k + shift;
        f << "\n";
      }
  }

  fs::path base_;
};

TEST_F(GnuplotPathsTest, ClassifyOutWithQuotesAndSubstitutions) {
  for (std::size_t i = 0; i < kHostile.size(); ++i) {
    const fs::path train = base_ / ("train " + kHostile[i]);
    const fs::path test = base_ / ("test " + kHostile[i]);
    const fs::path out = base_ / ("out " + kHostile[i]);
    WriteResults(train, 0.0);
    WriteResults(test, 0.02);
    const SubprocessResult r =
        Palpate({"classify", "--train", train.string(), "--test", test.string(), "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ExpectNothingInjected({train, test, out});
    EXPECT_TRUE(fs::exists(out / "classify.json")) << r.output;
    EXPECT_TRUE(fs::exists(out / "classifier.json"));
    ASSERT_TRUE(fs::exists(out / "classify.png")) << r.output;  // gnuplot ran, in out, and drew
    EXPECT_GT(fs::file_size(out / "classify.png"), 1000u);
    EXPECT_EQ(r.output.find("palpate classify: "), std::string::npos) << r.output;  // no gnuplot error
  }
}

TEST_F(GnuplotPathsTest, ClassifyDefaultOutIsATestFolderWithAQuote) {
  // classify's --out defaults to --test: a sweep folder whose name has a quote is enough.
  const fs::path train = base_ / "train";
  const fs::path test = base_ / ("sweep " + kHostile[0]);
  WriteResults(train, 0.0);
  WriteResults(test, 0.02);
  const SubprocessResult r = Palpate({"classify", "--train", train.string(), "--test", test.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectNothingInjected({train, test});
  EXPECT_TRUE(fs::exists(test / "classify.png")) << r.output;
}

TEST_F(GnuplotPathsTest, ExperimentFiguresWithQuotesInOut) {
  // One press (aluminum, the quickest), then the table and the figures into a hostile --out.
  const fs::path out = base_ / ("exp " + kHostile[0]);
  const SubprocessResult r = Palpate({"experiment", "--materials", "aluminum", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "results.md"));
  EXPECT_TRUE(fs::exists(out / "aluminum" / "trace.csv"));
  for (const char* png : {"fig05_electrodes_and_orientation.png", "fig06_forces.png", "fig07_normal_force.png",
                          "fig08_indentation.png", "fig09_force_vs_indentation.png", "fig10_pdc.png", "fig11_e17.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png << "\n" << r.output;
  EXPECT_NE(r.output.find("7 figures"), std::string::npos) << r.output;
  ExpectNothingInjected({out});
}

}  // namespace
}  // namespace palpate
