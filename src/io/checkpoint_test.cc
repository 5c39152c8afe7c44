#include "src/io/checkpoint.h"

#include "src/io/file_util.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace synth {
namespace {

std::uint64_t Bits(double value) { return std::bit_cast<std::uint64_t>(value); }

// Bit-exact comparison of two doubles (distinguishes -0.0 from 0.0).
#define EXPECT_SAME_DOUBLE(a, b) EXPECT_EQ(Bits(a), Bits(b)) << (a) << " vs " << (b)

void ExpectSameVector(const VectorXc& a, const VectorXc& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_EQ(Bits(a[i].real()), Bits(b[i].real())) << what << "[" << i << "].re";
    EXPECT_EQ(Bits(a[i].imag()), Bits(b[i].imag())) << what << "[" << i << "].im";
  }
}

void ExpectSameState(const MonodromyState& a, const MonodromyState& b) {
  ExpectSameVector(a.base_parameters, b.base_parameters, "base_parameters");
  ASSERT_EQ(a.representatives.size(), b.representatives.size());
  for (std::size_t c = 0; c < a.representatives.size(); ++c) {
    ExpectSameVector(a.representatives[c], b.representatives[c],
                     "representatives[" + std::to_string(c) + "]");
  }
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t k = 0; k < a.loops.size(); ++k) {
    SCOPED_TRACE("loops[" + std::to_string(k) + "]");
    EXPECT_EQ(a.loops[k].loop, b.loops[k].loop);
    EXPECT_EQ(a.loops[k].started, b.loops[k].started);
    EXPECT_EQ(a.loops[k].ended, b.loops[k].ended);
    EXPECT_EQ(a.loops[k].recaptured, b.loops[k].recaptured);
    EXPECT_EQ(a.loops[k].new_classes, b.loops[k].new_classes);
    EXPECT_EQ(a.loops[k].failed, b.loops[k].failed);
    EXPECT_EQ(a.loops[k].known_after, b.loops[k].known_after);
    EXPECT_EQ(a.loops[k].jumps, b.loops[k].jumps);
    EXPECT_SAME_DOUBLE(a.loops[k].seconds, b.loops[k].seconds);
  }
  EXPECT_EQ(a.stale, b.stale);
  EXPECT_EQ(a.paths_tracked, b.paths_tracked);
  EXPECT_EQ(a.path_failures, b.path_failures);
  EXPECT_SAME_DOUBLE(a.elapsed_seconds, b.elapsed_seconds);
  EXPECT_EQ(a.pending_loop, b.pending_loop);
  ASSERT_EQ(a.pending.size(), b.pending.size());
  for (std::size_t k = 0; k < a.pending.size(); ++k) {
    SCOPED_TRACE("pending[" + std::to_string(k) + "]");
    EXPECT_EQ(a.pending[k].start, b.pending[k].start);
    EXPECT_EQ(a.pending[k].status, b.pending[k].status);
    EXPECT_EQ(a.pending[k].accepted_steps, b.pending[k].accepted_steps);
    EXPECT_EQ(a.pending[k].rejected_steps, b.pending[k].rejected_steps);
    ExpectSameVector(a.pending[k].x, b.pending[k].x, "x");
    ExpectSameVector(a.pending[k].at_q2, b.pending[k].at_q2, "at_q2");
  }
  EXPECT_EQ(a.segments_tracked, b.segments_tracked);
  EXPECT_EQ(a.handover_loop, b.handover_loop);
  ASSERT_EQ(a.handover.size(), b.handover.size());
  for (std::size_t c = 0; c < a.handover.size(); ++c) {
    ExpectSameVector(a.handover[c], b.handover[c], "handover[" + std::to_string(c) + "]");
  }
}

