// The synth executable: runs its command line (src/cli/app.h).
#include "src/cli/app.h"

#include <string>
#include <vector>

int main(int argc, char** argv) {
  synth::cli::CommandLineOptions options;
  if (argc > 0) options.program_name = argv[0];
  return synth::cli::RunCommandLine(std::vector<std::string>(argv + 1, argv + argc), options);
}
