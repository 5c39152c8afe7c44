// End-to-end tests of the solution cache of `synth fourbar` (docs/warm-start.md): a certified
// cold run fills the cache, a second task of the same shape (points of another made-up
// four-bar with the same ground pivots) is warm-started from it and gives the linkages of a
// cold run of that task; a damaged cache entry falls back to monodromy. Also `--svg N`.
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/mechanisms/fourbar.h"

#include "tests/run_outputs.h"
#include "tests/run_synth.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::ReadSummary;
using synth::testing::RunSynth;
using synth::testing::TaskPath;

// Joints of the shipped tasks are of order 40 mm; distances are compared relative to this.
constexpr double kScale = 40;

// A crank-rocker with the ground pivots of tasks/fourbar-five-points.yaml, A = (0, 0) and
// B = (40, 0): crank AC = 10, coupler CD ≈ 40.2, rocker BD ≈ 33.5 (Grashof, crank shortest).
MadeUpFourBar SecondFourBar() {
  MadeUpFourBar linkage;
  linkage.A = {0, 0};
  linkage.B = {40, 0};
  linkage.C0 = 10 * Eigen::Vector2d(std::cos(1.9), std::sin(1.9));
  linkage.D0 = {30, 32};
  linkage.P0 = {5, 38};
  return linkage;
}

// A five-point task through points of SecondFourBar's coupler curve.
std::string WriteSecondTask(const fs::path& dir) {
  const std::vector<Eigen::Vector2d> points =
      SampleCouplerPoints(SecondFourBar(), {0.0, 0.9, 1.8, 2.7, 3.6}, nullptr);
  EXPECT_EQ(points.size(), 5u);
  const fs::path path = dir / "second-five-points.yaml";
  std::ofstream out(path);
  out << "mechanism: fourbar\nunits: mm\nfixed_pivots:\n  A: [0, 0]\n  B: [40, 0]\npoints:\n";
  char line[128];
  for (const Eigen::Vector2d& p : points) {
    std::snprintf(line, sizeof(line), "  - [%.17g, %.17g]\n", p.x(), p.y());
    out << line;
  }
  return path.string();
}

struct Joints {
  Eigen::Vector2d A, B, C, D;
};

std::vector<Joints> LinkageJoints(const fs::path& out) {
  const Expected<CsvTable> table = ReadCsvFile((out / "linkages.csv").string());
  EXPECT_TRUE(table.has_value());
  std::vector<Joints> rows;
  if (!table) return rows;
  auto value = [&](std::size_t r, const char* name) {
    return *ParseNumber(table->rows[r][static_cast<std::size_t>(table->Column(name))]);
  };
  for (std::size_t r = 0; r < table->rows.size(); ++r) {
    rows.push_back({{value(r, "A_x"), value(r, "A_y")},
                    {value(r, "B_x"), value(r, "B_y")},
                    {value(r, "C_x"), value(r, "C_y")},
                    {value(r, "D_x"), value(r, "D_y")}});
  }
  return rows;
}

double JointDistance(const Joints& u, const Joints& v) {
  return std::max(
             {(u.A - v.A).norm(), (u.B - v.B).norm(), (u.C - v.C).norm(), (u.D - v.D).norm()}) /
         kScale;
}

// Every row of `a` matches exactly one row of `b` (joints within 1e-8 relative) and back.
void ExpectSameLinkages(const std::vector<Joints>& a, const std::vector<Joints>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    int matches = 0;
    for (const Joints& other : b) matches += JointDistance(a[i], other) < 1e-8 ? 1 : 0;
    EXPECT_EQ(matches, 1) << "row " << i;
  }
}

std::vector<fs::path> CacheFiles(const fs::path& cache) {
  std::vector<fs::path> files;
  if (!fs::is_directory(cache)) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(cache)) files.push_back(e.path());
  return files;
}

