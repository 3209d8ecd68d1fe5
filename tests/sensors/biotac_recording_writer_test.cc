#include "systems/sensors/biotac_recording_writer.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

namespace palpate {
namespace {

namespace fs = std::filesystem;

class RecordingWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("palpate_h4_writer_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(RecordingWriterTest, WriterStreamsRowsAndChecksExtraValues) {
  const std::string p = Path("stream.csv.gz");
  {
    BioTacRecordingWriter w(p, false, {"flag"});
    BioTacFrame f;
    f.electrodes.fill(3000);
    f.pdc = 850;
    f.pac.fill(2040);
    std::vector<std::string> extra{"1"};
    for (int k = 0; k < 50; ++k) {
      f.t = 0.01 * k;
      w.WriteRow(BioTacRecordingRow::FromFrame(f), &extra);
    }
    EXPECT_EQ(w.rows_written(), 50);
    EXPECT_THROW(w.WriteRow(BioTacRecordingRow::FromFrame(f)), std::invalid_argument);
    w.Close();
  }
  const BioTacRecording r = BioTacRecording::Read(p);
  EXPECT_EQ(r.size(), 50);
  EXPECT_EQ(r.extra(49, 0), "1");
  EXPECT_EQ(r.rows[3].pac, 2040);
  EXPECT_THROW(BioTacRecordingWriter(Path("no_such_dir/x.csv"), false), std::runtime_error);
}

}  // namespace
}  // namespace palpate
