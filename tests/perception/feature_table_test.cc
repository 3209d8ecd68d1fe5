#include "systems/perception/feature_table.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "systems/perception/press_features.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

class FeatureTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("palpate_perc_table_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // A results.csv like the sweep's: inputs, a ground-truth column, the features.
  std::string Write(const std::vector<std::string>& extra_rows, bool drop_feature = false) {
    std::string header = "run_id,status,material,modulus_MPa,hold_normal_force_true_N";
    const auto& names = PressFeatures::Names();
    for (std::size_t i = drop_feature ? 1 : 0; i < names.size(); ++i) header += "," + names[i];
    std::ofstream f(dir_ / "results.csv");
    f << header << "\n";
    for (const auto& r : extra_rows) f << r << "\n";
    return (dir_ / "results.csv").string();
  }
  static std::string Features(double first) {
    std::string s;
    for (int i = 0; i < PressFeatures::kNumColumns; ++i) s += "," + (i == 0 ? std::to_string(first) : "nan");
    return s;
  }
  fs::path dir_;
};

TEST_F(FeatureTableTest, ReadsOkRowsAndFeatureColumnsOnly) {
  const std::string path = Write({"\"a,1\",ok,aluminum,68900,10.5" + Features(1.5),
                                  "b,failed,cork,20,0" + Features(9.0), "c,ok,,0.41,12" + Features(0.25)});
  const FeatureTable t = ReadFeatureTable(path);
  ASSERT_EQ(t.size(), 2);  // the failed run is skipped
  EXPECT_EQ(t.columns, PressFeatures::Names());
  EXPECT_EQ(t.material[0], "aluminum");
  EXPECT_EQ(t.material[1], "E=0.41MPa");
  EXPECT_DOUBLE_EQ(t.modulus_MPa[0], 68900);
  EXPECT_DOUBLE_EQ(t.rows[1][0], 0.25);
  EXPECT_TRUE(std::isnan(t.rows[1][1]));
  EXPECT_EQ(t.line[1], 4);
  EXPECT_EQ(t.Column("hold_normal_force_true_N"), -1);  // ground truth never becomes a feature column
}

// The object column is optional: read where the sweep wrote it (`--objects`), "slab" where a file has none.
TEST_F(FeatureTableTest, ReadsTheObjectColumnAndItsShape) {
  const std::string path = Write({"a,ok,aluminum,68900,10" + Features(1.0), "b,ok,cork,20,10" + Features(2.0)});
  EXPECT_EQ(ReadFeatureTable(path).object, (std::vector<std::string>{"slab", "slab"}));
  std::string header = "run_id,status,material,modulus_MPa,object";
  for (const auto& n : PressFeatures::Names()) header += "," + n;
  {
    std::ofstream f(dir_ / "results.csv");
    f << header << "\n"
      << "a,ok,aluminum,68900,sphere:20" << Features(1.0) << "\n"
      << "b,ok,cork,20,cylinder:35" << Features(2.0) << "\n";
  }
  const FeatureTable t = ReadFeatureTable(path);
  EXPECT_EQ(t.object, (std::vector<std::string>{"sphere:20", "cylinder:35"}));
  EXPECT_EQ(ObjectShape(t.object[0]), "sphere");
  EXPECT_EQ(ObjectShape(t.object[1]), "cylinder");
  EXPECT_EQ(ObjectShape("slab"), "slab");
}

TEST_F(FeatureTableTest, ErrorsNameFileLineAndColumn) {
  auto message = [](const std::string& path) {
    try {
      ReadFeatureTable(path);
    } catch (const std::runtime_error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_NE(message((dir_ / "missing.csv").string()).find("missing.csv"), std::string::npos);
  std::string m = message(Write({}, /*drop_feature=*/true));
  EXPECT_NE(m.find("line 1"), std::string::npos) << m;
  EXPECT_NE(m.find(PressFeatures::Names()[0]), std::string::npos) << m;
  m = message(Write({"a,ok,cork,20,0" + Features(1.0), "b,ok,cork,20,0,xyz" + Features(1.0).substr(4)}));
  EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  m = message(Write({"a,ok,cork,twenty,0" + Features(1.0)}));
  EXPECT_NE(m.find("modulus_MPa"), std::string::npos) << m;
  EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  m = message(Write({"a,ok,cork,20,0" + Features(1.0) + ",extra"}));
  EXPECT_NE(m.find("fields"), std::string::npos) << m;
}

// Values are read whole and finite: a modulus or feature "inf" is refused, not taken as a huge number; a row
// whose features are all missing (empty or nan) is refused instead of training on the column means.
TEST_F(FeatureTableTest, InfiniteOrMalformedValuesAndAllEmptyFeaturesAreRefused) {
  auto message = [](const std::string& path) {
    try {
      ReadFeatureTable(path);
    } catch (const std::runtime_error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  const std::string first = PressFeatures::Names()[0];
  std::string m = message(Write({"a,ok,cork,inf,0" + Features(1.0)}));
  EXPECT_NE(m.find("line 2: column 'modulus_MPa': 'inf' is not a finite number"), std::string::npos) << m;
  m = message(Write({"a,ok,cork,20,0" + Features(1.0), "b,ok,cork,20,0,inf" + Features(1.0).substr(9)}));
  EXPECT_NE(m.find("line 3: column '" + first + "': 'inf' is not a finite number"), std::string::npos) << m;
  m = message(Write({"a,ok,cork,0x10,0" + Features(1.0)}));
  EXPECT_NE(m.find("'0x10' is not a number"), std::string::npos) << m;
  m = message(Write({"a,ok,cork,20,0,1.5abc" + Features(1.0).substr(9)}));
  EXPECT_NE(m.find("'1.5abc' is not a number"), std::string::npos) << m;
  std::string empty;
  for (int i = 0; i < PressFeatures::kNumColumns; ++i) empty += i % 2 ? ",nan" : ",";
  m = message(Write({"a,ok,cork,20,0" + Features(1.0), "b,ok,cork,20,0" + empty}));
  EXPECT_NE(m.find("line 3: every feature column is empty or nan"), std::string::npos) << m;
}

}  // namespace
}  // namespace palpate
