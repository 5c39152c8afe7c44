// End-to-end test of `synth report`: report.html of a real `synth fourbar` run, opened in
// headless Chromium. The page's script marks <body data-report-ready="yes"> when it has run
// without an exception; Chromium's console log (--enable-logging=stderr) must stay empty.
#include "tests/run_synth.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace synth {
namespace {

namespace fs = std::filesystem;

using synth::testing::CommandResult;
using synth::testing::MakeTempDir;
using synth::testing::RunSynth;

constexpr const char* kChromium = "/usr/bin/chromium";

// Runs a shell command; its stdout into *out, its stderr into the file `log`.
int Shell(const std::string& command, const fs::path& log, std::string* out) {
  FILE* pipe = popen((command + " 2>'" + log.string() + "'").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out->append(buffer, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The lines of Chromium's log that carry a message of the page's console (errors and
// uncaught exceptions among them).
std::string ConsoleLines(const std::string& log) {
  std::string lines;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find(":CONSOLE") != std::string::npos) lines += line + "\n";
  }
  return lines;
}

// Headless Chromium on a local file: no network, nothing listening, a profile of its own.
std::string Chromium(const fs::path& profile, const std::string& flags, const fs::path& page) {
  return std::string("timeout 120 ") + kChromium +
         " --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions "
         "--user-data-dir='" +
         profile.string() + "' --enable-logging=stderr --v=0 --virtual-time-budget=4000 " + flags +
         " 'file://" + page.string() + "'";
}

TEST(ReportCommand, FourBarReportLoadsInChromiumWithoutConsoleErrors) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is not installed (Debian: chromium)";
  const fs::path dir = MakeTempDir("synth_report_cli_test", "five_points");
  const fs::path run = dir / "fourbar-five-points";
  const CommandResult solve =
      RunSynth("fourbar " + std::string(SYNTH_SOURCE_DIR) +
               "/tasks/fourbar-five-points.yaml --quiet --seed 1 --out " + run.string());
  ASSERT_EQ(solve.exit_code, 0) << solve.output;
  const CommandResult report = RunSynth("report " + run.string());
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const fs::path page = run / "report.html";
  ASSERT_TRUE(fs::exists(page)) << report.output;
  const std::string html = ReadFile(page);
  // Self-contained: nothing is fetched from anywhere.
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);

  std::string dom;
  const int code = Shell(Chromium(dir / "profile", "--dump-dom", page), dir / "dom.log", &dom);
  ASSERT_EQ(code, 0) << ReadFile(dir / "dom.log");
  EXPECT_EQ(ConsoleLines(ReadFile(dir / "dom.log")), "");
  EXPECT_NE(dom.find("data-report-ready=\"yes\""), std::string::npos)
      << "the page's script did not finish";
  // One table row per candidate of linkages.csv (20 four-bars), and the player drawn.
  const std::regex row("<tr data-candidate=\"[0-9]+\"");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(dom.begin(), dom.end(), row), std::sregex_iterator()), 20);
  EXPECT_NE(dom.find("class=\"selected\""), std::string::npos);

  const fs::path screenshot = fs::path(SYNTH_BINARY).parent_path() / "report-screenshot.png";
  fs::remove(screenshot);
  std::string ignored;
  ASSERT_EQ(
      Shell(Chromium(dir / "profile",
                     "--window-size=1400,1400 --screenshot='" + screenshot.string() + "'", page),
            dir / "shot.log", &ignored),
      0)
      << ReadFile(dir / "shot.log");
  EXPECT_EQ(ConsoleLines(ReadFile(dir / "shot.log")), "");
  const std::string png = ReadFile(screenshot);
  ASSERT_GT(png.size(), 10000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  fs::remove_all(dir);
}

TEST(ReportCommand, ADirectoryThatIsNotARunIsBadInputNamingWhatIsMissing) {
  const fs::path dir = MakeTempDir("synth_report_cli_test", "not_a_run");
  const CommandResult missing = RunSynth("report " + (dir / "nowhere").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("no such run directory"), std::string::npos) << missing.output;
  const CommandResult empty = RunSynth("report " + dir.string());
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.output.find("summary.json"), std::string::npos) << empty.output;
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace synth
