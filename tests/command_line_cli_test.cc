// The command line as a user meets it: a run and `synth certify` agree on the exit code of
// one set (docs/certificates.md, "Exit codes"), `synth export` reads a run directory, and
// every command's --help shows defaults and an example.
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/io/linkage_export.h"
#include "src/io/task_file.h"
#include "tests/temp_dir_fixture.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace synth {
namespace {

using testing::CommandResult;
using testing::RunSynth;

class CommandLineTest : public testing::TempDirTest {
 protected:
  CommandLineTest() : TempDirTest("synth_command_line_test") {}
};

TEST_F(CommandLineTest, ARunAndCertifyAgreeAndAnUncertifiedPointIsFlaggedNotExit3) {
  const std::string task = std::string(SYNTH_SOURCE_DIR) + "/tasks/quadratic.yaml";
  const std::string run = Path("run");
  const CommandResult solved = RunSynth("solve " + task + " --quiet --certify --out " + run);
  ASSERT_EQ(solved.exit_code, 0) << solved.output;
  const Expected<std::string> run_log = ReadTextFile(run + "/trace_search.csv");
  ASSERT_TRUE(run_log.has_value());
  const CommandResult certified = RunSynth("certify " + run + " --quiet");
  EXPECT_EQ(certified.exit_code, solved.exit_code) << certified.output;
  // synth certify logs its own W' search beside the run's, which it leaves as it was.
  EXPECT_EQ(ReadTextFile(run + "/trace_search.csv").value_or(""), *run_log);
  EXPECT_TRUE(std::filesystem::exists(run + "/certificate_search.csv"));

  // The same set with its first point moved by 1e-5: still an approximation of that solution
  // (the trace test passes), but no longer one Krawczyk's method certifies.
  Expected<CsvTable> table = ReadCsvFile(run + "/solutions.csv");
  ASSERT_TRUE(table.has_value());
  std::string& x = table->rows[0][static_cast<std::size_t>(table->Column("x_re"))];
  x = FormatNumber(*ParseNumber(x) + 1e-5);
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(run + "/solutions.csv", FormatCsv(*table), &error)) << error;
  const CommandResult moved = RunSynth("certify " + run + " --quiet");
  ASSERT_NE(moved.output.find("trace test: passed"), std::string::npos) << moved.output;
  EXPECT_NE(moved.output.find("certify: 3/4 certified"), std::string::npos) << moved.output;
  EXPECT_EQ(moved.exit_code, 0) << moved.output;
  EXPECT_NE(moved.output.find("warning: 1 of 4 points not certified"), std::string::npos)
      << moved.output;
  EXPECT_NE(moved.output.find("data row 1 of"), std::string::npos) << moved.output;
  Expected<std::string> certificate = ReadTextFile(run + "/certificate.json");
  ASSERT_TRUE(certificate.has_value());
  EXPECT_EQ(nlohmann::json::parse(*certificate)["uncertified_points"], nlohmann::json::array({0}));
}

TEST_F(CommandLineTest, ExportWritesEachFormatAndRefusesWhatIsNotThere) {
  const std::string run = Path("five");
  const CommandResult solved = RunSynth("fourbar " + std::string(SYNTH_SOURCE_DIR) +
                                        "/tasks/fourbar-five-points.yaml --quiet --no-certify "
                                        "--out " +
                                        run);
  ASSERT_EQ(solved.exit_code, 0) << solved.output;
  Expected<CsvTable> linkages = ReadCsvFile(run + "/linkages.csv");
  ASSERT_TRUE(linkages.has_value());
  const double c_x = *ParseNumber(linkages->rows[0][linkages->Column("C_x")]);
  for (const char* format : {"json", "csv", "dxf"}) {
    const CommandResult exported = RunSynth("export " + run + " --candidate 0 --format " + format);
    ASSERT_EQ(exported.exit_code, 0) << exported.output;
    EXPECT_TRUE(std::filesystem::exists(run + "/export/candidate-0." + format));
  }
  Expected<std::string> json = ReadTextFile(run + "/export/candidate-0.json");
  ASSERT_TRUE(json.has_value());
  Expected<LinkageExport> back = ParseExportJson(*json, "candidate-0.json");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->joints[2].name, "C");
  EXPECT_EQ(back->joints[2].at.x(), c_x);
  EXPECT_EQ(back->tasks.size(), 5u);
  const CommandResult to_stdout = RunSynth("export " + run + " --format csv --out -");
  EXPECT_EQ(to_stdout.output.rfind("record,name,index,x,y,value\n", 0), 0u) << to_stdout.output;

  const CommandResult missing = RunSynth("export " + run + " --candidate 999");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("no candidate 999"), std::string::npos) << missing.output;
  const CommandResult bad_format = RunSynth("export " + run + " --format step");
  EXPECT_EQ(bad_format.exit_code, 2) << bad_format.output;
  const CommandResult not_a_run = RunSynth("export " + Path("nothing"));
  EXPECT_EQ(not_a_run.exit_code, 2) << not_a_run.output;
}

