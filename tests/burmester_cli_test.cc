// End-to-end tests of `synth burmester`: the shipped five-pose task gives back the made-up
// crank-rocker it was made from (docs/burmester.md), and a task with another pose count is
// refused with the count it takes.
#include "src/io/csv.h"

#include "tests/run_outputs.h"
#include "tests/run_synth.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::ReadSummary;
using synth::testing::RunSynth;
using synth::testing::TaskPath;

fs::path TempDir(const std::string& name) {
  return synth::testing::MakeTempDir("synth_burmester_test", name);
}

// The crank-rocker of tasks/burmester-five-poses.yaml: A_x, A_y, B_x, B_y, C_x, C_y, D_x, D_y.
constexpr std::array<double, 8> kCrankRocker = {
    0.0, 0.0, 4.0, 0.0, 0.5, 0.8660254037844386, 3.3307433592589737, 2.9243966127774184};

TEST(BurmesterCommand, TheShippedTaskGivesBackItsCrankRockerWithinOneInTenToTheEight) {
  const fs::path out = TempDir("five") / "out";
  const CommandResult run = RunSynth("burmester " + TaskPath("burmester-five-poses.yaml") +
                                     " --quiet --seed 1 --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json summary = ReadSummary(out);
  EXPECT_EQ(summary["mechanism"], "burmester");
  EXPECT_EQ(summary["solutions"], 4);  // the classical count of five-pose dyads
  EXPECT_EQ(summary["real_solutions"], 4);
  EXPECT_EQ(summary["linkages"], 6);  // every pair of the 4 real dyads
  ASSERT_EQ(summary["dyads"].size(), 4u);
  const Expected<CsvTable> linkages = ReadCsvFile((out / "linkages.csv").string());
  ASSERT_TRUE(linkages.has_value());
  const std::array<const char*, 8> columns = {"A_x", "A_y", "B_x", "B_y",
                                              "C_x", "C_y", "D_x", "D_y"};
  int matches = 0;
  for (const std::vector<std::string>& row : linkages->rows) {
    double worst = 0;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const int column = linkages->Column(columns[k]);
      ASSERT_GE(column, 0) << columns[k];
      worst = std::max(
          worst, std::abs(std::stod(row[static_cast<std::size_t>(column)]) - kCrankRocker[k]));
    }
    if (worst < 1e-8) {
      ++matches;
      EXPECT_EQ(row[static_cast<std::size_t>(linkages->Column("grashof"))], "crank_rocker");
    }
  }
  EXPECT_EQ(matches, 1) << FormatCsv(*linkages);
}

// --filter keeps the rows that pass and renumbers them; configurations.csv follows.
TEST(BurmesterCommand, FilterKeepsTheCrankRockersAndTheirConfigurations) {
  const fs::path out = TempDir("filter") / "out";
  const CommandResult run =
      RunSynth("burmester " + TaskPath("burmester-five-poses.yaml") +
               " --quiet --seed 2 --filter grashof=crank_rocker --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Expected<CsvTable> linkages = ReadCsvFile((out / "linkages.csv").string());
  const Expected<CsvTable> configurations = ReadCsvFile((out / "configurations.csv").string());
  ASSERT_TRUE(linkages.has_value() && configurations.has_value());
  ASSERT_FALSE(linkages->rows.empty());
  for (const std::vector<std::string>& row : linkages->rows) {
    EXPECT_EQ(row[static_cast<std::size_t>(linkages->Column("grashof"))], "crank_rocker");
  }
  EXPECT_LT(linkages->rows.size(), 6u);
  EXPECT_EQ(configurations->rows.size(), 5 * linkages->rows.size());
}

TEST(BurmesterCommand, FourOrSixPosesAreRefusedWithTheValidCount) {
  for (int count : {4, 6}) {
    const fs::path dir = TempDir("count" + std::to_string(count));
    const fs::path task = dir / "t.yaml";
    std::ofstream file(task);
    file << "mechanism: burmester\nposes:\n";
    for (int k = 0; k < count; ++k) {
      file << "  - {x: " << k << ", y: " << k * k << ", theta: " << 7 * k << "}\n";
    }
    file.close();
    const CommandResult run =
        RunSynth("burmester " + task.string() + " --out " + (dir / "out").string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(task.string() + ":3:3: poses: " + std::to_string(count) +
                              " poses; motion generation by Burmester's method takes exactly 5 "
                              "poses"),
              std::string::npos)
        << run.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

}  // namespace
}  // namespace synth
