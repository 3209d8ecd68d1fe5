#include "systems/sensors/biotac_recording.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include "systems/sensors/biotac_recording_writer.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

const char* kHeader = "t_s,E1,E2,E3,E4,E5,E6,E7,E8,E9,E10,E11,E12,E13,E14,E15,E16,E17,E18,E19,PDC,PAC,TDC,TAC";

std::string Row(double t, int e7 = 3279) {
  return std::to_string(t) + ",3238,3665,3661,3550,3649,3466," + std::to_string(e7) +
         ",3401,3379,3476,3084,3616,3643,3479,3630,3507,3603,3660,3627,860,2051,1937,2056";
}

class RecordingFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("palpate_h4_rec_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  // The message of the refusal, or a marker if the file was accepted.
  static std::string Error(const std::string& path) {
    try {
      BioTacRecording::Read(path);
    } catch (const std::runtime_error& e) { return e.what(); }
    return "(accepted)";
  }
  static void ExpectRefused(const std::string& path, int line, int column, const std::string& words) {
    const std::string e = Error(path);
    const std::string where =
        "recording '" + path + "', line " + std::to_string(line) + ", column " + std::to_string(column) + ":";
    EXPECT_NE(e.find(where), std::string::npos) << "expected '" << where << "' in: " << e;
    EXPECT_NE(e.find(words), std::string::npos) << "expected '" << words << "' in: " << e;
  }
  fs::path dir_;
};

TEST_F(RecordingFileTest, ReadsAPlainFile) {
  const std::string p = Write("ok.csv", std::string(kHeader) + "\n" + Row(0.0) + "\n" + Row(0.01, 3270) + "\r\n\n");
  const BioTacRecording r = BioTacRecording::Read(p);
  ASSERT_EQ(r.size(), 2);
  EXPECT_FALSE(r.has_force_ref);
  EXPECT_DOUBLE_EQ(r.rows[1].t, 0.01);
  EXPECT_DOUBLE_EQ(r.rows[1].E[6], 3270);
  EXPECT_DOUBLE_EQ(r.rows[0].tac, 2056);
  EXPECT_FALSE(r.rows[0].F_ref.allFinite());
}

TEST_F(RecordingFileTest, RefusesMissingColumns) {
  std::string header = kHeader;
  header.replace(header.find(",E7,"), 4, ",");
  ExpectRefused(Write("nocol.csv", header + "\n"), 1, 24, "missing column 'E7'");
  ExpectRefused(Write("empty.csv", ""), 1, 1, "empty file");
  ExpectRefused(Write("dup.csv", std::string(kHeader) + ",E7\n"), 1, 25, "appears twice");
  ExpectRefused(Write("partial_force.csv", std::string(kHeader) + ",Fx_ref,Fz_ref\n"), 1, 27, "'Fy_ref'");
}

TEST_F(RecordingFileTest, RefusesBadValuesNamingLineAndColumn) {
  const std::string h = std::string(kHeader) + "\n";
  std::string bad = Row(0.01);
  bad.replace(bad.find(",3401,"), 6, ",34o1,");  // E8 is column 9
  ExpectRefused(Write("nan.csv", h + Row(0.0) + "\n" + bad + "\n"), 3, 9, "column 'E8': '34o1' is not a number");
  ExpectRefused(Write("range.csv", h + Row(0.0) + "\n" + Row(0.01, 4096) + "\n"), 3, 8, "outside the 12-bit range");
  ExpectRefused(Write("neg.csv", h + Row(0.0, -1) + "\n"), 2, 8, "outside the 12-bit range");
  ExpectRefused(Write("time.csv", h + Row(0.0) + "\n" + Row(0.02) + "\n" + Row(0.01) + "\n"), 4, 1,
                "does not increase");
  ExpectRefused(Write("same_time.csv", h + Row(0.0) + "\n" + Row(0.0) + "\n"), 3, 1, "does not increase");
  std::string shortrow = Row(0.01);
  shortrow = shortrow.substr(0, shortrow.rfind(','));  // drop TAC (column 24)
  ExpectRefused(Write("short.csv", h + Row(0.0) + "\n" + shortrow + "\n"), 3, 24, "missing value for column 'TAC'");
  ExpectRefused(Write("long.csv", h + Row(0.0) + ",7\n"), 2, 25, "surplus value '7'");
  ExpectRefused(Write("blank.csv", h + Row(0.0).replace(0, 8, "") + "\n"), 2, 1,
                "column 't_s': an empty value is not a number");
  ExpectRefused(Write("inf.csv", h + Row(0.0).replace(0, 8, "inf") + "\n"), 2, 1, "not a finite number");
  // Only whole decimal numbers: hex is not read as 16, trailing text is not dropped.
  std::string hex = Row(0.01);
  hex.replace(hex.find(",3401,"), 6, ",0x10,");
  ExpectRefused(Write("hex.csv", h + Row(0.0) + "\n" + hex + "\n"), 3, 9, "column 'E8': '0x10' is not a number");
  ExpectRefused(Write("suffix.csv", h + Row(0.0).replace(0, 8, "0.5s") + "\n"), 2, 1,
                "column 't_s': '0.5s' is not a number");
  // Spaces around a value are allowed (and only they).
  std::string spaced = Row(0.01);
  spaced.replace(spaced.find(",3401,"), 6, ", 3401 ,");
  EXPECT_DOUBLE_EQ(BioTacRecording::Read(Write("spaced.csv", h + Row(0.0) + "\n" + spaced + "\n")).rows[1].E[7], 3401);
}

