#include "src/cli/app.h"

#include "src/cli/commands.h"
#include "src/cli/help_format.h"
#include "src/cli/run_support.h"

#include <CLI/CLI.hpp>

#include <signal.h>

#include <cstdio>

#ifndef SYNTH_VERSION
#define SYNTH_VERSION "unknown"
#endif

namespace synth::cli {
namespace {

// The SIGINT and SIGTERM handlers of the host process, put back when the command returns.
class SavedSignalHandlers {
 public:
  SavedSignalHandlers() {
    sigaction(SIGINT, nullptr, &interrupt_);
    sigaction(SIGTERM, nullptr, &terminate_);
  }
  ~SavedSignalHandlers() {
    sigaction(SIGINT, &interrupt_, nullptr);
    sigaction(SIGTERM, &terminate_, nullptr);
  }
  SavedSignalHandlers(const SavedSignalHandlers&) = delete;
  SavedSignalHandlers& operator=(const SavedSignalHandlers&) = delete;

 private:
  struct sigaction interrupt_ {};
  struct sigaction terminate_ {};
};

// The synth application with every subcommand registered; the functions that run them.
std::vector<Command> RegisterCommands(CLI::App& app) {
  app.set_version_flag("--version", std::string("synth ") + SYNTH_VERSION);
  app.require_subcommand(1);
  ConfigureHelp(app);
  std::vector<Command> commands = {RegisterTrack(app), RegisterSolve(app), RegisterResume(app),
                                   RegisterEstimate(app)};
  for (Command& command : RegisterMechanisms(app)) commands.push_back(std::move(command));
  commands.push_back(RegisterCertify(app));
  commands.push_back(RegisterDraw(app));
  commands.push_back(RegisterRank(app));
  commands.push_back(RegisterExport(app));
  commands.push_back(RegisterReport(app));
  AddHelpExamples(app);
  return commands;
}

constexpr const char* kDescription =
    "synth: planar linkage synthesis by monodromy, with live estimates of the solution count";

// Parses and runs one command; the exit code of the executable.
int ParseAndRun(const std::vector<std::string>& args, const std::string& program_name) {
  CLI::App app{kDescription};
  const std::vector<Command> commands = RegisterCommands(app);
  // CLI11 reads the program name (for --help) from argv[0], as in main().
  std::vector<const char*> argv = {program_name.c_str()};
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  for (const Command& command : commands) {
    const int code = command();
    if (code < 0) continue;
    // A result that could not be saved is not a finished run (the failed writes were named
    // on stderr as they happened).
    const int failed_writes = OutputWriteFailures().load();
    if (failed_writes > 0 && (code == kExitOk || code == kExitNotCertified)) {
      std::fprintf(stderr, "%d output file%s could not be written (see above)\n", failed_writes,
                   failed_writes == 1 ? "" : "s");
      return kExitRuntimeFailure;
    }
    return code;
  }
  return kExitBadInput;
}

}  // namespace

int RunCommandLine(const std::vector<std::string>& args, const CommandLineOptions& options) {
  // The two process-wide counters (run_support.h) describe one command: a host that runs
  // several must not see the last one's Ctrl-C or failed writes.
  InterruptFlag().store(false);
  OutputWriteFailures().store(0);
  if (!options.restore_signal_handlers) return ParseAndRun(args, options.program_name);
  const SavedSignalHandlers host_handlers;
  // From the first line on, not only from where a command installs them: a Ctrl-C during
  // parsing or set-up is then seen by the command (and by the host through InterruptFlag())
  // instead of waiting in the host's handler until the command is over.
  InstallInterruptHandler();
  return ParseAndRun(args, options.program_name);
}

std::vector<CommandOption> CommandOptions(const std::string& command) {
  CLI::App app{kDescription};
  RegisterCommands(app);
  const CLI::App& registered = app;
  std::vector<CommandOption> options;
  for (const CLI::App* sub : registered.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() != command) continue;
    for (const CLI::Option* option : sub->get_options()) {
      for (const std::string& name : option->get_lnames()) {
        if (name != "help") options.push_back({name, option->get_expected_min() > 0});
      }
    }
  }
  return options;
}

}  // namespace synth::cli
