// The synth subcommands. Each Register* adds a subcommand to the app and returns a function
// that runs it (after parsing) and returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace synth::cli {

using Command = std::function<int()>;

Command RegisterTrack(CLI::App& app);
Command RegisterSolve(CLI::App& app);
Command RegisterResume(CLI::App& app);
Command RegisterEstimate(CLI::App& app);

}  // namespace synth::cli
