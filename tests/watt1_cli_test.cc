// End-to-end tests of `synth watt1`: task-file errors, the outputs of short runs (the full
// six-pose count of 5754 takes minutes and is a benchmark: bench/watt1_made_up.sh), and resume.
#include "src/io/csv.h"
#include "src/io/file_util.h"

#include "tests/run_outputs.h"
#include "tests/run_synth.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::ReadSummary;
using synth::testing::RunSynth;
using synth::testing::TaskPath;

fs::path TempDir(const std::string& name) {
  return synth::testing::MakeTempDir("synth_watt1_test", name);
}

TEST(Watt1Command, RejectsAPoseCountThatIsNotAnExactProblemWithItsPosition) {
  const fs::path dir = TempDir("bad");
  const fs::path task = dir / "w.yaml";
  std::ofstream(task) << "mechanism: watt1\n"
                         "poses:\n"
                         "  - {x: 0, y: 0, theta: 0}\n"
                         "  - {x: 1, y: 0, theta: 10}\n"
                         "fixed_pivots: {A: [0, 1]}\n";
  const CommandResult run = RunSynth("watt1 " + task.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find(task.string() + ":3:"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("valid: 6 poses with fixed_pivots {A, B}"), std::string::npos)
      << run.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Watt1Command, SixPosesWriteTheCognatePivotColumnsAndTheLoopLog) {
  const fs::path out = TempDir("six") / "out";
  const CommandResult run = RunSynth("watt1 " + TaskPath("watt1-six-poses.yaml") +
                                     " --quiet --seed 3 --target-count 30 --no-certify --out " +
                                     out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json summary = ReadSummary(out);
  EXPECT_EQ(summary["mechanism"], "watt1");
  EXPECT_EQ(summary["variant"], "six_poses_pivots_ab");
  EXPECT_EQ(summary["orbit_size"], 1);
  EXPECT_GE(summary["solutions"].get<int>(), 30);
  EXPECT_EQ(summary["termination"], "target_count");
  EXPECT_EQ(summary["units"], "mm");
  const Expected<CsvTable> linkages = ReadCsvFile((out / "linkages.csv").string());
  ASSERT_TRUE(linkages.has_value());
  for (const char* column : {"candidate", "cognate_class", "A_x", "G_y", "len_AB", "len_FG",
                             "cognate_B_x", "cognate_B_y"}) {
    EXPECT_GE(linkages->Column(column), 0) << column;
  }
  EXPECT_EQ(static_cast<int>(linkages->rows.size()), summary["linkages"].get<int>());
  const Expected<CsvTable> loops = ReadCsvFile((out / "loops.csv").string());
  ASSERT_TRUE(loops.has_value());
  EXPECT_EQ(static_cast<int>(loops->rows.size()), summary["loops"].get<int>());
}

TEST(Watt1Command, SevenPosesRunModuloTheCognateAndResume) {
  const fs::path out = TempDir("seven") / "out";
  // Stopped by its time limit long before the ~34,900 solutions, so the resumed run has work.
  const CommandResult run = RunSynth("watt1 " + TaskPath("watt1-seven-poses.yaml") +
                                     " --quiet --seed 2 --time-limit 1 --no-certify --out " +
                                     out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json first = ReadSummary(out);
  EXPECT_EQ(first["termination"], "time_limit");
  EXPECT_EQ(first["variant"], "seven_poses_pivot_a");
  EXPECT_EQ(first["orbit_size"], 2);
  const int classes = first["solution_classes"].get<int>();
  EXPECT_GT(classes, 0);
  EXPECT_EQ(first["solutions"].get<int>(), 2 * classes);
  const Expected<CsvTable> linkages = ReadCsvFile((out / "linkages.csv").string());
  ASSERT_TRUE(linkages.has_value());
  EXPECT_LT(linkages->Column("cognate_B_x"), 0);  // Ω is a symmetry here: cognates are rows

  // Resume continues from the checkpoint: it runs more loops and keeps what was found.
  const CommandResult resumed = RunSynth("resume " + out.string() + " --quiet --time-limit 3");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const nlohmann::json second = ReadSummary(out);
  EXPECT_GT(second["loops"].get<int>(), first["loops"].get<int>());
  EXPECT_GE(second["solution_classes"].get<int>(), classes);
  EXPECT_EQ(second["solutions"].get<int>(), 2 * second["solution_classes"].get<int>());
}

}  // namespace
}  // namespace synth