// A state with random values and the doubles that a careless text format gets wrong.
MonodromyState MakeState(int dim = 6, int classes = 9) {
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> exponent(-300, 300);
  auto random_vector = [&](int n) {
    VectorXc v(n);
    for (int i = 0; i < n; ++i) {
      v[i] = Complex(normal(rng) * std::pow(10.0, exponent(rng)), normal(rng));
    }
    return v;
  };
  const std::vector<double> awkward = {1e-300,
                                       -0.0,
                                       0.1 + 0.2,
                                       0.0,
                                       std::numeric_limits<double>::denorm_min(),
                                       -std::numeric_limits<double>::min(),
                                       std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::lowest(),
                                       std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       std::nextafter(1.0, 2.0),
                                       1.0 / 3.0};

  MonodromyState state;
  state.base_parameters = random_vector(5);
  state.base_parameters[1] = Complex(-0.0, 1e-300);
  state.base_parameters[2] = Complex(0.1 + 0.2, -0.0);
  for (int c = 0; c < classes; ++c) state.representatives.push_back(random_vector(dim));
  for (std::size_t i = 0; i < awkward.size(); ++i) {
    VectorXc& rep = state.representatives[i % state.representatives.size()];
    rep[static_cast<Eigen::Index>(i % static_cast<std::size_t>(dim))] =
        Complex(awkward[i], awkward[awkward.size() - 1 - i]);
  }
  for (int k = 0; k < 4; ++k) {
    LoopRecord loop;
    loop.loop = k + 1;
    loop.started = 100 + k;
    loop.ended = 90 + k;
    loop.recaptured = 80 + k;
    loop.new_classes = 10 - k;
    loop.failed = k;
    loop.known_after = 200 + 3 * k;
    loop.jumps = 2 * k;
    loop.seconds = k == 0 ? 0.1 + 0.2 : std::abs(normal(rng)) * 1e3;
    state.loops.push_back(loop);
  }
  state.loops.back().known_after = std::numeric_limits<std::int64_t>::max();
  state.stale = 3;
  state.paths_tracked = 123456789012345;
  state.path_failures = 42;
  state.elapsed_seconds = 0.1 + 0.2;
  state.pending_loop = 5;
  const PathStatus statuses[] = {PathStatus::kSuccess, PathStatus::kSingular, PathStatus::kDiverged,
                                 PathStatus::kStepSizeTooSmall};
  for (int k = 0; k < 4; ++k) {
    PendingPath path;
    path.start = 2 * k + 1;
    path.status = statuses[k];
    path.x = random_vector(dim);
    path.accepted_steps = 17 * k + 3;
    path.rejected_steps = k;
    if (k % 2 == 0) path.at_q2 = random_vector(dim);  // odd ones failed before q2
    state.pending.push_back(path);
  }
  state.pending[1].x[0] = Complex(-0.0, 1e-300);
  state.pending[3].x = VectorXc();  // a path that stopped before producing a point
  state.segments_tracked = 345678901234;
  state.handover_loop = 5;
  for (int c = 0; c < classes; ++c) {
    // Classes whose path in the previous loop failed have no handover point.
    state.handover.push_back(c % 3 == 1 ? VectorXc() : random_vector(dim));
  }
  return state;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    lines.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// 1-based number of the first line that starts with `prefix`.
int LineStartingWith(const std::string& text, const std::string& prefix) {
  const std::vector<std::string> lines = Lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].starts_with(prefix)) return static_cast<int>(i) + 1;
  }
  return -1;
}

TEST(Checkpoint, RoundTripsEveryFieldBitForBit) {
  const MonodromyState state = MakeState();
  const std::string text = FormatCheckpoint(state, "system=abc seed=7");
  EXPECT_TRUE(text.starts_with("synth-checkpoint 2\n")) << text;
  std::string fingerprint;
  Expected<MonodromyState> parsed = ParseCheckpoint(text, "state.ckpt", &fingerprint);
  ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
  EXPECT_EQ(fingerprint, "system=abc seed=7");
  ExpectSameState(state, *parsed);
  // Writing the parsed state again gives the same bytes.
  EXPECT_EQ(FormatCheckpoint(*parsed, fingerprint), text);
}

