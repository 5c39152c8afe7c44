#include "src/cli/help_format.h"

#include "src/cli/commands.h"

#include <gtest/gtest.h>

#include <vector>

namespace synth::cli {
namespace {

// The app as main() builds it.
std::vector<Command> RegisterAll(CLI::App& app) {
  ConfigureHelp(app);
  std::vector<Command> commands = {RegisterTrack(app), RegisterSolve(app), RegisterResume(app),
                                   RegisterEstimate(app)};
  for (Command& command : RegisterMechanisms(app)) commands.push_back(std::move(command));
  for (Command command :
       {RegisterCertify(app), RegisterDraw(app), RegisterRank(app), RegisterExport(app)}) {
    commands.push_back(std::move(command));
  }
  AddHelpExamples(app);
  return commands;
}

TEST(HelpFormat, DefaultFollowsTheDescription) {
  CLI::App app{"test"};
  ConfigureHelp(app);
  CLI::App* sub = app.add_subcommand("sub", "a subcommand");
  int loops = 7;
  std::string empty;
  bool flag = false;
  sub->add_option("--loops", loops, "Loops to run");
  sub->add_option("--name", empty, "A name");
  sub->add_flag("--flag", flag, "A flag");
  const std::string help = sub->help();
  EXPECT_NE(help.find("Loops to run [default: 7]"), std::string::npos) << help;
  // Not also beside the type, as CLI11 writes it.
  EXPECT_EQ(help.find("INT=7"), std::string::npos) << help;
  EXPECT_NE(help.find("A name\n"), std::string::npos) << help;
  EXPECT_NE(help.find("A flag\n"), std::string::npos) << help;
}

TEST(HelpFormat, EveryCommandShowsDefaultsAndAnExample) {
  CLI::App app{"synth"};
  const std::vector<Command> commands = RegisterAll(app);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    const std::string help = sub->help();
    // Mechanisms name their own example task (mechanism.h); the other commands' are listed.
    const std::string example = HelpExample(sub->get_name());
    const std::string shown = "Example:\n  synth " + sub->get_name() + " ";
    EXPECT_NE(help.find(shown), std::string::npos) << help;
    if (!example.empty()) EXPECT_NE(help.find("Example:\n  " + example), std::string::npos);
    EXPECT_EQ(help.find("{false}"), std::string::npos) << help;
  }
  const std::string solve = app.get_subcommand("solve")->help();
  for (const char* shown : {"[default: 1]", "[default: 0]", "[default: 2]", "[default: 3]"}) {
    EXPECT_NE(solve.find(shown), std::string::npos) << shown << "\n" << solve;
  }
  const std::string fourbar = app.get_subcommand("fourbar")->help();
  EXPECT_NE(fourbar.find("--no-certify "), std::string::npos) << fourbar;
}

TEST(HelpFormat, UnknownCommandHasNoExample) { EXPECT_EQ(HelpExample("nonsense"), ""); }

}  // namespace
}  // namespace synth::cli
