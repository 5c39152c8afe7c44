#include "src/io/linkage_export.h"

#include "src/io/file_util.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <limits>

namespace synth {
namespace {

// The export parts of the mechanisms these tests write runs of (the command line takes them
// from the mechanism registry).
std::optional<ExportPart> TestParts(std::string_view name) {
  if (name == "fourbar") return FourBarExportPart;
  if (name == "watt1") return Watt1ExportPart;
  return std::nullopt;
}

namespace fs = std::filesystem;

// The crank-rocker of tasks/fourbar-five-points.yaml (candidate 0 of its run) at three of its
// task points: the crank AC points at exactly 1 rad at task 0.
constexpr const char* kLinkages =
    "candidate,cognate_class,A_x,A_y,B_x,B_y,C_x,C_y,D_x,D_y,len_AC,len_BD,len_CD,len_CP,len_DP,"
    "len_AB,grashof,cognate_B_x,cognate_B_y\n"
    "0,22,0,0,40,0,8.10453458802208,12.622064772118456,38.83077661021486,34.9804647862883,"
    "14.999999999999998,34.999999999999666,37.99999999999994,27.402189693526307,"
    "32.24406922210677,40,crank_rocker,1,2\n";
constexpr const char* kConfigurations =
    "candidate,task,A_x,A_y,B_x,B_y,C_x,C_y,D_x,D_y,P_x,P_y\n"
    "0,1,0,0,40,0,-6.105498099888951,13.70120042011839,26.935675364182938,32.47034680766376,"
    "-4.150516546787673,41.03356305357971\n"
    "0,0,0,0,40,0,8.10453458802208,12.622064772118456,38.830776610214855,34.980464786288294,"
    "6.9799913883970275,40.00116999110208\n";
constexpr const char* kTasks =
    "mechanism: fourbar\nunits: mm\nfixed_pivots:\n  A: [0, 0]\n  B: [40, 0]\npoints:\n"
    "  - [6.9799913883970275, 40.001169991102081]\n  - [-4.1505165467876814, 41.033563053579712]\n"
    "  - [-16.259369237087672, 29.776899835662288]\n  - [-20.27768358646307, 14.405418803626072]\n"
    "  - [-14.687889166073461, 5.7955209449299687]\n";

class LinkageExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("synth-export-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    Write("run.json", R"({"command": "fourbar"})");
    Write("linkages.csv", kLinkages);
    Write("configurations.csv", kConfigurations);
    Write("tasks.yaml", kTasks);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) {
    std::string error;
    ASSERT_TRUE(WriteFileAtomically((dir_ / name).string(), text, &error)) << error;
  }
  LinkageExport Load() {
    Expected<LinkageExport> linkage = LoadLinkageExport({dir_.string(), 0, 120, TestParts});
    EXPECT_TRUE(linkage.has_value()) << (linkage ? "" : ToString(linkage.error()));
    return linkage ? *linkage : LinkageExport{};
  }
  fs::path dir_;
};

void ExpectSame(const LinkageExport& a, const LinkageExport& b) {
  EXPECT_EQ(a.mechanism, b.mechanism);
  EXPECT_EQ(a.candidate, b.candidate);
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.input_link, b.input_link);
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t k = 0; k < a.joints.size(); ++k) {
    EXPECT_EQ(a.joints[k].name, b.joints[k].name);
    EXPECT_EQ(a.joints[k].at, b.joints[k].at);  // exactly: numbers round-trip
  }
  ASSERT_EQ(a.links.size(), b.links.size());
  for (std::size_t k = 0; k < a.links.size(); ++k) {
    EXPECT_EQ(a.links[k].name, b.links[k].name);
    EXPECT_EQ(a.links[k].length, b.links[k].length);
  }
  ASSERT_EQ(a.tasks.size(), b.tasks.size());
  for (std::size_t k = 0; k < a.tasks.size(); ++k) {
    EXPECT_EQ(a.tasks[k].input_angle_deg, b.tasks[k].input_angle_deg);
    EXPECT_EQ(a.tasks[k].curve_point, b.tasks[k].curve_point);
    ASSERT_EQ(a.tasks[k].joints.size(), b.tasks[k].joints.size());
    for (std::size_t j = 0; j < a.tasks[k].joints.size(); ++j) {
      EXPECT_EQ(a.tasks[k].joints[j].at, b.tasks[k].joints[j].at);
    }
  }
  EXPECT_EQ(a.frame_on_link5.has_value(), b.frame_on_link5.has_value());
  EXPECT_EQ(a.curve_point, b.curve_point);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t c = 0; c < a.curve.size(); ++c) {
    EXPECT_EQ(a.curve[c].closed, b.curve[c].closed);
    EXPECT_EQ(a.curve[c].holds_tasks, b.curve[c].holds_tasks);
    EXPECT_EQ(a.curve[c].points, b.curve[c].points);
  }
}

