// synth estimate LOOPS.csv: recompute the capture–recapture estimates of a loop log.
#include "src/cli/commands.h"
#include "src/cli/run_support.h"
#include "src/estimate/capture_recapture.h"
#include "src/io/run_files.h"

#include <cstdio>
#include <memory>

namespace synth::cli {
namespace {

struct EstimateArgs {
  std::string loops_path;
  int window = 3;
};

int RunEstimate(const EstimateArgs& args) {
  std::vector<std::int64_t> loop_numbers;
  Expected<std::vector<LoopCounts>> counts = ReadLoopCounts(args.loops_path, &loop_numbers);
  if (!counts) {
    PrintErrors(counts.error());
    return kExitBadInput;
  }
  EstimatorOptions options;
  options.window = args.window;
  std::string why;
  if (!options.Validate(&why)) {
    std::fprintf(stderr, "--window: %s\n", why.c_str());
    return kExitBadInput;
  }
  const std::vector<LoopEstimates> estimates = EstimateLoops(*counts, options);
  const std::string table = FormatEstimatesCsv(loop_numbers, *counts, estimates);
  std::fwrite(table.data(), 1, table.size(), stdout);
  return kExitOk;
}

}  // namespace

Command RegisterEstimate(CLI::App& app) {
  auto args = std::make_shared<EstimateArgs>();
  CLI::App* sub = app.add_subcommand(
      "estimate", "Recompute Lincoln-Petersen, Chapman and Schnabel estimates from a loop log");
  sub->add_option("LOOPS.csv", args->loops_path,
                  "CSV with columns loop, started, ended, recaptured")
      ->required();
  sub->add_option("--window", args->window, "Schnabel rolling window (loops)");
  return [args, sub]() { return sub->parsed() ? RunEstimate(*args) : -1; };
}

}  // namespace synth::cli
