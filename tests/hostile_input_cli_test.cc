// Bad input, faults and hostile files, run through the synth executable as a careless user or
// script would. Each test covers one kind of failure with several cases of its own: the command
// must end (under a 30 s timeout) with the documented exit code and a message naming the cause,
// never with a crash (134, 139), a kill (137), a hang or exit 0 on a wrong or lost result.
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/io/system_file.h"
#include "src/solver/test_systems.h"

#include "tests/run_synth.h"
#include "tests/temp_dir_fixture.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::RunSynthWith;

// x^2 + y^2 = a, x*y = b: four solutions, mapped to solutions by (x, y) -> (y, x).
const char* kCircleSystem =
    "variables: [x, y]\n"
    "parameters: [a, b]\n"
    "equations:\n"
    "  - x^2 + y^2 - a\n"
    "  - x*y - b\n";

class HostileInputTest : public synth::testing::TempDirTest {
 protected:
  HostileInputTest() : TempDirTest("synth_hostile_test") {}
  // Runs synth under a 30 s timeout; a run still going then is a hang (exit 124).
  static CommandResult Run(const std::string& arguments) {
    return RunSynthWith("timeout -s KILL 30", arguments);
  }
};

// The exit code and the text a refused or failed command must print.
void ExpectExit(const CommandResult& result, int code, const std::string& text) {
  EXPECT_EQ(result.exit_code, code) << result.output;
  EXPECT_NE(result.output.find(text), std::string::npos) << "expected '" << text << "' in:\n"
                                                         << result.output;
}

// ---- 1. what used to crash: deep nesting, unbounded allocations, absurd flags ------------

TEST_F(HostileInputTest, DeeplyNestedEquationsAreRefusedOrSolvedWithoutCrashing) {
  // 20,000 nested parentheses: refused at the column where the limit is passed, no directory.
  const std::string nested = Write(
      "nested.yaml", "variables: [x]\nparameters: [a]\nequations:\n  - \"" +
                         std::string(20000, '(') + "x^2 - a" + std::string(20000, ')') + "\"\n");
  ExpectExit(Run("solve " + nested + " --quiet --out " + Path("nested")), 2,
             "nested deeper than 1000");
  EXPECT_FALSE(fs::exists(Path("nested")));

  // 50,000 unary minus signs: x^2 - a after all.
  const std::string minus =
      Write("minus.yaml", "variables: [x]\nparameters: [a]\nequations:\n  - \"" +
                              std::string(50000, '-') + "x^2 + a\"\n");
  const CommandResult negated = Run("solve " + minus + " --quiet --out " + Path("minus"));
  EXPECT_EQ(negated.exit_code, 0) << negated.output;

  // A 25,000-term sum: solved, and system.yaml is written and reads back.
  std::string sum;
  for (int k = 1; k <= 25000; ++k) sum += (k > 1 ? " + " : "") + std::to_string(k) + "*x^2";
  const std::string big =
      Write("sum.yaml", "variables: [x]\nparameters: [a]\nequations:\n  - \"" + sum + " - a\"\n");
  const CommandResult summed = Run("solve " + big + " --quiet --out " + Path("sum"));
  EXPECT_EQ(summed.exit_code, 0) << summed.output;
  Expected<SystemFile> written = ReadSystemFile(Path("sum") + "/system.yaml");
  EXPECT_TRUE(written.has_value()) << (written ? "" : ToString(written.error()));
}

TEST_F(HostileInputTest, UnboundedInputsAndFlagsAreRefusedBeforeAnyAllocation) {
  ExpectExit(Run("fourbar /dev/zero --quiet --out " + Path("zero")), 2, "not a regular file");
  const std::string zero_starts =
      Write("starts.yaml", std::string(kCircleSystem) +
                               "start_parameters: {a: 5, b: 2}\nstart_solutions: /dev/zero\n");
  ExpectExit(Run("solve " + zero_starts + " --quiet --out " + Path("starts")), 2,
             "not a regular file");

  const std::string loops = Write("loops.csv", "loop,started,ended,recaptured\n1,2,2,0\n");
  ExpectExit(Run("estimate " + loops + " --population 1e18"), 2, "--population");
  const CommandResult zero = Run("estimate " + loops + " --population 0");
  ExpectExit(zero, 2, "expected an integer from 1 to 10000000");
  EXPECT_LT(zero.output.size(), 400u) << zero.output;  // no 300-digit bound

  const std::string system = Write("circle.yaml", kCircleSystem);
  ExpectExit(Run("solve " + system + " --quiet --threads 100000 --out " + Path("threads")), 2,
             "thread count");

  std::string many = "mechanism: fourbar\nfit: least_squares\npoints:\n";
  for (int i = 0; i < 10000; ++i)
    many += "  - [" + std::to_string(i) + ", " + std::to_string(i % 7) + "]\n";
  ExpectExit(Run("fourbar " + Write("many.yaml", many) + " --quiet --out " + Path("many")), 2,
             "the limit is 1000");
}

