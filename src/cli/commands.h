// The synth subcommands. Each Register* adds a subcommand to the app and returns a function
// that runs it (after parsing) and returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace synth::cli {

using Command = std::function<int()>;

Command RegisterTrack(CLI::App& app);
Command RegisterSolve(CLI::App& app);
Command RegisterResume(CLI::App& app);
Command RegisterEstimate(CLI::App& app);
// `synth <mechanism>` for every mechanism of the registry (src/mechanisms/mechanism.h).
std::vector<Command> RegisterMechanisms(CLI::App& app);

struct MonodromyFlags;
// Whether `command` (run.json's) is a mechanism's.
bool IsMechanismRun(const std::string& command);
// Continues the mechanism run in `dir` described by its run.json `run`.
int ResumeMechanismRun(const std::string& dir, const nlohmann::json& run,
                       const MonodromyFlags& flags);
Command RegisterCertify(CLI::App& app);
Command RegisterDraw(CLI::App& app);
Command RegisterRank(CLI::App& app);
Command RegisterExport(CLI::App& app);
Command RegisterReport(CLI::App& app);

}  // namespace synth::cli
