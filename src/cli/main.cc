// The synth executable: parses the command line and dispatches to a subcommand.
#include "src/cli/commands.h"
#include "src/cli/help_format.h"
#include "src/cli/run_support.h"

#include <CLI/CLI.hpp>

#include <cstdio>

#ifndef SYNTH_VERSION
#define SYNTH_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{
      "synth: planar linkage synthesis by monodromy, with live estimates of the "
      "solution count"};
  app.set_version_flag("--version", std::string("synth ") + SYNTH_VERSION);
  app.require_subcommand(1);
  synth::cli::ConfigureHelp(app);
  std::vector<synth::cli::Command> commands = {
      synth::cli::RegisterTrack(app), synth::cli::RegisterSolve(app),
      synth::cli::RegisterResume(app), synth::cli::RegisterEstimate(app)};
  for (synth::cli::Command& command : synth::cli::RegisterMechanisms(app)) {
    commands.push_back(std::move(command));
  }
  commands.push_back(synth::cli::RegisterCertify(app));
  commands.push_back(synth::cli::RegisterDraw(app));
  commands.push_back(synth::cli::RegisterRank(app));
  commands.push_back(synth::cli::RegisterExport(app));
  commands.push_back(synth::cli::RegisterReport(app));
  synth::cli::AddHelpExamples(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : synth::cli::kExitBadInput;
  }
  for (const synth::cli::Command& command : commands) {
    const int code = command();
    if (code < 0) continue;
    // A result that could not be saved is not a finished run (the failed writes were named
    // on stderr as they happened).
    const int failed_writes = synth::cli::OutputWriteFailures().load();
    if (failed_writes > 0 &&
        (code == synth::cli::kExitOk || code == synth::cli::kExitNotCertified)) {
      std::fprintf(stderr, "%d output file%s could not be written (see above)\n", failed_writes,
                   failed_writes == 1 ? "" : "s");
      return synth::cli::kExitRuntimeFailure;
    }
    return code;
  }
  return synth::cli::kExitBadInput;
}
