// synth over MPI: `mpirun -np 2 synth ... --mpi` must give the result of the threaded run with
// the same seed, file for file. Skipped (with the reason) where synth was built without MPI
// or mpirun is missing.
#include "src/io/file_util.h"

#include "tests/run_synth.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace synth {
namespace {

namespace fs = std::filesystem;
using synth::testing::CommandResult;
using synth::testing::MakeTempDir;
using synth::testing::RunSynth;
using synth::testing::RunSynthWith;

std::string Read(const fs::path& path) {
  Expected<std::string> text = ReadTextFile(path.string());
  return text ? *text : std::string("<cannot read " + path.string() + ">");
}

// loops.csv without its "seconds" column (the 8th: each loop's wall time).
std::string LoopCountsOf(const fs::path& dir) {
  std::istringstream in(Read(dir / "loops.csv"));
  std::string line;
  std::string out;
  while (std::getline(in, line)) {
    std::size_t begin = 0;
    for (int field = 0; field < 7 && begin != std::string::npos; ++field) {
      begin = line.find(',', begin);
      if (begin != std::string::npos) ++begin;
    }
    const std::size_t end = begin == std::string::npos ? begin : line.find(',', begin);
    out += begin == std::string::npos ? line : line.substr(0, begin) + line.substr(end + 1);
    out += "\n";
  }
  return out;
}

// "mpirun -np <ranks> --oversubscribe", with what running as root in a container needs; empty
// when there is no mpirun.
std::string MpirunPrefix(int ranks) {
  const std::string mpirun = SYNTH_MPIEXEC;
  if (mpirun.empty() || !fs::exists(mpirun)) return "";
  std::string prefix = mpirun + " -np " + std::to_string(ranks) + " --oversubscribe";
  if (::geteuid() == 0) prefix += " --allow-run-as-root";
  return prefix;
}

#ifdef SYNTH_HAVE_MPI

class MpiRun : public ::testing::Test {
 protected:
  void SetUp() override {
    launcher_ = MpirunPrefix(2);
    if (launcher_.empty()) GTEST_SKIP() << "mpirun not found (apt install openmpi-bin)";
  }
  std::string launcher_;
};

TEST_F(MpiRun, TwoRanksSolveCyclicFiveAsTheThreadedRunDoes) {
  const fs::path dir = MakeTempDir("synth_mpi", "cyclic5");
  const std::string system = std::string(SYNTH_SOURCE_DIR) + "/tasks/cyclic5.yaml";
  const CommandResult threaded = RunSynth(
      "solve " + system + " --seed 4 --threads 2 --quiet --out " + (dir / "threads").string());
  ASSERT_EQ(threaded.exit_code, 0) << threaded.output;
  const CommandResult mpi = RunSynthWith(
      launcher_, "solve " + system + " --seed 4 --threads 1 --mpi --out " + (dir / "mpi").string());
  ASSERT_EQ(mpi.exit_code, 0) << mpi.output;
  EXPECT_NE(mpi.output.find("mpi: 2 ranks"), std::string::npos) << mpi.output;
  EXPECT_NE(Read(dir / "mpi" / "summary.json").find("\"solutions\": 70"), std::string::npos);
  EXPECT_EQ(Read(dir / "mpi" / "solutions.csv"), Read(dir / "threads" / "solutions.csv"));
  EXPECT_EQ(LoopCountsOf(dir / "mpi"), LoopCountsOf(dir / "threads"));
  fs::remove_all(dir);
}

// More ranks than cores: each worker gets fewer batches and they come back in another order
// than on two ranks; the merge in start order must still give the threaded run's result.
TEST_F(MpiRun, FourOversubscribedRanksFindTheSevenPointFourBarsOfTheThreadedRun) {
  const std::string four_ranks = MpirunPrefix(4);
  const fs::path dir = MakeTempDir("synth_mpi", "fourbar7x4");
  const std::string task = std::string(SYNTH_SOURCE_DIR) + "/tasks/fourbar-seven-points.yaml";
  const std::string common = " --seed 3 --no-certify --no-cache --quiet --out ";
  const CommandResult threaded =
      RunSynth("fourbar " + task + common + (dir / "threads").string() + " --threads 2");
  ASSERT_EQ(threaded.exit_code, 0) << threaded.output;
  const CommandResult mpi =
      RunSynthWith(four_ranks, "fourbar " + task + " --seed 3 --no-certify --no-cache --out " +
                                   (dir / "mpi").string() + " --threads 1 --mpi");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.output;
  EXPECT_NE(mpi.output.find("mpi: 4 ranks"), std::string::npos) << mpi.output;
  EXPECT_NE(Read(dir / "mpi" / "summary.json").find("\"solutions\": 486"), std::string::npos);
  EXPECT_EQ(Read(dir / "mpi" / "solutions.csv"), Read(dir / "threads" / "solutions.csv"));
  EXPECT_EQ(Read(dir / "mpi" / "linkages.csv"), Read(dir / "threads" / "linkages.csv"));
  EXPECT_EQ(LoopCountsOf(dir / "mpi"), LoopCountsOf(dir / "threads"));
  fs::remove_all(dir);
}

TEST_F(MpiRun, TwoRanksFindTheSevenPointFourBarsOfTheThreadedRunAndResume) {
  const fs::path dir = MakeTempDir("synth_mpi", "fourbar7");
  const std::string task = std::string(SYNTH_SOURCE_DIR) + "/tasks/fourbar-seven-points.yaml";
  const std::string common = " --seed 2 --no-certify --no-cache --quiet --out ";
  const CommandResult threaded =
      RunSynth("fourbar " + task + common + (dir / "threads").string() + " --threads 2");
  ASSERT_EQ(threaded.exit_code, 0) << threaded.output;
  // The MPI run is stopped by its time limit (it needs about a second; a run that finished
  // first is said so) and resumed over MPI, which must then do the remaining loops.
  const fs::path mpi_dir = dir / "mpi";
  CommandResult mpi = RunSynthWith(launcher_, "fourbar " + task + common + mpi_dir.string() +
                                                  " --threads 1 --mpi --time-limit 0.2");
  ASSERT_TRUE(mpi.exit_code == 0) << mpi.output;
  const nlohmann::json stopped = nlohmann::json::parse(Read(mpi_dir / "summary.json"));
  mpi = RunSynthWith(launcher_, "resume " + mpi_dir.string() + " --mpi --quiet");
  ASSERT_EQ(mpi.exit_code, 0) << mpi.output;
  const nlohmann::json resumed = nlohmann::json::parse(Read(mpi_dir / "summary.json"));
  if (stopped["termination"] == "time_limit") {
    EXPECT_GT(resumed["loops"].get<int>(), stopped["loops"].get<int>());
  } else {
    std::printf("note: the first MPI run finished within its time limit; resume had no work\n");
  }
  EXPECT_NE(Read(mpi_dir / "summary.json").find("\"solutions\": 486"), std::string::npos)
      << Read(mpi_dir / "summary.json");
  EXPECT_EQ(Read(mpi_dir / "solutions.csv"), Read(dir / "threads" / "solutions.csv"));
  EXPECT_EQ(Read(mpi_dir / "linkages.csv"), Read(dir / "threads" / "linkages.csv"));
  EXPECT_EQ(LoopCountsOf(mpi_dir), LoopCountsOf(dir / "threads"));
  fs::remove_all(dir);
}

#else

TEST(MpiRun, SaysThatThisBuildHasNoMpi) {
  const CommandResult result = RunSynth("solve " + std::string(SYNTH_SOURCE_DIR) +
                                        "/tasks/cyclic5.yaml --mpi --quiet --out " +
                                        MakeTempDir("synth_mpi", "none").string());
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("built without MPI"), std::string::npos) << result.output;
  GTEST_SKIP() << "synth was built without MPI: the two-rank runs are skipped";
}

#endif

}  // namespace
}  // namespace synth