TEST_F(CommandLineTest, AWatt1ExportCarriesItsTaskFrameOnLink5) {
  const std::string run = Path("watt1");
  const std::string task = std::string(SYNTH_SOURCE_DIR) + "/tasks/watt1-six-poses.yaml";
  const CommandResult solved =
      RunSynth("watt1 " + task + " --quiet --seed 3 --target-count 200 --no-certify --out " + run);
  ASSERT_EQ(solved.exit_code, 0) << solved.output;
  const CommandResult exported = RunSynth("export " + run + " --format json --out -");
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  Expected<LinkageExport> linkage = ParseExportJson(exported.output, "stdout");
  ASSERT_TRUE(linkage.has_value()) << exported.output;
  ASSERT_TRUE(linkage->frame_on_link5.has_value());
  Expected<Watt1Task> poses = ReadWatt1Task(task);
  ASSERT_TRUE(poses.has_value());
  ASSERT_EQ(linkage->tasks.size(), poses->poses.size());
  // At every pose, the offset carried by link 5 (F, and the direction F→G) lands on the task
  // frame: the same offset for all poses, since link 5 is rigid.
  const FrameOffset& offset = *linkage->frame_on_link5;
  for (std::size_t k = 0; k < poses->poses.size(); ++k) {
    Eigen::Vector2d f, g;
    for (const NamedPoint& joint : linkage->tasks[k].joints) {
      if (joint.name == "F") f = joint.at;
      if (joint.name == "G") g = joint.at;
    }
    const double axis = std::atan2((g - f).y(), (g - f).x());
    const Eigen::Vector2d origin =
        f +
        Eigen::Vector2d(std::cos(axis) * offset.origin.x() - std::sin(axis) * offset.origin.y(),
                        std::sin(axis) * offset.origin.x() + std::cos(axis) * offset.origin.y());
    EXPECT_NEAR((origin - poses->poses[k].position).norm(), 0, 1e-9) << "pose " << k;
    const double angle =
        std::remainder(axis + offset.angle_deg * M_PI / 180 - poses->poses[k].angle, 2 * M_PI);
    EXPECT_NEAR(angle, 0, 1e-9) << "pose " << k;
  }
  EXPECT_EQ(linkage->curve_point, "end_effector");
  ASSERT_FALSE(linkage->curve.empty());
  // The end-effector curve is sampled on the assembly of pose 1, through pose 1: a sample lies
  // within one sample spacing of it.
  const std::vector<Eigen::Vector2d>& curve = linkage->curve.front().points;
  double nearest = INFINITY;
  double spacing = 0;
  for (std::size_t k = 0; k < curve.size(); ++k) {
    nearest = std::min(nearest, (curve[k] - poses->poses[0].position).norm());
    if (k > 0) spacing = std::max(spacing, (curve[k] - curve[k - 1]).norm());
  }
  EXPECT_GE(curve.size(), 60u);
  EXPECT_LE(nearest, spacing);
}

TEST_F(CommandLineTest, HelpShowsDefaultsAndAnExample) {
  for (const char* command : {"solve", "fourbar", "watt1", "certify", "export", "draw"}) {
    const CommandResult help = RunSynth(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0) << help.output;
    EXPECT_NE(help.output.find("Example:\n  synth " + std::string(command)), std::string::npos)
        << help.output;
    EXPECT_EQ(help.output.find("{false}"), std::string::npos) << help.output;
  }
  const CommandResult fourbar = RunSynth("fourbar --help");
  EXPECT_NE(fourbar.output.find("(same seed, same result) [default: 1]"), std::string::npos)
      << fourbar.output;
  EXPECT_NE(fourbar.output.find("Schnabel rolling window (loops) [default: 3]"), std::string::npos)
      << fourbar.output;
}

}  // namespace
}  // namespace synth