TEST(WarmStart, SecondTaskOfTheSameShapeIsWarmStartedAndGivesTheColdLinkages) {
  const fs::path dir = synth::testing::MakeTempDir("synth_warm_start_test", "second");
  const fs::path cache = dir / "cache";
  const std::string first = TaskPath("fourbar-five-points.yaml");
  const std::string second = WriteSecondTask(dir);
  const std::string common = " --quiet --seed 1 --cache " + cache.string() + " --out ";

  // Cold and certified: the set goes into the cache.
  const CommandResult cold = RunSynth("fourbar " + first + common + (dir / "first").string());
  ASSERT_EQ(cold.exit_code, 0) << cold.output;
  const nlohmann::json cold_summary = ReadSummary(dir / "first");
  EXPECT_EQ(cold_summary["warm_start"]["used"], false);
  EXPECT_EQ(cold_summary["cache_store"]["written"], true);
  // The test ran at a random complex point, where the cache then stores the set.
  EXPECT_EQ(cold_summary["trace_test"]["point"], "random");
  const std::vector<fs::path> files = CacheFiles(cache);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_TRUE(files[0].filename().string().starts_with("fourbar-"));

  // Warm: one parameter homotopy from the cache point; completeness is inherited from the
  // certified entry, so no trace test runs.
  const CommandResult warm = RunSynth("fourbar " + second + common + (dir / "warm").string());
  ASSERT_EQ(warm.exit_code, 0) << warm.output;
  EXPECT_NE(warm.output.find("warm start from " + files[0].string() + ": 36 solutions"),
            std::string::npos)
      << warm.output;
  const nlohmann::json summary = ReadSummary(dir / "warm");
  EXPECT_EQ(summary["warm_start"]["used"], true);
  EXPECT_EQ(summary["warm_start"]["cache"], files[0].string());
  EXPECT_EQ(summary["warm_start"]["paths"], 36);
  EXPECT_EQ(summary["warm_start"]["failed"], 0);
  EXPECT_EQ(summary["solutions"], 36);
  EXPECT_EQ(summary["loops"], 0);
  // The homotopy's paths are one segment each.
  EXPECT_EQ(summary["segments_tracked"], summary["paths_tracked"]);
  EXPECT_GE(summary["paths_tracked"].get<int>(), 36);
  EXPECT_EQ(summary["trace_test"]["performed"], false);
  EXPECT_EQ(summary["trace_test"]["passed"], true);
  EXPECT_EQ(summary["trace_test"]["inherited_from"], files[0].string());
  EXPECT_GT(summary["linkages"].get<int>(), 0);

  // On request the warm set gets a trace test of its own, which it passes.
  const CommandResult tested =
      RunSynth("fourbar " + second + common + (dir / "tested").string() + " --test-warm-start");
  ASSERT_EQ(tested.exit_code, 0) << tested.output;
  const nlohmann::json tested_summary = ReadSummary(dir / "tested");
  EXPECT_EQ(tested_summary["warm_start"]["used"], true);
  EXPECT_EQ(tested_summary["trace_test"]["performed"], true);
  EXPECT_EQ(tested_summary["trace_test"]["passed"], true);
  EXPECT_FALSE(tested_summary["trace_test"].contains("inherited_from"));

  // The same linkages as a cold run of the second task.
  const CommandResult reference = RunSynth(
      "fourbar " + second + " --quiet --seed 1 --no-cache --out " + (dir / "reference").string());
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const nlohmann::json reference_summary = ReadSummary(dir / "reference");
  EXPECT_EQ(reference_summary["warm_start"]["used"], false);
  EXPECT_EQ(reference_summary["solutions"], 36);
  EXPECT_EQ(reference_summary["linkages"], summary["linkages"]);
  // Krawczyk's certificates are computed on the warm set as on the cold one.
  EXPECT_EQ(reference_summary["certified_solutions"], summary["certified_solutions"]);
  ExpectSameLinkages(LinkageJoints(dir / "warm"), LinkageJoints(dir / "reference"));

  // Nothing to resume after a warm start.
  const CommandResult resume = RunSynth("resume " + (dir / "warm").string() + " --quiet");
  EXPECT_EQ(resume.exit_code, 0) << resume.output;
  EXPECT_NE(resume.output.find("nothing to resume"), std::string::npos) << resume.output;
  fs::remove_all(dir);
}

TEST(WarmStart, ADamagedCacheEntryFallsBackToMonodromyWithAMessage) {
  const fs::path dir = synth::testing::MakeTempDir("synth_warm_start_test", "damaged");
  const fs::path cache = dir / "cache";
  const std::string task = TaskPath("fourbar-five-points.yaml");
  const std::string common = " --quiet --seed 1 --cache " + cache.string() + " --out ";
  ASSERT_EQ(RunSynth("fourbar " + task + common + (dir / "cold").string()).exit_code, 0);
  const std::vector<fs::path> files = CacheFiles(cache);
  ASSERT_EQ(files.size(), 1u);

  // Change one digit of a stored number.
  Expected<std::string> text = ReadTextFile(files[0].string());
  ASSERT_TRUE(text.has_value());
  const std::size_t at = text->find("representatives");
  ASSERT_NE(at, std::string::npos);
  const std::size_t digit = text->find_first_of("123456789", text->find('\n', at) + 1);
  (*text)[digit] = (*text)[digit] == '9' ? '8' : '9';
  ASSERT_TRUE(WriteFileAtomically(files[0].string(), *text, nullptr));

  const CommandResult run = RunSynth("fourbar " + task + common + (dir / "fallback").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("not used"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("checksum mismatch"), std::string::npos) << run.output;
  const nlohmann::json summary = ReadSummary(dir / "fallback");
  EXPECT_EQ(summary["warm_start"]["used"], false);
  EXPECT_NE(summary["warm_start"]["message"].get<std::string>().find("checksum"),
            std::string::npos);
  EXPECT_EQ(summary["solutions"], 36);
  EXPECT_GT(summary["loops"].get<int>(), 0);
  EXPECT_EQ(summary["trace_test"]["performed"], true);
  EXPECT_EQ(summary["trace_test"]["passed"], true);
  // The fallback's certified set replaces the damaged entry.
  EXPECT_EQ(summary["cache_store"]["written"], true);
  EXPECT_TRUE(ReadTextFile(files[0].string()).has_value());
  fs::remove_all(dir);
}

TEST(SvgFlag, DrawsTheTopCandidatesAfterTheRun) {
  const fs::path dir = synth::testing::MakeTempDir("synth_warm_start_test", "svg");
  const CommandResult run =
      RunSynth("fourbar " + TaskPath("fourbar-five-points.yaml") +
               " --quiet --seed 1 --no-cache --svg 2 --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "drawings" / "candidate-0.svg")) << run.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "drawings" / "candidate-1.svg")) << run.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "drawings" / "candidate-1-animated.svg"));
  EXPECT_FALSE(fs::exists(dir / "out" / "drawings" / "candidate-2.svg"));
  const nlohmann::json summary = ReadSummary(dir / "out");
  EXPECT_EQ(summary["warm_start"]["used"], false);
  EXPECT_EQ(summary["cache_store"]["written"], false);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace synth
