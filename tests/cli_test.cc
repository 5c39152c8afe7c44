// End-to-end tests of the synth command line: exit codes, error messages, determinism across
// thread counts, synth estimate against loops.csv, and resume after SIGKILL.
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/io/system_file.h"
#include "src/solver/test_systems.h"

#include "tests/run_synth.h"
#include "tests/temp_dir_fixture.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::RunSynth;

class CliTest : public synth::testing::TempDirTest {
 protected:
  CliTest() : TempDirTest("synth_cli_test") {}
  // A system file for the dense quadratic family in n unknowns (automatic start pair).
  std::string DenseQuadraticFile(int n) {
    SystemFile file;
    file.system = DenseQuadraticFamily(n);
    return Write("dense" + std::to_string(n) + ".yaml", FormatSystemFile(file));
  }
};

std::vector<std::string> SortedRows(const std::string& csv_path) {
  Expected<CsvTable> table = ReadCsvFile(csv_path);
  EXPECT_TRUE(table.has_value());
  std::vector<std::string> rows;
  if (!table) return rows;
  for (const auto& row : table->rows) {
    std::string joined;
    for (std::size_t k = 1; k < row.size(); ++k) joined += row[k] + ",";  // drop the class id
    rows.push_back(joined);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

std::vector<std::string> Column(const std::string& csv_path, const std::string& name) {
  Expected<CsvTable> table = ReadCsvFile(csv_path);
  std::vector<std::string> values;
  if (!table) return values;
  const int c = table->Column(name);
  for (const auto& row : table->rows) values.push_back(row[static_cast<std::size_t>(c)]);
  return values;
}

TEST_F(CliTest, HelpAndVersionWork) {
  EXPECT_EQ(RunSynth("--help").exit_code, 0);
  const CommandResult version = RunSynth("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.output.find("synth "), std::string::npos);
  EXPECT_EQ(RunSynth("no-such-command").exit_code, 2);
}

TEST_F(CliTest, BadEquationsExitWithFileLineAndColumn) {
  const std::string path = Write("bad.yaml",
                                 "variables: [x, y]\n"
                                 "parameters: [a]\n"
                                 "equations:\n"
                                 "  - x^2 + a*y - 1\n"
                                 "  - y^2 - q*x\n");
  const CommandResult result = RunSynth("solve " + path + " --out " + (dir_ / "out").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find(path + ":5:"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("equations[1]"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("'q'"), std::string::npos) << result.output;
}

TEST_F(CliTest, RefusesAnExistingOutputDirectoryWithoutForce) {
  const std::string path = DenseQuadraticFile(2);
  fs::create_directories(dir_ / "exists");
  EXPECT_EQ(RunSynth("solve " + path + " --quiet --out " + (dir_ / "exists").string()).exit_code,
            2);
  EXPECT_EQ(
      RunSynth("solve " + path + " --quiet --force --out " + (dir_ / "exists").string()).exit_code,
      0);
}

TEST_F(CliTest, TheBlockSolverIsRefusedForASystemWithoutBlockStructure) {
  const std::string path = DenseQuadraticFile(2);
  const CommandResult result = RunSynth("solve " + path + " --quiet --linear-solver block --out " +
                                        (dir_ / "block").string());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("declares no block-arrow Jacobian"), std::string::npos)
      << result.output;
  EXPECT_EQ(RunSynth("solve " + path + " --quiet --linear-solver dense --out " +
                     (dir_ / "dense").string())
                .exit_code,
            0);
  EXPECT_EQ(
      RunSynth("solve " + path + " --quiet --linear-solver lu --out " + (dir_ / "lu").string())
          .exit_code,
      2);
}

TEST_F(CliTest, SameSeedGivesTheSameSolutionsOnOneAndTwoThreads) {
  const std::string path = DenseQuadraticFile(6);
  const std::string one = (dir_ / "one").string();
  const std::string two = (dir_ / "two").string();
  ASSERT_EQ(RunSynth("solve " + path + " --quiet --seed 3 --threads 1 --out " + one).exit_code, 0);
  ASSERT_EQ(RunSynth("solve " + path + " --quiet --seed 3 --threads 2 --out " + two).exit_code, 0);
  const auto rows_one = SortedRows(one + "/solutions.csv");
  EXPECT_EQ(rows_one.size(), 64u);
  EXPECT_EQ(rows_one, SortedRows(two + "/solutions.csv"));
  for (const char* column : {"started", "ended", "recaptured", "new", "failed"}) {
    EXPECT_EQ(Column(one + "/loops.csv", column), Column(two + "/loops.csv", column)) << column;
  }
}

TEST_F(CliTest, EstimateReproducesTheLoopLogOfARun) {
  const std::string path = DenseQuadraticFile(6);
  const std::string out = (dir_ / "run").string();
  ASSERT_EQ(RunSynth("solve " + path + " --quiet --seed 2 --out " + out).exit_code, 0);
  const CommandResult estimate = RunSynth("estimate " + out + "/loops.csv");
  ASSERT_EQ(estimate.exit_code, 0) << estimate.output;
  Expected<CsvTable> recomputed = ParseCsv(estimate.output, "stdout");
  ASSERT_TRUE(recomputed.has_value());
  Expected<CsvTable> logged = ReadCsvFile(out + "/loops.csv");
  ASSERT_TRUE(logged.has_value());
  ASSERT_EQ(recomputed->rows.size(), logged->rows.size());
  int compared = 0;
  for (const char* column : {"lp", "lp_low", "lp_high", "chapman", "chapman_low", "chapman_high",
                             "schnabel", "schnabel_low", "schnabel_high", "likelihood",
                             "likelihood_low", "likelihood_high", "likelihood_dispersion"}) {
    const int a = recomputed->Column(column);
    const int b = logged->Column(column);
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    for (std::size_t r = 0; r < logged->rows.size(); ++r) {
      const std::string& x = recomputed->rows[r][static_cast<std::size_t>(a)];
      const std::string& y = logged->rows[r][static_cast<std::size_t>(b)];
      if (x.empty() || y.empty()) {
        EXPECT_EQ(x, y);
        continue;
      }
      const double u = *ParseNumber(x), v = *ParseNumber(y);
      if (std::isinf(u) || std::isinf(v)) {
        EXPECT_EQ(u, v);
      } else {
        EXPECT_NEAR(u, v, 1e-9 * std::max(1.0, std::abs(v)));
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 20);

  // A loop with fewer than 5 recaptures shows no likelihood interval, and says why.
  const int recaptured = logged->Column("recaptured");
  const int note = logged->Column("interval_note");
  const int likelihood_low = logged->Column("likelihood_low");
  ASSERT_GE(note, 0);
  int without_interval = 0;
  for (const auto& row : logged->rows) {
    const bool thin = *ParseNumber(row[static_cast<std::size_t>(recaptured)]) < 5;
    EXPECT_EQ(row[static_cast<std::size_t>(note)], thin ? "R < 5" : "");
    if (thin) {
      EXPECT_EQ(row[static_cast<std::size_t>(likelihood_low)], "");
    }
    without_interval += thin;
  }
  EXPECT_GT(without_interval, 0);

  // --population adds the Cramér–Rao bound of loops 1..k, falling from loop to loop, and
  // refuses a count smaller than a loop of the log.
  const CommandResult bounded = RunSynth("estimate " + out + "/loops.csv --population 64");
  ASSERT_EQ(bounded.exit_code, 0) << bounded.output;
  Expected<CsvTable> with_bound = ParseCsv(bounded.output, "stdout");
  ASSERT_TRUE(with_bound.has_value());
  const int sd = with_bound->Column("cramer_rao_sd");
  ASSERT_GE(sd, 0);
  ASSERT_EQ(with_bound->rows.size(), logged->rows.size());
  double previous = std::numeric_limits<double>::infinity();
  for (const auto& row : with_bound->rows) {
    const double value = *ParseNumber(row[static_cast<std::size_t>(sd)]);
    EXPECT_LE(value, previous);
    previous = value;
  }
  EXPECT_LT(previous, 64);
  const CommandResult too_small = RunSynth("estimate " + out + "/loops.csv --population 3");
  EXPECT_EQ(too_small.exit_code, 2) << too_small.output;
  EXPECT_NE(too_small.output.find("--population 3"), std::string::npos) << too_small.output;
  // A negative known_after is refused with its line and column, not read as "not recorded".
  const std::string bad = Write("bad_loops.csv",
                                "loop,started,ended,recaptured,new,failed,known_after\n"
                                "1,1,1,0,1,0,-5\n");
  const CommandResult negative = RunSynth("estimate " + bad);
  EXPECT_EQ(negative.exit_code, 2) << negative.output;
  EXPECT_NE(negative.output.find("known_after"), std::string::npos) << negative.output;
}

TEST_F(CliTest, ARunKilledMidwayAndResumedFindsTheSameSolutions) {
  const std::string path = DenseQuadraticFile(8);
  const std::string reference = (dir_ / "reference").string();
  ASSERT_EQ(
      RunSynth("solve " + path + " --quiet --seed 5 --threads 2 --out " + reference).exit_code, 0);
  const std::string killed = (dir_ / "killed").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(SYNTH_BINARY, SYNTH_BINARY, "solve", path.c_str(), "--quiet", "--seed", "5", "--threads",
          "2", "--out", killed.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for a checkpoint with a few loops in it, then kill without warning.
  const fs::path checkpoint = fs::path(killed) / "checkpoint.txt";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool ready = false;
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (fs::exists(checkpoint, ec) && fs::file_size(checkpoint, ec) > 20000) {
      ready = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(ready);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  EXPECT_FALSE(fs::exists(fs::path(killed) / "summary.json"));
  const CommandResult resumed = RunSynth("resume " + killed + " --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const auto rows = SortedRows(killed + "/solutions.csv");
  EXPECT_EQ(rows.size(), 256u);
  EXPECT_EQ(rows, SortedRows(reference + "/solutions.csv"));
  EXPECT_EQ(Column(killed + "/loops.csv", "recaptured"),
            Column(reference + "/loops.csv", "recaptured"));
}

TEST_F(CliTest, CertifyAcceptsACompleteSetAndRejectsIncompleteOrDuplicatedOnes) {
  const std::string path = DenseQuadraticFile(4);
  const std::string out = (dir_ / "run").string();
  const CommandResult solved =
      RunSynth("solve " + path + " --quiet --seed 1 --certify --out " + out);
  ASSERT_EQ(solved.exit_code, 0) << solved.output;
  Expected<std::string> summary = ReadTextFile(out + "/summary.json");
  ASSERT_TRUE(summary.has_value());
  EXPECT_NE(summary->find("\"passed\": true"), std::string::npos) << *summary;
  EXPECT_NE(summary->find("\"certified_solutions\": 16"), std::string::npos) << *summary;

  // By default the set is moved to a random complex point and tested there; --trace-at task
  // tests it where it was solved. Both certify the complete set.
  const CommandResult complete = RunSynth("certify " + out);
  EXPECT_EQ(complete.exit_code, 0) << complete.output;
  EXPECT_NE(complete.output.find("trace test: passed"), std::string::npos) << complete.output;
  EXPECT_NE(complete.output.find("at the random point"), std::string::npos) << complete.output;
  EXPECT_NE(summary->find("\"point\": \"random\""), std::string::npos) << *summary;
  const CommandResult at_task = RunSynth("certify " + out + " --trace-at task");
  EXPECT_EQ(at_task.exit_code, 0) << at_task.output;
  EXPECT_NE(at_task.output.find("trace test: passed"), std::string::npos) << at_task.output;
  EXPECT_NE(at_task.output.find("at the task"), std::string::npos) << at_task.output;

  // The same set with its last solution removed, and with its first solution twice.
  Expected<std::string> solutions = ReadTextFile(out + "/solutions.csv");
  ASSERT_TRUE(solutions.has_value());
  std::string text = *solutions;
  text.pop_back();  // final newline
  const std::string without_last = text.substr(0, text.rfind('\n') + 1);
  const std::size_t first_row_end = solutions->find('\n', solutions->find('\n') + 1);
  const std::string first_row =
      solutions->substr(solutions->find('\n') + 1, first_row_end - solutions->find('\n'));
  const std::string missing = Write("missing.csv", without_last);
  const std::string twice = Write("twice.csv", *solutions + first_row);
  const std::string common =
      " --system " + out + "/system.yaml --parameters " + out + "/parameters.csv";
  // A set one short fails wherever it is tested: moving it keeps it one short.
  for (const char* where : {"random", "task"}) {
    const CommandResult incomplete =
        RunSynth("certify" + common + " --solutions " + missing + " --trace-at " + where);
    EXPECT_EQ(incomplete.exit_code, 3) << incomplete.output;
    EXPECT_NE(incomplete.output.find("trace test: FAILED"), std::string::npos) << incomplete.output;
  }
  // A set with a point that is no solution cannot be moved to the random point: the test says
  // why, runs at the task instead, and fails there.
  Expected<CsvTable> table = ReadCsvFile(out + "/solutions.csv");
  ASSERT_TRUE(table.has_value());
  table->rows.back()[static_cast<std::size_t>(table->Column("x0_re"))] = "0.5";
  const std::string wrong = Write("wrong.csv", FormatCsv(*table));
  const CommandResult not_moved = RunSynth("certify" + common + " --solutions " + wrong);
  EXPECT_EQ(not_moved.exit_code, 3) << not_moved.output;
  EXPECT_NE(not_moved.output.find("moving the set to a random complex point failed"),
            std::string::npos)
      << not_moved.output;
  EXPECT_NE(not_moved.output.find("trace test: FAILED"), std::string::npos) << not_moved.output;
  EXPECT_NE(not_moved.output.find("at the task"), std::string::npos) << not_moved.output;
  const CommandResult duplicated = RunSynth("certify" + common + " --solutions " + twice);
  EXPECT_EQ(duplicated.exit_code, 2) << duplicated.output;
  EXPECT_NE(duplicated.output.find("duplicates row 1"), std::string::npos) << duplicated.output;
}

}  // namespace
}  // namespace synth
