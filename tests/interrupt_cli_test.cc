// Ctrl-C (SIGINT) and SIGTERM sent to a real run: it exits 130 with its checkpoint and
// summary, and `synth resume` then ends with the set an uninterrupted run finds. Alt's
// nine-point problem runs long enough (tens of loops) for the signal to land mid-run, and its
// linkages.csv does not depend on the seed, so the resumed run can be compared with any
// complete run.
#include "src/io/file_util.h"
#include "tests/run_outputs.h"
#include "tests/run_synth.h"
#include "tests/temp_dir_fixture.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace synth::testing {
namespace {

namespace fs = std::filesystem;

class Interrupt : public TempDirTest {
 protected:
  Interrupt() : TempDirTest("synth_interrupt_test") {}

  std::string Read(const fs::path& path) {
    const Expected<std::string> text = ReadTextFile(path.string());
    EXPECT_TRUE(text.has_value()) << path;
    return text ? *text : std::string();
  }

  // Starts `synth fourbar` on Alt's task into `out`, sends `signal` once its first loop has
  // ended (its checkpoint exists), and returns the exit status; -1 when the run ended first.
  int RunAndSignal(const fs::path& out, int seed, int signal) {
    std::vector<std::string> args = {
        SYNTH_BINARY,         "fourbar",    TaskPath("alt-nine-points.yaml"),
        "--no-certify",       "--no-cache", "--quiet",
        "--threads",          "2",          "--seed",
        std::to_string(seed), "--out",      out.string()};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, SYNTH_BINARY, nullptr, nullptr, argv.data(), environ) != 0) return -2;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    int status = 0;
    while (!fs::exists(out / "checkpoint.txt") && std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) return -1;  // ended before its first loop
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid, signal);
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -3;
  }

  void ExpectInterruptedThenResumed(int seed, int signal) {
    const fs::path out = dir_ / "run";
    const int code = RunAndSignal(out, seed, signal);
    ASSERT_EQ(code, 130) << "signal " << signal;
    const nlohmann::json interrupted = ReadSummary(out);
    EXPECT_EQ(interrupted["termination"], "interrupted");
    const int found = interrupted["solutions"].get<int>();
    EXPECT_GT(found, 0);
    EXPECT_LT(found, 8652);  // stopped mid-run, not after it
    EXPECT_TRUE(fs::exists(out / "checkpoint.txt"));

    const CommandResult resumed = RunSynth("resume " + out.string() + " --quiet");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    const nlohmann::json done = ReadSummary(out);
    EXPECT_EQ(done["solutions"], 8652);
    EXPECT_GT(done["loops"].get<int>(), interrupted["loops"].get<int>());  // it did work

    const CommandResult reference =
        RunSynth("fourbar " + TaskPath("alt-nine-points.yaml") + " --no-certify --quiet --seed " +
                 std::to_string(seed + 10) + " --out " + (dir_ / "reference").string());
    ASSERT_EQ(reference.exit_code, 0) << reference.output;
    const std::string expected = Read(dir_ / "reference" / "linkages.csv");
    EXPECT_FALSE(expected.empty());
    EXPECT_EQ(Read(out / "linkages.csv"), expected);
  }
};

TEST_F(Interrupt, CtrlCExits130WithACheckpointAndResumeEndsWithTheCompleteSet) {
  ExpectInterruptedThenResumed(1, SIGINT);
}

TEST_F(Interrupt, SigtermExits130WithACheckpointAndResumeEndsWithTheCompleteSet) {
  ExpectInterruptedThenResumed(2, SIGTERM);
}

}  // namespace
}  // namespace synth::testing
