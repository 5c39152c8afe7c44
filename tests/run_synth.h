// Running the synth executable from integration tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace synth::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `SYNTH_BINARY arguments` through the shell and collects its output and exit code.
inline CommandResult RunSynth(const std::string& arguments) {
  const std::string command = std::string(SYNTH_BINARY) + " " + arguments + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace synth::testing
