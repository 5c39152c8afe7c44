// The synth subcommands. Each Register* adds a subcommand to the app and returns a function
// that runs it (after parsing) and returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace synth::cli {

using Command = std::function<int()>;

Command RegisterTrack(CLI::App& app);
Command RegisterSolve(CLI::App& app);
Command RegisterResume(CLI::App& app);
Command RegisterEstimate(CLI::App& app);
Command RegisterFourBar(CLI::App& app);
Command RegisterWatt1(CLI::App& app);

struct MonodromyFlags;
struct CertifyFlags;
// Continues a `synth fourbar` run from its directory.
int ResumeFourBar(const std::string& dir, const MonodromyFlags& flags, const CertifyFlags& certify);
// Continues a `synth watt1` run from its directory.
int ResumeWatt1(const std::string& dir, const MonodromyFlags& flags, const CertifyFlags& certify);
Command RegisterCertify(CLI::App& app);
Command RegisterDraw(CLI::App& app);
Command RegisterReport(CLI::App& app);

}  // namespace synth::cli
