#include "src/cli/help_format.h"

#include <map>
#include <memory>

namespace synth::cli {

namespace {

// CLI11's own formatter writes a default as "TYPE=VALUE" beside the option name, where a
// validator's long type text (FLOAT:FLOAT in [0 - 0.999999]) makes it hard to find; this one
// moves it to the end of the description.
class DefaultsAfterDescription : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* option) const override {
    std::string opts = CLI::Formatter::make_option_opts(option);
    const std::string shown = "=" + option->get_default_str();
    if (option->get_default_str().empty()) return opts;
    const std::size_t at = opts.find(shown);
    if (at != std::string::npos) opts.erase(at, shown.size());
    return opts;
  }

  std::string make_option_desc(const CLI::Option* option) const override {
    std::string desc = CLI::Formatter::make_option_desc(option);
    // A flag (no value) is off unless given; its captured "false" says nothing.
    if (option->get_type_size() == 0 || option->get_default_str().empty()) return desc;
    return desc + " [default: " + option->get_default_str() + "]";
  }
};

}  // namespace

void ConfigureHelp(CLI::App& app) {
  app.option_defaults()->always_capture_default();
  app.formatter(std::make_shared<DefaultsAfterDescription>());
}

std::string HelpExample(const std::string& command) {
  static const std::map<std::string, std::string> kExamples = {
      {"track", "synth track tasks/quadratic.yaml --out /tmp/quadratic-track"},
      {"solve", "synth solve tasks/cyclic5.yaml --certify --seed 3"},
      {"resume", "synth resume synth-out/watt1-seven-poses --time-limit 3600"},
      {"estimate", "synth estimate synth-out/cyclic5/loops.csv --window 5"},
      {"certify", "synth certify synth-out/cyclic5 --trace-at task"},
      {"draw", "synth draw synth-out/fourbar-five-points --top 3"},
      {"rank", "synth rank synth-out/fourbar-five-points --filter 'longest_link<100'"},
      {"export",
       "synth export synth-out/fourbar-five-points --candidate 0 --format dxf --out "
       "crank-rocker.dxf"},
  };
  const auto found = kExamples.find(command);
  return found == kExamples.end() ? std::string() : found->second;
}

void AddHelpExamples(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    const std::string example = HelpExample(sub->get_name());
    if (!example.empty()) sub->footer("Example:\n  " + example);
  }
}

}  // namespace synth::cli