TEST_F(LinkageExportTest, ReadsTheCandidate) {
  const LinkageExport linkage = Load();
  EXPECT_EQ(linkage.mechanism, "fourbar");
  EXPECT_EQ(linkage.units, "mm");
  // linkages.csv's joints (not cognate_B), then P from configuration 0.
  ASSERT_EQ(linkage.joints.size(), 5u);
  EXPECT_EQ(linkage.joints[3].name, "D");
  EXPECT_EQ(linkage.joints[3].at.x(), 38.83077661021486);
  EXPECT_EQ(linkage.joints[4].name, "P");
  EXPECT_EQ(linkage.joints[4].at.y(), 40.00116999110208);
  ASSERT_EQ(linkage.links.size(), 6u);
  EXPECT_EQ(linkage.links[0].name, "AC");
  // Tasks in task order, whatever the file's row order.
  ASSERT_EQ(linkage.tasks.size(), 2u);
  EXPECT_NEAR(linkage.tasks[0].input_angle_deg, 180 / M_PI, 1e-9);
  EXPECT_NEAR(linkage.tasks[1].input_angle_deg,
              std::atan2(13.70120042011839, -6.105498099888951) * 180 / M_PI, 1e-12);
  EXPECT_FALSE(linkage.frame_on_link5.has_value());
  EXPECT_EQ(linkage.tasks[1].curve_point, Eigen::Vector2d(-4.150516546787673, 41.03356305357971));
}

TEST_F(LinkageExportTest, TheCouplerCurvePassesThroughTheTasks) {
  const LinkageExport linkage = Load();
  ASSERT_FALSE(linkage.curve.empty());
  const CurveCircuit& circuit = linkage.curve.front();
  EXPECT_TRUE(circuit.holds_tasks);
  EXPECT_TRUE(circuit.closed);  // a crank-rocker's crank turns fully
  EXPECT_GE(circuit.points.size(), 120u);
  for (const ExportedTask& task : linkage.tasks) {
    const Eigen::Vector2d p = task.joints.back().at;
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& q : circuit.points) nearest = std::min(nearest, (q - p).norm());
    // Samples of a coupler curve about 150 mm long: one lies within a couple of mm.
    EXPECT_LT(nearest, 3.0);
  }
  // Every sample is within reach of A: |AP| <= |AC| + |CP|.
  for (const Eigen::Vector2d& q : circuit.points) EXPECT_LE(q.norm(), 15.0 + 27.41);
}

TEST_F(LinkageExportTest, JsonRoundTrip) {
  const LinkageExport linkage = Load();
  Expected<LinkageExport> back = ParseExportJson(FormatExportJson(linkage), "x.json");
  ASSERT_TRUE(back.has_value()) << ToString(back.error());
  ExpectSame(linkage, *back);
}

TEST_F(LinkageExportTest, CsvRoundTrip) {
  const LinkageExport linkage = Load();
  Expected<LinkageExport> back = ParseExportCsv(FormatExportCsv(linkage), "x.csv");
  ASSERT_TRUE(back.has_value()) << ToString(back.error());
  ExpectSame(linkage, *back);
}

TEST_F(LinkageExportTest, DxfFollowsTheGroupCodeRules) {
  const std::string dxf = FormatExportDxf(Load());
  // Pairs of lines: an integer group code, then its value; sections open and close; EOF last.
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < dxf.size()) {
    const std::size_t end = dxf.find('\n', start);
    lines.push_back(dxf.substr(start, end - start));
    start = end + 1;
  }
  ASSERT_EQ(lines.size() % 2, 0u);
  int open_sections = 0;
  for (std::size_t k = 0; k < lines.size(); k += 2) {
    ASSERT_FALSE(lines[k].empty());
    for (char c : lines[k]) ASSERT_TRUE(std::isdigit(static_cast<unsigned char>(c))) << lines[k];
    if (lines[k] == "0" && lines[k + 1] == "SECTION") ++open_sections;
    if (lines[k] == "0" && lines[k + 1] == "ENDSEC") --open_sections;
    ASSERT_GE(open_sections, 0);
    ASSERT_LE(open_sections, 1);
  }
  EXPECT_EQ(open_sections, 0);
  EXPECT_EQ(lines[lines.size() - 2], "0");
  EXPECT_EQ(lines.back(), "EOF");
  EXPECT_NE(dxf.find("8\nJOINT_P\n10\n6.9799913883970275\n20\n40.00116999110208\n"),
            std::string::npos);
}

TEST_F(LinkageExportTest, ErrorsNameTheFile) {
  Expected<LinkageExport> missing = LoadLinkageExport({dir_.string(), 7, 180, TestParts});
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(ToString(missing.error()).find("linkages.csv"), std::string::npos);
  EXPECT_NE(ToString(missing.error()).find("no candidate 7"), std::string::npos);
  Write("run.json", R"({"command": "solve"})");
  Expected<LinkageExport> solve = LoadLinkageExport({dir_.string(), 0, 180, TestParts});
  ASSERT_FALSE(solve.has_value());
  EXPECT_NE(ToString(solve.error()).find("not a mechanism run"), std::string::npos);
  fs::remove(dir_ / "run.json");
  EXPECT_FALSE(LoadLinkageExport({dir_.string(), 0, 180, TestParts}).has_value());
}

TEST(ExportFormat, Names) {
  ExportFormat format;
  ASSERT_TRUE(ExportFormatFromString("dxf", &format));
  EXPECT_EQ(format, ExportFormat::kDxf);
  EXPECT_EQ(ExportExtension(format), "dxf");
  EXPECT_FALSE(ExportFormatFromString("DXF", &format));
}

}  // namespace
}  // namespace synth
