// Running the synth executable from integration tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace synth::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `SYNTH_BINARY arguments` through the shell and collects its output and exit code.
// Each run gets an empty cache directory of its own (XDG_CACHE_HOME), removed afterwards, so
// that no test reads or writes the user's cache and no run warm-starts from an earlier one
// unless the test passes --cache itself.
// The same, with `launcher` (e.g. "mpirun -np 2") in front of the executable.
inline CommandResult RunSynthWith(const std::string& launcher, const std::string& arguments) {
  static int runs = 0;
  const std::filesystem::path cache = std::filesystem::temp_directory_path() /
                                      ("synth_test_cache_" + std::to_string(getpid()) + "_" +
                                       std::to_string(runs++));
  std::filesystem::remove_all(cache);
  std::filesystem::create_directories(cache);
  const std::string command = "XDG_CACHE_HOME='" + cache.string() + "' " + launcher + " " +
                              std::string(SYNTH_BINARY) + " " + arguments + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe) {
    char buffer[4096];
    std::size_t n;
    while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
    const int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::filesystem::remove_all(cache);
  return result;
}

inline CommandResult RunSynth(const std::string& arguments) { return RunSynthWith("", arguments); }

// A fresh empty directory under the system's temporary directory, unique to this process.
inline std::filesystem::path MakeTempDir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    (prefix + "_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace synth::testing