TEST(Checkpoint, RoundTripsAnEmptyState) {
  const MonodromyState state;
  Expected<MonodromyState> parsed = ParseCheckpoint(FormatCheckpoint(state, ""), "e", nullptr);
  ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
  ExpectSameState(state, *parsed);
}

TEST(Checkpoint, RoundTripsAnyFingerprint) {
  const MonodromyState state = MakeState(2, 2);
  for (const std::string& fingerprint :
       {std::string(), std::string("plain"), std::string("  spaces  around "),
        std::string("back\\slash \\n not a newline"), std::string("two\nlines\r\nand CR"),
        std::string("trailing backslash\\"), std::string("sha256:0123456789abcdef")}) {
    const std::string text = FormatCheckpoint(state, fingerprint);
    EXPECT_EQ(LineStartingWith(text, "stale "), 3) << "the fingerprint takes one line";
    std::string read = "unset";
    Expected<MonodromyState> parsed = ParseCheckpoint(text, "f.ckpt", &read);
    ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
    EXPECT_EQ(read, fingerprint);
  }
}

TEST(Checkpoint, AcceptsCrlfLineEnds) {
  const MonodromyState state = MakeState(3, 3);
  std::string crlf;
  for (const std::string& line : Lines(FormatCheckpoint(state, "fp"))) crlf += line + "\r\n";
  std::string fingerprint;
  Expected<MonodromyState> parsed = ParseCheckpoint(crlf, "crlf.ckpt", &fingerprint);
  ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
  EXPECT_EQ(fingerprint, "fp");
  ExpectSameState(state, *parsed);
}

TEST(Checkpoint, RejectsATruncatedFileNamingTheLine) {
  const MonodromyState state = MakeState();
  const std::string text = FormatCheckpoint(state, "fp");
  const int rep_header = LineStartingWith(text, "representatives ");
  ASSERT_GT(rep_header, 0);

  // Cut in the middle of the third representative.
  std::vector<std::string> lines = Lines(text);
  const int cut_line = rep_header + 3;
  std::string cut;
  for (int i = 0; i < cut_line - 1; ++i) cut += lines[static_cast<std::size_t>(i)] + "\n";
  cut += lines[static_cast<std::size_t>(cut_line - 1)].substr(0, 30);
  Expected<MonodromyState> parsed = ParseCheckpoint(cut, "cut.ckpt", nullptr);
  ASSERT_FALSE(parsed.has_value());
  ASSERT_EQ(parsed.error().size(), 1u);
  const Error& error = parsed.error()[0];
  EXPECT_EQ(error.file, "cut.ckpt");
  EXPECT_EQ(error.line, cut_line);
  EXPECT_EQ(error.key, "representatives[2]");
  EXPECT_NE(error.message.find("expected 12 numbers"), std::string::npos) << error.message;

  // Cut at the end of a line: the missing line is named.
  cut = Join(std::vector<std::string>(lines.begin(), lines.begin() + rep_header + 4));
  parsed = ParseCheckpoint(cut, "cut.ckpt", nullptr);
  ASSERT_FALSE(parsed.has_value());
  EXPECT_EQ(parsed.error()[0].line, rep_header + 5);
  EXPECT_EQ(parsed.error()[0].key, "representatives[4]");
  EXPECT_NE(parsed.error()[0].message.find("unexpected end of file"), std::string::npos)
      << parsed.error()[0].message;

  // Without the closing line.
  parsed = ParseCheckpoint(Join(std::vector<std::string>(lines.begin(), lines.end() - 1)),
                           "cut.ckpt", nullptr);
  ASSERT_FALSE(parsed.has_value());
  EXPECT_EQ(parsed.error()[0].line, static_cast<int>(lines.size()));
  EXPECT_EQ(parsed.error()[0].key, "end");
}