TEST_F(RecordingFileTest, RefusesANonexistentFile) {
  const std::string e = Error(Path("missing.csv.gz"));
  EXPECT_NE(e.find("missing.csv.gz"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

TEST_F(RecordingFileTest, GzipRoundTripKeepsForcesAndExtraColumns) {
  BioTacRecording rec;
  rec.has_force_ref = true;
  rec.extra_columns = {"phase", "note"};
  for (int k = 0; k < 300; ++k) {
    BioTacRecordingRow row;
    row.t = 0.01 * k;
    for (int i = 0; i < 19; ++i) row.E[i] = 3000 + i + (k % 7);
    row.pdc = 800 + k * 0.5;
    row.pac = 2048 - (k % 3);
    row.tdc = 1900;
    row.tac = 2040.25;
    row.F_ref = Eigen::Vector3d(0.1 * k, -1.0 / 3.0, 1e-7 * k);
    rec.rows.push_back(row);
    rec.extra_values.push_back(std::to_string(k % 4));
    rec.extra_values.push_back(k % 2 ? "press" : "hold");
  }
  const std::string gz = Path("round.csv.gz");
  rec.Write(gz);
  // It is gzip (magic bytes), and smaller than the text.
  std::ifstream raw(gz, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  raw.read(reinterpret_cast<char*>(magic), 2);
  EXPECT_EQ(magic[0], 0x1f);
  EXPECT_EQ(magic[1], 0x8b);
  const std::string plain = Path("round.csv");
  rec.Write(plain);
  EXPECT_LT(fs::file_size(gz), fs::file_size(plain) / 2);

  for (const std::string& p : {gz, plain}) {
    const BioTacRecording back = BioTacRecording::Read(p);
    ASSERT_EQ(back.size(), rec.size());
    EXPECT_TRUE(back.has_force_ref);
    EXPECT_EQ(back.extra_columns, rec.extra_columns);
    EXPECT_EQ(back.extra_values, rec.extra_values);
    for (int k = 0; k < rec.size(); ++k) {
      EXPECT_EQ(back.rows[k].t, rec.rows[k].t);
      EXPECT_EQ(back.rows[k].E, rec.rows[k].E);
      EXPECT_EQ(back.rows[k].pdc, rec.rows[k].pdc);
      EXPECT_EQ(back.rows[k].pac, rec.rows[k].pac);
      EXPECT_EQ(back.rows[k].tac, rec.rows[k].tac);
      EXPECT_EQ(back.rows[k].F_ref, rec.rows[k].F_ref);  // shortest round-trip text: exact
    }
  }
}

TEST_F(RecordingFileTest, ACorruptGzipFileIsRefused) {
  const std::string good = Path("good.csv.gz");
  {
    BioTacRecordingWriter w(good, false);
    BioTacRecordingRow row;
    row.E.fill(3000);
    for (int k = 0; k < 2000; ++k) {
      row.t = 0.01 * k;
      row.pdc = 800 + k % 50;
      w.WriteRow(row);
    }
  }
  // Truncate the compressed stream in the middle: reading must fail (zlib reports the early end, or the cut last
  // line is refused), not return a short recording that looks whole.
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = Path("cut.csv.gz");
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  const std::string e = Error(cut);
  EXPECT_NE(e.find("cut.csv.gz"), std::string::npos) << e;
  EXPECT_NE(e, "(accepted)");
}

// Bytes after the gzip stream are refused naming the file (zlib's gzread ignores them); a file of two gzip members,
// which gzip itself reads as one, is read whole.
TEST_F(RecordingFileTest, BytesAfterTheGzipStreamAreRefused) {
  auto gz = [&](const std::string& name, const std::string& text) {
    gzFile f = gzopen(Path(name).c_str(), "wb");
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    std::ifstream in(Path(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string h = std::string(kHeader) + "\n";
  const std::string one = gz("one.csv.gz", h + Row(0.0) + "\n");
  const std::string two = gz("two.csv.gz", Row(0.01) + "\n");
  const std::string glued = Path("glued.csv.gz");
  std::ofstream(glued, std::ios::binary) << one << two;
  EXPECT_EQ(BioTacRecording::Read(glued).size(), 2);
  const std::string trailing = Path("trailing.csv.gz");
  std::ofstream(trailing, std::ios::binary) << one << "0.02,3238,garbage\n";
  EXPECT_EQ(Error(trailing), "recording '" + trailing + "': 18 bytes after the end of the gzip stream (at byte " +
                                 std::to_string(one.size()) + " of " + std::to_string(one.size() + 18) +
                                 "): the file is not one gzip file");
}

}  // namespace
}  // namespace palpate
