// synth draw DIR: pictures of the linkages of a run directory (`synth fourbar`, `synth watt1`).
//
// Writes DIR/drawings/candidate-K.svg (every task configuration, the first opaque, with the
// curves and the legend) and DIR/drawings/candidate-K-animated.svg (the continuous motion), or
// FILE and FILE-animated.svg with --out. What is drawn, and how it is read from the run
// directory, is in src/report/candidate_drawing.h and src/report/run_directory.h.
#include "src/cli/draw_command.h"

#include "src/cli/commands.h"
#include "src/cli/run_support.h"
#include "src/io/linkage_svg.h"
#include "src/mechanisms/mechanism.h"
#include "src/report/candidate_drawing.h"
#include "src/report/run_directory.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>

namespace synth::cli {
namespace {

namespace fs = std::filesystem;

struct DrawArgs {
  std::string dir;
  int candidate = -1;  // -1: not given
  int top = 0;         // 0: not given
  std::string out;
};

// FILE and FILE-animated.svg for --out FILE; DIR/drawings/candidate-K(-animated).svg otherwise.
std::pair<std::string, std::string> OutputPaths(const DrawArgs& args, int candidate) {
  if (!args.out.empty()) {
    const fs::path out(args.out);
    const std::string extension = out.has_extension() ? out.extension().string() : ".svg";
    const fs::path animated = out.parent_path() / (out.stem().string() + "-animated" + extension);
    return {out.string(), animated.string()};
  }
  const fs::path base = fs::path(args.dir) / "drawings";
  const std::string stem = "candidate-" + std::to_string(candidate);
  return {(base / (stem + ".svg")).string(), (base / (stem + "-animated.svg")).string()};
}

bool Write(const std::string& path, const std::string& contents) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create the directory: %s\n",
                 target.parent_path().string().c_str(), ec.message().c_str());
    return false;
  }
  if (!WriteOutput(target.parent_path().string(), target.filename().string(), contents)) {
    return false;
  }
  std::fprintf(stderr, "wrote %s\n", path.c_str());
  return true;
}

// Bad flag combinations and a missing directory; 0 when the arguments are usable.
int CheckArgs(const DrawArgs& args) {
  if (!IsRunDirectory(args.dir)) return kExitBadInput;
  if (!args.out.empty() && args.top > 1) {
    std::fprintf(stderr, "--out names one file; it cannot be used with --top %d\n", args.top);
    return kExitBadInput;
  }
  std::error_code ec;
  if (!args.out.empty() && fs::is_directory(args.out, ec)) {
    std::fprintf(stderr, "--out %s: is a directory; --out names the picture's file (such as %s)\n",
                 args.out.c_str(), (fs::path(args.out) / "candidate.svg").string().c_str());
    return kExitBadInput;
  }
  return kExitOk;
}

int RunDraw(const DrawArgs& args) {
  if (const int code = CheckArgs(args); code != kExitOk) return code;
  Expected<RunDirectory> run = ReadRunDirectory(args.dir, FindDrawing);
  if (!run) {
    PrintErrors(run.error());
    return kExitBadInput;
  }
  std::vector<int> wanted;
  if (args.candidate >= 0) wanted.push_back(args.candidate);
  Expected<std::vector<CandidateRow>> candidates =
      SelectCandidates(*run, wanted, args.top > 0 ? args.top : 1);
  if (!candidates) {
    PrintErrors(candidates.error());
    return kExitBadInput;
  }
  for (const CandidateRow& candidate : *candidates) {
    Expected<CandidatePicture> picture = DrawCandidate(*run, candidate);
    if (!picture) {
      PrintErrors(picture.error());
      return kExitBadInput;
    }
    std::string why;
    if (!picture->drawing.Validate(&why)) {
      std::fprintf(stderr, "candidate %d: cannot draw: %s\n", candidate.id, why.c_str());
      return kExitBadInput;
    }
    const auto [still, animated] = OutputPaths(args, candidate.id);
    if (!Write(still, RenderLinkageSvg(picture->drawing)) ||
        !Write(animated, RenderLinkageAnimationSvg(picture->drawing))) {
      return kExitRuntimeFailure;
    }
  }
  return kExitOk;
}

}  // namespace

int DrawCandidates(const std::string& dir, int top) {
  DrawArgs args;
  args.dir = dir;
  args.top = top;
  return RunDraw(args);
}

Command RegisterDraw(CLI::App& app) {
  auto args = std::make_shared<DrawArgs>();
  CLI::App* sub = app.add_subcommand(
      "draw", "SVG pictures of the linkages of a run directory, still and animated");
  sub->add_option("DIR", args->dir,
                  "Run directory of a mechanism run (synth fourbar, watt1, burmester)")
      ->required();
  CLI::Option* candidate =
      sub->add_option("--candidate", args->candidate, "Draw this candidate (linkages.csv id)")
          ->check(CandidateIdCheck());
  CLI::Option* top =
      sub->add_option("--top", args->top, "Draw the first N candidates of linkages.csv")
          ->check(CLI::PositiveNumber);
  candidate->excludes(top);
  sub->add_option("--out", args->out,
                  "Write the picture to FILE and the animation to FILE-animated.svg "
                  "(default DIR/drawings/candidate-K.svg)")
      ->check(NonEmptyPathCheck());
  return [args, sub]() { return sub->parsed() ? RunDraw(*args) : -1; };
}

}  // namespace synth::cli
