// The synth command line as a library function: main() and the Python module (python/) both run
// every command through RunCommandLine, so they share its options, messages and exit codes.
#pragma once

#include <string>
#include <vector>

namespace synth::cli {

struct CommandLineOptions {
  // Restore the SIGINT and SIGTERM handlers found on entry when the command returns. A host
  // process (the Python interpreter) keeps its own Ctrl-C handling between commands; the synth
  // executable has no handlers of its own to restore.
  bool restore_signal_handlers = false;
  // argv[0] of the executable: the name --help shows in its usage line.
  std::string program_name = "synth";
};

// Runs one synth command line: `args` without the program name, e.g. {"fourbar", "tasks.yaml",
// "--force"}. Returns the exit code the executable would (README.md, "Exit codes"); --help and
// parse errors print as the executable does. A run stopped by SIGINT or SIGTERM returns 130
// after saving; with restore_signal_handlers, InterruptFlag() (run_support.h) says afterwards
// whether one came, even to a command that does not stop for it.
int RunCommandLine(const std::vector<std::string>& args, const CommandLineOptions& options = {});

// One --option of a command, as --help lists it.
struct CommandOption {
  std::string name;  // the long name without dashes, e.g. "out", "no-certify"
  bool takes_value;  // false for a flag (--force)
};

// The long options of `command` (e.g. "fourbar"), without --help; empty for no such command.
std::vector<CommandOption> CommandOptions(const std::string& command);

}  // namespace synth::cli
