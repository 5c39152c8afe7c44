// End-to-end checks that synth does not call an incomplete set complete: the stopping rule on
// small problems, and the scope of a passed trace test when the family was not shown
// irreducible.
#include "src/io/system_file.h"
#include "src/solver/test_systems.h"

#include "tests/run_outputs.h"
#include "tests/run_synth.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::MakeTempDir;
using synth::testing::ReadSummary;
using synth::testing::RunSynth;
using synth::testing::TaskPath;

std::string WriteSystem(const fs::path& dir, const std::string& name,
                        const PolynomialSystem& system) {
  SystemFile file;
  file.system = system;
  const fs::path path = dir / name;
  std::ofstream(path) << FormatSystemFile(file);
  return path.string();
}

TEST(Soundness, TheQuadraticTaskFindsAllFourSolutionsWithTheDefaults) {
  // Seeds 1, 15 and 18 stopped at 2 of the 4 solutions under the stopping rule alone.
  const fs::path dir = MakeTempDir("synth_soundness", "quadratic");
  for (int seed : {1, 15, 18}) {
    const fs::path out = dir / std::to_string(seed);
    const CommandResult run = RunSynth("solve " + TaskPath("quadratic.yaml") + " --quiet --seed " +
                                       std::to_string(seed) + " --out " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(ReadSummary(out)["solutions"], 4) << "seed " << seed;
  }
}

TEST(Soundness, APassedTestOnAFamilyShownIrreducibleHasFullScope) {
  const fs::path dir = MakeTempDir("synth_soundness", "dense");
  const fs::path out = dir / "run";
  const CommandResult run =
      RunSynth("solve " + WriteSystem(dir, "dense3.yaml", DenseQuadraticFamily(3)) +
               " --quiet --seed 1 --certify --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json summary = ReadSummary(out);
  EXPECT_EQ(summary["solutions"], 8);
  EXPECT_EQ(summary["trace_test"]["passed"], true);
  EXPECT_EQ(summary["trace_test"]["scope"], "full");
  EXPECT_NE(summary["trace_test"]["scope_reason"].get<std::string>().find("constant-term"),
            std::string::npos);
  EXPECT_EQ(run.output.find("covers only the component"), std::string::npos) << run.output;
}

TEST(Soundness, KatsuraWithEveryCoefficientAParameterIsNotCalledComplete) {
  // 2^n solutions at a generic point; monodromy from a random start pair reaches 30 of 32
  // (n = 5) and 54 of 64 (n = 6), and the trace test of that component passes. The family is
  // not shown irreducible, so the run must say "component" and exit 3, never 0 on a short set.
  const fs::path dir = MakeTempDir("synth_soundness", "katsura");
  for (int n : {5, 6}) {
    const std::string system =
        WriteSystem(dir, "katsura" + std::to_string(n) + ".yaml", KatsuraCoefficientFamily(n));
    const fs::path out = dir / ("run" + std::to_string(n));
    const CommandResult run =
        RunSynth("solve " + system + " --quiet --seed 1 --certify --out " + out.string());
    const nlohmann::json summary = ReadSummary(out);
    const int found = summary["solutions"].get<int>();
    EXPECT_LE(found, 1 << n);
    if (found < (1 << n)) {
      EXPECT_NE(run.exit_code, 0) << "n=" << n << ": " << run.output;
    }
    if (run.exit_code == 0) {
      EXPECT_EQ(found, 1 << n);
      EXPECT_EQ(summary["trace_test"]["scope"], "full");
    }
    EXPECT_EQ(summary["trace_test"]["scope"], "component") << "n=" << n;
    EXPECT_FALSE(summary["trace_test"]["scope_reason"].get<std::string>().empty());
    EXPECT_EQ(run.exit_code, 3) << "n=" << n << ": " << run.output;
    EXPECT_NE(run.output.find("covers only the component"), std::string::npos) << run.output;

    // synth certify of the same set says so too.
    const CommandResult certify = RunSynth("certify " + out.string() + " --quiet");
    EXPECT_EQ(certify.exit_code, 3) << certify.output;
    if (certify.output.find("trace test: passed") != std::string::npos) {
      EXPECT_NE(certify.output.find("scope: component"), std::string::npos) << certify.output;
    }
  }
}

}  // namespace
}  // namespace synth