TEST(Checkpoint, RejectsEveryTruncationWithoutCrashing) {
  const std::string text = FormatCheckpoint(MakeState(2, 3), "fp");
  // Only the final line end may be missing.
  ASSERT_TRUE(ParseCheckpoint(text.substr(0, text.size() - 1), "t", nullptr).has_value());
  for (std::size_t n = 0; n + 1 < text.size(); ++n) {
    Expected<MonodromyState> parsed = ParseCheckpoint(text.substr(0, n), "t.ckpt", nullptr);
    ASSERT_FALSE(parsed.has_value()) << "accepted the first " << n << " bytes";
    EXPECT_EQ(parsed.error()[0].file, "t.ckpt");
    EXPECT_GT(parsed.error()[0].line, 0);
  }
}

TEST(Checkpoint, RejectsACorruptedNumberNamingLineAndColumn) {
  const MonodromyState state = MakeState();
  const std::string text = FormatCheckpoint(state, "fp");
  std::vector<std::string> lines = Lines(text);
  const int rep_header = LineStartingWith(text, "representatives ");
  const int bad_line = rep_header + 2;  // representatives[1]
  std::string& line = lines[static_cast<std::size_t>(bad_line - 1)];
  // Corrupt the third number (re of component 1).
  std::size_t start = 0;
  for (int i = 0; i < 2; ++i) start = line.find(' ', start) + 1;
  const std::size_t end = line.find(' ', start);
  line.replace(start, end - start, "1.5e+x7");
  Expected<MonodromyState> parsed = ParseCheckpoint(Join(lines), "bad.ckpt", nullptr);
  ASSERT_FALSE(parsed.has_value());
  const Error& error = parsed.error()[0];
  EXPECT_EQ(error.file, "bad.ckpt");
  EXPECT_EQ(error.line, bad_line);
  EXPECT_EQ(error.column, static_cast<int>(start) + 1);
  EXPECT_EQ(error.key, "representatives[1]");
  EXPECT_NE(error.message.find("'1.5e+x7'"), std::string::npos) << error.message;
  EXPECT_NE(error.ToString().find("bad.ckpt:" + std::to_string(bad_line)), std::string::npos);
}

TEST(Checkpoint, RejectsMalformedStructure) {
  const std::string text = FormatCheckpoint(MakeState(2, 2), "fp");
  struct Case {
    std::string from, to;  // first occurrence of `from` replaced by `to`
    std::string key;
    std::string message_part;
  };
  const std::vector<Case> cases = {
      {"synth-checkpoint 2", "something else", "header", "not a synth checkpoint"},
      {"synth-checkpoint 2", "synth-checkpoint 3", "header", "unsupported checkpoint version 3"},
      {"handover_loop 5", "handover_loop x", "handover_loop", "found 'x'"},
      {"\nhandover 2\n", "\nhandover 3\n", "handover[2]", "found 'end'"},
      {"stale 3", "stale three", "stale", "found 'three'"},
      {"stale 3", "stale -1", "stale", "out of range"},
      {"paths_tracked", "paths_trekked", "paths_tracked", "expected 'paths_tracked'"},
      {" success ", " succeeded ", "pending[0]", "expected a path status"},
      {"representatives 2 2", "representatives 2 3", "representatives[0]", "expected 6 numbers"},
      {"representatives 2 2", "representatives 99999999999 2", "representatives",
       "more than the rest of the file"},
      {"pending 4", "pending 4 extra", "pending", "unexpected 'extra'"},
      {"\nend\n", "\nend\nmore\n", "end", "unexpected text after 'end'"},
  };
  for (const Case& c : cases) {
    std::string bad = text;
    const std::size_t at = bad.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    bad.replace(at, c.from.size(), c.to);
    Expected<MonodromyState> parsed = ParseCheckpoint(bad, "m.ckpt", nullptr);
    ASSERT_FALSE(parsed.has_value()) << c.to;
    EXPECT_EQ(parsed.error()[0].key, c.key) << c.to;
    EXPECT_NE(parsed.error()[0].message.find(c.message_part), std::string::npos)
        << c.to << ": " << parsed.error()[0].message;
  }
}

