// End-to-end tests of `synth fourbar`: the count of the 5-point problem (Morgan & Wampler
// 1990: 36), the made-up four-bar among the linkages, certification, and task-file errors.
#include "src/io/csv.h"
#include "src/io/file_util.h"

#include "tests/run_synth.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::RunSynth;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("synth_fourbar_test_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

double ColumnValue(const CsvTable& table, std::size_t row, const char* name) {
  return *ParseNumber(table.rows[row][static_cast<std::size_t>(table.Column(name))]);
}

TEST(FourBarCommand, FindsAllThirtySixFivePointSolutionsAndTheMadeUpLinkage) {
  const fs::path dir = TempDir("five");
  const std::string task = std::string(SYNTH_SOURCE_DIR) + "/tasks/fourbar-five-points.yaml";
  const CommandResult run = RunSynth("fourbar " + task + " --quiet --seed 1 --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Expected<std::string> summary_text = ReadTextFile((dir / "out/summary.json").string());
  ASSERT_TRUE(summary_text.has_value());
  const nlohmann::json summary = nlohmann::json::parse(*summary_text);
  EXPECT_EQ(summary["solutions"], 36);
  EXPECT_EQ(summary["trace_test"]["passed"], true);
  EXPECT_LT(summary["trace_test"]["residual"].get<double>(), 1e-10);
  EXPECT_EQ(summary["units"], "mm");

  // The crank-rocker the task points were sampled from (see the task file).
  const double truth[8] = {0, 0, 40, 0, 8.104534588022096, 12.622064772118447, 38.830776610214699,
                           34.980464786288636};
  const char* columns[8] = {"A_x", "A_y", "B_x", "B_y", "C_x", "C_y", "D_x", "D_y"};
  const Expected<CsvTable> linkages = ReadCsvFile((dir / "out/linkages.csv").string());
  ASSERT_TRUE(linkages.has_value());
  int matches = 0;
  for (std::size_t r = 0; r < linkages->rows.size(); ++r) {
    double worst = 0;
    for (int k = 0; k < 8; ++k) {
      worst = std::max(worst, std::abs(ColumnValue(*linkages, r, columns[k]) - truth[k]) / 40.0);
    }
    if (worst < 1e-8) ++matches;
  }
  EXPECT_EQ(matches, 1);
  fs::remove_all(dir);
}

TEST(FourBarCommand, ReportsTaskFileErrorsWithPositions) {
  const fs::path dir = TempDir("errors");
  const fs::path task = dir / "bad.yaml";
  std::ofstream(task) << "mechanism: watt1\npoints:\n  - [0, 0]\n  - [1, oops]\n";
  const CommandResult run = RunSynth("fourbar " + task.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(task.string() + ":1:12: mechanism:"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(task.string() + ":4:9: points[1][1]:"), std::string::npos) << run.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace synth
