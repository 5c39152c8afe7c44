// synth rank and --filter/--sort: re-ranking a finished run gives the rows a fresh run with
// the same flags writes.
#include "src/io/file_util.h"
#include "tests/run_outputs.h"
#include "tests/run_synth.h"
#include "tests/temp_dir_fixture.h"

#include <gtest/gtest.h>

#include <string>

namespace synth::testing {
namespace {

class RankCommand : public TempDirTest {
 protected:
  RankCommand() : TempDirTest("synth_rank_test") {}

  std::string Read(const std::string& path) {
    const Expected<std::string> text = ReadTextFile(path);
    EXPECT_TRUE(text.has_value()) << path;
    return text ? *text : std::string();
  }
};

TEST_F(RankCommand, ReRankingAFinishedRunGivesTheRowsOfAFreshRunWithThatFilter) {
  const std::string task = TaskPath("fourbar-five-points.yaml");
  const std::string filter = "--filter 'longest_link<100' --sort -transmission_min_deg";
  ASSERT_EQ(RunSynth("fourbar " + task + " --no-certify --out " + Path("all")).exit_code, 0);
  const CommandResult fresh =
      RunSynth("fourbar " + task + " --no-certify --out " + Path("fresh") + " " + filter);
  ASSERT_EQ(fresh.exit_code, 0) << fresh.output;
  const CommandResult ranked = RunSynth("rank " + Path("all") + " " + filter);
  ASSERT_EQ(ranked.exit_code, 0) << ranked.output;
  const nlohmann::json summary = ReadSummary(dir_ / "fresh");
  const int kept = summary["linkages"].get<int>();
  const int removed = summary["selection"]["removed"].get<int>();
  EXPECT_GT(kept, 0);
  EXPECT_GT(removed, 0);
  EXPECT_NE(ranked.output.find(std::to_string(kept) + " of " + std::to_string(kept + removed) +
                               " candidates kept"),
            std::string::npos)
      << ranked.output;
  for (const char* table : {"linkages.csv", "configurations.csv"}) {
    const std::string fresh_rows = Read(Path("fresh/") + table);
    EXPECT_FALSE(fresh_rows.empty());
    EXPECT_EQ(Read(Path("all/ranked/") + table), fresh_rows) << table;
  }
}

TEST_F(RankCommand, AnUnknownColumnIsABadInputBeforeAnySolve) {
  const CommandResult run = RunSynth("fourbar " + TaskPath("fourbar-five-points.yaml") + " --out " +
                                     Path("x") + " --filter 'size<3'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("no column 'size' in linkages.csv"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x"));
  const CommandResult syntax = RunSynth("rank " + Path("") + " --filter 'longest_link'");
  EXPECT_EQ(syntax.exit_code, 2);
  EXPECT_NE(syntax.output.find("COLUMN OP VALUE"), std::string::npos) << syntax.output;
}

TEST_F(RankCommand, ABadCandidateIdIsRefusedByExportAndDrawNamingTheFlag) {
  for (const char* command : {"export", "draw"}) {
    for (const char* id : {"-3", "x"}) {
      const CommandResult run =
          RunSynth(std::string(command) + " " + Path("") + " --candidate " + id);
      EXPECT_EQ(run.exit_code, 2) << command << " " << id;
      EXPECT_NE(run.output.find(std::string("--candidate: '") + id + "' is not a candidate id"),
                std::string::npos)
          << run.output;
    }
  }
}

}  // namespace
}  // namespace synth::testing