TEST_F(HostileInputTest, TheBlockSolverOnASystemWithoutBlocksIsRefusedCleanly) {
  const std::string system = Write("circle.yaml", kCircleSystem);
  for (const char* command : {"solve", "solve --certify"}) {
    const CommandResult result = Run(std::string(command) + " " + system +
                                     " --quiet --linear-solver block --out " + Path("block"));
    ExpectExit(result, 2, "declares no block-arrow Jacobian");
    EXPECT_FALSE(fs::exists(Path("block")));
  }
}

// ---- 2. what used to hang: pipes as input files ------------------------------------------

TEST_F(HostileInputTest, APipeGivenAsAnInputFileIsRefusedAtOnce) {
  const std::string fifo = Path("fifo.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectExit(Run("solve " + fifo + " --quiet --out " + Path("a")), 2, "not a regular file");
  ExpectExit(Run("fourbar " + fifo + " --quiet --out " + Path("b")), 2, "not a regular file");
  ExpectExit(Run("estimate " + fifo), 2, "not a regular file");
  const std::string starts =
      Write("starts.yaml", std::string(kCircleSystem) +
                               "start_parameters: {a: 5, b: 2}\nstart_solutions: " + fifo + "\n");
  ExpectExit(Run("solve " + starts + " --quiet --out " + Path("c")), 2, "not a regular file");
}

// ---- 3. what used to exit 0 on a wrong or lost result ------------------------------------

TEST_F(HostileInputTest, ResumeRefusesACheckpointWithAChangedSolution) {
  SystemFile file;
  file.system = DenseQuadraticFamily(3);
  const std::string system = Write("dense3.yaml", FormatSystemFile(file));
  const std::string run = Path("run");
  ASSERT_EQ(Run("solve " + system + " --quiet --seed 3 --out " + run).exit_code, 0);
  Expected<std::string> text = ReadTextFile(run + "/checkpoint.txt");
  ASSERT_TRUE(text.has_value());
  ASSERT_EQ(Run("resume " + run + " --quiet").exit_code, 0);  // the intact checkpoint resumes

  // Scale the largest number of one stored solution by 1.01 (a changed leading digit).
  for (int which : {0, 5}) {
    std::istringstream in(*text);
    std::string line;
    std::string changed;
    int after_header = -1;
    while (std::getline(in, line)) {
      if (line.rfind("representatives ", 0) == 0) {
        after_header = 0;
      } else if (after_header >= 0 && after_header++ == which) {
        std::istringstream numbers(line);
        std::vector<double> values;
        for (double v; numbers >> v;) values.push_back(v);
        std::size_t largest = 0;
        for (std::size_t k = 1; k < values.size(); ++k) {
          if (std::abs(values[k]) > std::abs(values[largest])) largest = k;
        }
        values[largest] *= 1.01;
        line.clear();
        for (std::size_t k = 0; k < values.size(); ++k) {
          char number[40];
          std::snprintf(number, sizeof number, "%s%.17g", k ? " " : "", values[k]);
          line += number;
        }
      }
      changed += line + "\n";
    }
    ASSERT_NE(changed, *text);
    std::ofstream(run + "/checkpoint.txt") << changed;
    const CommandResult resumed = Run("resume " + run + " --quiet");
    ExpectExit(resumed, 2, "stored solution " + std::to_string(which + 1) + " is not a regular");
  }
}

TEST_F(HostileInputTest, ASymmetryThatDoesNotMapSolutionsToSolutionsIsRefused) {
  const std::string good =
      Write("good.yaml", std::string(kCircleSystem) + "symmetries:\n  - {x: y, y: x}\n");
  EXPECT_EQ(Run("solve " + good + " --quiet --out " + Path("good")).exit_code, 0);
  // (x, y) -> (y, -x) keeps x^2 + y^2 but turns x*y into -x*y.
  const std::string bad = Write("bad.yaml", std::string(kCircleSystem) +
                                                "symmetries:\n  - {x: y, y: x}\n"
                                                "  - {x: y, y: -x}\n");
  ExpectExit(Run("solve " + bad + " --quiet --out " + Path("bad")), 2,
             bad + ":8: symmetries[1]: maps start solution 1 to a point that is not a solution");
  EXPECT_FALSE(fs::exists(Path("bad")));
  const std::string scaled =
      Write("scaled.yaml", std::string(kCircleSystem) + "symmetries:\n  - {x: 2*x, y: y/2}\n");
  ExpectExit(Run("solve " + scaled + " --quiet --out " + Path("scaled")), 2, "symmetries[0]");
}

TEST_F(HostileInputTest, TrackRefusesNonFiniteValuesAndStartsThatAreNoSolutions) {
  const std::string header = std::string(kCircleSystem) + "start_parameters: {a: 5, b: 2}\n";
  const std::string target = "target_parameters: {a: [5, 0.1], b: 2.5}\n";
  const std::string good =
      Write("good.yaml", header + target + "start_solutions:\n  - {x: 1, y: 2}\n");
  const CommandResult tracked = Run("track " + good + " --out " + Path("good"));
  ExpectExit(tracked, 0, "target: 1 paths: 1 regular");

  ExpectExit(Run("track " +
                 Write("nan.yaml", header + target + "start_solutions:\n  - {x: .nan, y: 2}\n") +
                 " --out " + Path("nan")),
             2, "start_solutions[0]: expected finite coordinates");
  ExpectExit(
      Run("track " + Write("off.yaml", header + target + "start_solutions:\n  - {x: 1.1, y: 2}\n") +
          " --out " + Path("off")),
      2, "start_solutions[0]: not a regular solution");
  ExpectExit(Run("track " +
                 Write("target.yaml", header + "target_parameters: {a: .nan, b: 2.5}\n" +
                                          "start_solutions:\n  - {x: 1, y: 2}\n") +
                 " --out " + Path("target")),
             2, "target_parameters.a: expected a finite number");
  EXPECT_FALSE(fs::exists(Path("nan")));
}

TEST_F(HostileInputTest, RepeatedKeysAndOutOfRangeNumbersInTasksAreRefused) {
  const std::string points =
      "points:\n  - [0, 0]\n  - [1, 0.5]\n  - [2, 1.2]\n  - [3, 1.1]\n  - [4, 0.4]\n";
  ExpectExit(Run("fourbar " +
                 Write("b.yaml",
                       "mechanism: fourbar\nfixed_pivots:\n  A: [-1, 0]\n  B: [5, 0]\n"
                       "  B: [6, 0]\n" +
                           points) +
                 " --quiet --out " + Path("b")),
             2, "duplicate key 'B'");
  ExpectExit(Run("fourbar " +
                 Write("m.yaml",
                       "mechanism: fourbar\nmechanism: watt1\n"
                       "fixed_pivots: {A: [-1, 0], B: [5, 0]}\n" +
                           points) +
                 " --quiet --out " + Path("m")),
             2, "duplicate key 'mechanism'");
  ExpectExit(Run("fourbar " +
                 Write("far.yaml",
                       "mechanism: fourbar\nfixed_pivots: {A: [-1, 0], B: [5, 0]}\n"
                       "points:\n  - [1e308, 1e308]\n  - [1, 0.5]\n  - [2, 1.2]\n"
                       "  - [3, 1.1]\n  - [4, 0.4]\n") +
                 " --quiet --out " + Path("far")),
             2, "magnitude above 1e+12");
  EXPECT_FALSE(fs::exists(Path("far")));
}

TEST_F(HostileInputTest, AnOutputFileThatCannotBeWrittenEndsTheRunWithExitOne) {
  // The file-size limit stands in for a full disk: a write past it fails with EFBIG (the
  // signal it would raise is ignored), as a write to a full disk fails with ENOSPC.
  SystemFile file;
  file.system = DenseQuadraticFamily(6);
  const std::string system = Write("dense6.yaml", FormatSystemFile(file));
  // 8 KiB (dash counts 512-byte blocks): system.yaml already does not fit, and the run ends
  // before any work. 32 KiB: the run starts, and its checkpoint does not fit.
  for (const char* blocks : {"16", "64"}) {
    const std::string limited =
        std::string("sh -c 'trap \"\" XFSZ; ulimit -f ") + blocks + "; exec \"$0\" \"$@\"'";
    const std::string out = Path(std::string("full") + blocks);
    const CommandResult solve =
        RunSynthWith(limited, "solve " + system + " --quiet --seed 1 --out " + out);
    ExpectExit(solve, 1, "cannot write");
    EXPECT_NE(solve.output.find(out + "/"), std::string::npos) << solve.output;
    EXPECT_NE(solve.output.find("File too large"), std::string::npos) << solve.output;
  }

  // The same limit on synth estimate's standard output (stderr stays on the pipe).
  const std::string loops = Write("loops.csv", [] {
    std::string csv = "loop,started,ended,recaptured\n";
    for (int k = 1; k <= 400; ++k) csv += std::to_string(k) + ",10,10,5\n";
    return csv;
  }());
  const std::string to_file = "sh -c 'trap \"\" XFSZ; ulimit -f 16; exec \"$0\" \"$@\" 2>&1 >" +
                              Path("estimates.csv") + "'";
  ExpectExit(RunSynthWith(to_file, "estimate " + loops), 1, "cannot write the table");
}

// ---- 4. exit codes and messages of refused flags and degenerate tasks --------------------

TEST_F(HostileInputTest, EveryCommandRefusesTheSameBadFlagsWithExitTwo) {
  const std::string system = Write("circle.yaml", kCircleSystem);
  const std::string run = Path("run");
  ASSERT_EQ(Run("solve " + system + " --quiet --out " + run).exit_code, 0);
  ExpectExit(Run("solve " + system + " --threads -1 --out " + Path("x")), 2, "thread count");
  ExpectExit(Run("resume " + run + " --threads -1"), 2, "thread count");
  ExpectExit(Run("certify " + run + " --threads -1"), 2, "thread count");
  ExpectExit(Run("track " + system + " --threads -1"), 2, "thread count");
  ExpectExit(Run("solve " + system + " --seed -5 --out " + Path("x")), 2, "is not a seed");
  ExpectExit(Run("solve " + system + " --time-limit nan --out " + Path("x")), 2,
             "is not a duration");
  ExpectExit(Run("resume " + run + " --time-limit inf"), 2, "is not a duration");
  ExpectExit(Run("solve " + system + " --out ''"), 2, "an empty path");
  EXPECT_FALSE(fs::exists(Path("x")));
}

TEST_F(HostileInputTest, ABadTraceDirectionIsRefusedBeforeAnyWork) {
  const std::string system = Write("circle.yaml", kCircleSystem);
  const CommandResult result =
      Run("solve " + system + " --quiet --certify --trace-direction zz --out " + Path("zz"));
  ExpectExit(result, 2, "--trace-direction: 'zz' is not a parameter of the system");
  EXPECT_FALSE(fs::exists(Path("zz")));
}

TEST_F(HostileInputTest, DegenerateTasksAndOddPathsGetExitTwoWithTheReason) {
  const std::string task =
      Write("same.yaml",
            "mechanism: fourbar\nfixed_pivots: {A: [1, 2], B: [1, 2]}\npoints:\n"
            "  - [0, 0]\n  - [1, 0.5]\n  - [2, 1.2]\n  - [3, 1.1]\n  - [4, 0.4]\n");
  ExpectExit(Run("fourbar " + task + " --quiet --out " + Path("same")), 2,
             "pivots A and B coincide");
  EXPECT_FALSE(fs::exists(Path("same")));

  const std::string deep =
      Write("deep.yaml", "variables: " + std::string(3000, '[') + std::string(3000, ']') + "\n");
  ExpectExit(Run("solve " + deep + " --quiet --out " + Path("deep")), 2, "YAML nested too deep");

  fs::create_directories(Path("pictures"));
  ExpectExit(Run("draw " + dir_.string() + " --out " + Path("pictures")), 2,
             "is a directory; --out names the picture's file");
}

// ---- 5. leftovers of earlier runs ----------------------------------------------------------

TEST_F(HostileInputTest, ForceReplacesTheEarlierRunsFilesAndResumeRemovesDeadTemporaries) {
  const std::string system = Write("circle.yaml", kCircleSystem);
  const std::string run = Path("run");
  ASSERT_EQ(Run("solve " + system + " --quiet --certify --out " + run).exit_code, 0);
  ASSERT_TRUE(fs::exists(run + "/trace_search.csv"));
  Write("run/notes.txt", "the user's own file\n");

  // The same directory for a run without --certify: no trace_search.csv of the old run stays.
  ASSERT_EQ(Run("solve " + system + " --quiet --force --out " + run).exit_code, 0);
  EXPECT_FALSE(fs::exists(run + "/trace_search.csv"));
  EXPECT_FALSE(fs::exists(run + "/certificate.json"));
  EXPECT_TRUE(fs::exists(run + "/solutions.csv"));
  EXPECT_TRUE(fs::exists(run + "/notes.txt"));

  // A temporary file of a writer that was killed (its process is gone) is removed on resume;
  // one that is no temporary file of synth's is kept.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  const std::string dead = run + "/.checkpoint.txt.tmp." + std::to_string(child) + ".0";
  Write("run/.checkpoint.txt.tmp." + std::to_string(child) + ".0", "partial");
  Write("run/.checkpoint.txt.tmp.notes", "kept");
  ASSERT_EQ(Run("resume " + run + " --quiet").exit_code, 0);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(run + "/.checkpoint.txt.tmp.notes"));

  // --force over a file of another kind where the run directory should be is refused.
  Write("plain", "not a directory");
  ExpectExit(Run("solve " + system + " --quiet --force --out " + Path("plain")), 2,
             "exists and is not a directory");
}

}  // namespace
}  // namespace synth
