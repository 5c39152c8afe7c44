// The help text of every command: each option's default beside its description, and one
// example command line per command under its options.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace synth::cli {

// Makes every option added to `app` and to subcommands registered after this call capture
// its default, and prints that default as "[default: X]" after the option's description
// (options with an empty default, and flags, show none). Call before registering commands.
void ConfigureHelp(CLI::App& app);

// The example command line shown under `synth COMMAND --help`; empty for an unknown command.
std::string HelpExample(const std::string& command);

// Puts HelpExample(name) in the footer of every registered subcommand that has one.
void AddHelpExamples(CLI::App& app);

}  // namespace synth::cli
