// synth report DIR: report.html for a finished mechanism run (src/report/report.h).
#include "src/cli/commands.h"
#include "src/cli/run_support.h"
#include "src/mechanisms/mechanism.h"
#include "src/report/report.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>

namespace synth::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string dir;
  ReportOptions options;
};

int RunReport(const ReportArgs& args) {
  if (!IsRunDirectory(args.dir)) return kExitBadInput;
  Expected<ReportSummary> written = WriteReport(args.dir, FindDrawing, args.options);
  if (!written) {
    PrintErrors(written.error());
    return kExitBadInput;
  }
  std::fprintf(stderr, "wrote %s (%d candidates, %d drawn and animated, %zu kB)\n",
               written->path.c_str(), written->candidates, written->drawn,
               (written->bytes + 512) / 1024);
  return kExitOk;
}

}  // namespace

Command RegisterReport(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand(
      "report", "A self-contained report.html of a run: task, solve, candidates, animations");
  sub->add_option("DIR", args->dir, "Run directory of synth fourbar or watt1")->required();
  sub->add_option("--drawn", args->options.max_drawn_candidates,
                  "Draw and animate the first N candidates of linkages.csv")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->footer("Example: synth report synth-out/fourbar-five-points");
  return [args, sub]() { return sub->parsed() ? RunReport(*args) : -1; };
}

}  // namespace synth::cli