TEST(Checkpoint, ReadsVersionOneAndDropsItsPendingPaths) {
  // Version 1 had no segment count, no handover and no points at q2; its pending paths were
  // tracked around loops with other random points.
  const std::string text =
      "synth-checkpoint 1\n"
      "fingerprint fp\n"
      "stale 1\n"
      "paths_tracked 7\n"
      "path_failures 0\n"
      "elapsed_seconds 1.5\n"
      "pending_loop 3\n"
      "base_parameters 1\n"
      "0.5 -1\n"
      "representatives 2 1\n"
      "1 0\n"
      "-1 0\n"
      "loops 1\n"
      "1 1 1 0 1 0 2 0 0.25\n"
      "pending 1\n"
      "0 success 12 1 1 -1 0\n"
      "end\n";
  Expected<MonodromyState> parsed = ParseCheckpoint(text, "old.ckpt", nullptr);
  ASSERT_TRUE(parsed.has_value()) << ToString(parsed.error());
  EXPECT_EQ(parsed->representatives.size(), 2u);
  EXPECT_EQ(parsed->loops.size(), 1u);
  EXPECT_EQ(parsed->paths_tracked, 7);
  EXPECT_EQ(parsed->pending_loop, 0);
  EXPECT_TRUE(parsed->pending.empty());
  EXPECT_EQ(parsed->handover_loop, 0);
  EXPECT_TRUE(parsed->handover.empty());
}

TEST(Checkpoint, WritesAndReadsAFile) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "synth_ckpt";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "run.ckpt").string();
  const MonodromyState state = MakeState();
  std::string error;
  ASSERT_TRUE(WriteCheckpoint(path, state, "seed=1", &error)) << error;
  // Overwrite with a newer state: the file is replaced as a whole.
  MonodromyState newer = state;
  newer.loops.pop_back();
  newer.pending.clear();
  newer.pending_loop = 0;
  ASSERT_TRUE(WriteCheckpoint(path, newer, "seed=2", &error)) << error;
  std::string fingerprint;
  Expected<MonodromyState> read = ReadCheckpoint(path, &fingerprint);
  ASSERT_TRUE(read.has_value()) << ToString(read.error());
  EXPECT_EQ(fingerprint, "seed=2");
  ExpectSameState(newer, *read);
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1) << "no temporary file is left behind";

  Expected<MonodromyState> missing = ReadCheckpoint((dir / "missing.ckpt").string(), nullptr);
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error()[0].ToString().find("missing.ckpt"), std::string::npos);
  EXPECT_FALSE(WriteCheckpoint((dir / "no_such_dir" / "x.ckpt").string(), state, "", &error));
  EXPECT_FALSE(error.empty());
}

TEST(Checkpoint, StreamedFileOfALargeStateHasTheBytesOfTheFormattedText) {
  // 3000 representatives in 70 unknowns are about 9 MB of text: the streamed writer hands it
  // to the file in several 1 MiB chunks, and the file must equal the text built in one piece.
  const MonodromyState state = MakeState(70, 3000);
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "synth_stream";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "big.ckpt").string();
  std::string error;
  ASSERT_TRUE(WriteCheckpoint(path, ViewOf(state), "fp", &error)) << error;
  Expected<std::string> bytes = ReadTextFile(path);
  ASSERT_TRUE(bytes.has_value());
  const std::string text = FormatCheckpoint(state, "fp");
  EXPECT_GT(text.size(), std::size_t{4} << 20);
  EXPECT_TRUE(*bytes == text) << "streamed " << bytes->size() << " bytes, formatted "
                              << text.size();
  Expected<MonodromyState> read = ReadCheckpoint(path, nullptr);
  ASSERT_TRUE(read.has_value()) << ToString(read.error());
  ExpectSameState(state, *read);
}

}  // namespace
}  // namespace synth
