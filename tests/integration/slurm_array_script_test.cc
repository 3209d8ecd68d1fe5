// examples/slurm/sweep_array.sh without a cluster: Slurm's environment variables as an array task sees them, and
// stand-ins for palpate and sbatch that print their arguments. The shard count is the sweep's (SHARDS, or the
// shard folders already in SWEEP_DIR, or the array 1..K of a first submission), never the size of a resubmitted
// part of the array, and the first task of each submission submits the merge. The real-Slurm test
// (tests/integration/slurm_cluster_test.sh) runs the same script on slurmctld and slurmd.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "systems/common/subprocess.h"

namespace palpate {
namespace {

namespace fs = std::filesystem;

class SlurmArrayScriptTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempDir() + "/slurm_array_script_" + std::to_string(::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_ + "/bin");
    Stub("palpate", "echo \"palpate $*\"");
    Stub("sbatch", "echo \"sbatch $*\"");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Stub(const std::string& name, const std::string& body) {
    const std::string path = dir_ + "/bin/" + name;
    std::ofstream(path) << "#!/bin/bash\n" << body << "\n";
    ::chmod(path.c_str(), 0755);
  }

  // Runs the script as array task `task` of a submission of tasks min..max, with extra environment `env`.
  SubprocessResult Task(int task, int min, int max, const std::vector<std::string>& env = {}) {
    std::vector<std::string> argv = {"env",
                                     "PATH=" + dir_ + "/bin:/usr/bin:/bin",
                                     "PALPATE=" + dir_ + "/bin/palpate",
                                     "SWEEP_DIR=" + dir_ + "/sweep",
                                     "SLURM_ARRAY_JOB_ID=41",
                                     "SLURM_ARRAY_TASK_ID=" + std::to_string(task),
                                     "SLURM_ARRAY_TASK_MIN=" + std::to_string(min),
                                     "SLURM_ARRAY_TASK_MAX=" + std::to_string(max),
                                     "SLURM_ARRAY_TASK_COUNT=" + std::to_string(max - min + 1)};
    argv.insert(argv.end(), env.begin(), env.end());
    argv.push_back("bash");
    argv.push_back(std::string(PALPATE_SOURCE_DIR) + "/examples/slurm/sweep_array.sh");
    return RunSubprocess(argv, {"", "", 30.0});
  }

  std::string dir_;
};

TEST_F(SlurmArrayScriptTest, FirstSubmissionTakesTheShardCountFromTheArray) {
  const SubprocessResult first = Task(1, 1, 4);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("--shard 1/4 --out " + dir_ + "/sweep/shard-1-of-4"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("sbatch --dependency=afterany:41"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("--merge 4"), std::string::npos) << first.output;
  const SubprocessResult second = Task(2, 1, 4);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("--shard 2/4"), std::string::npos) << second.output;
  EXPECT_EQ(second.output.find("sbatch"), std::string::npos) << "only the first task submits the merge";
}

// `sbatch --array=3`: one task, SLURM_ARRAY_TASK_COUNT 1, and still shard 3 of the sweep's 4, merged after it.
TEST_F(SlurmArrayScriptTest, SingleTaskResumeRunsItsShardOfTheSweepAndMergesAgain) {
  for (int k : {1, 2, 4}) fs::create_directories(dir_ + "/sweep/shard-" + std::to_string(k) + "-of-4");
  const SubprocessResult r = Task(3, 3, 3);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--shard 3/4 --out " + dir_ + "/sweep/shard-3-of-4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--merge 4"), std::string::npos) << r.output;
  // SHARDS, when given, is the count.
  const SubprocessResult s = Task(3, 3, 3, {"SHARDS=6"});
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("--shard 3/6"), std::string::npos) << s.output;
}

TEST_F(SlurmArrayScriptTest, AShardCountItCannotKnowIsRefused) {
  // No shard folders yet and an array that is not 1..K: which K is meant cannot be known.
  SubprocessResult r = Task(3, 3, 3);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("set SHARDS=K"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("palpate sweep"), std::string::npos) << r.output;
  // A task beyond the sweep's shards.
  r = Task(5, 5, 5, {"SHARDS=4"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("task 5 is not a shard of the 4 of this sweep"), std::string::npos) << r.output;
  // Shards of two counts in one folder.
  fs::create_directories(dir_ + "/sweep/shard-1-of-4");
  fs::create_directories(dir_ + "/sweep/shard-1-of-2");
  r = Task(1, 1, 1);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("holds shards of different counts"), std::string::npos) << r.output;
  r = Task(1, 1, 1, {"SHARDS=x"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the shard count 'x' is not a whole number"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace palpate
