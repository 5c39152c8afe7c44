// `synth <mechanism> TASKS.yaml` for every mechanism of the registry
// (src/mechanisms/mechanism.h), and their resume.
#include "src/cli/commands.h"
#include "src/cli/mechanism_run.h"
#include "src/cli/run_support.h"
#include "src/io/file_util.h"
#include "src/mechanisms/mechanism.h"

#include <filesystem>
#include <memory>
#include <string>

namespace synth::cli {
namespace {

namespace fs = std::filesystem;

using TaskPointer = std::shared_ptr<const MechanismTask>;

MechanismSetup SetupFor(const Mechanism& mechanism, const MechanismTask& task, bool with_target) {
  MechanismFamily family = mechanism.Family(task);
  MechanismSetup setup;
  setup.command = std::string(mechanism.name());
  setup.system = std::move(family.system);
  setup.symmetries = std::move(family.symmetries);
  if (with_target) setup.target = std::move(family.target);
  setup.make_start_pair = std::move(family.make_start_pair);
  return setup;
}

// Writes the candidate tables of the mechanism into the run directory.
MechanismFinish FinishFor(const Mechanism& mechanism, TaskPointer task) {
  return [&mechanism, task](const std::string& dir, const MonodromySolver& solver,
                            nlohmann::json& summary) {
    const CandidateResult result = mechanism.FindCandidates(
        *task, solver.solutions(), solver.base_parameters(), {.interrupt = &InterruptFlag()});
    for (const OutputTable& table : result.tables) {
      WriteOutput(dir, table.file_name, FormatCsv(table.table));
    }
    summary.update(result.summary);
    return result.report;
  };
}

// The task of `path`, or the errors printed and nullptr.
TaskPointer ReadTask(const Mechanism& mechanism, const std::string& path, std::string* text) {
  Expected<std::string> read = ReadTextFile(path);
  if (!read) {
    PrintErrors(read.error());
    return nullptr;
  }
  Expected<std::unique_ptr<const MechanismTask>> task = mechanism.ParseTask(*read, path);
  if (!task) {
    PrintErrors(task.error());
    return nullptr;
  }
  if (text) *text = std::move(*read);
  return TaskPointer(std::move(*task));
}

int RunMechanismCommand(const Mechanism& mechanism, MechanismCommandArgs& args) {
  const TaskPointer task = ReadTask(mechanism, args.task_path, &args.task_text);
  if (!task) return kExitBadInput;
  return RunMechanism(args, SetupFor(mechanism, *task, true), FinishFor(mechanism, task));
}

Command RegisterMechanism(CLI::App& app, const Mechanism& mechanism) {
  auto args = std::make_shared<MechanismCommandArgs>();
  const std::string name(mechanism.name());
  CLI::App* sub = app.add_subcommand(name, std::string(mechanism.description()));
  sub->add_option("TASKS.yaml", args->task_path, "Task file (mechanism: " + name + ")")->required();
  sub->add_option("--out", args->out, "Output directory (default synth-out/<input name>)")
      ->check(NonEmptyPathCheck());
  sub->add_flag("--force", args->force, "Overwrite an existing output directory");
  args->flags.AddTo(*sub);
  args->certify.certify = mechanism.certify_by_default();
  args->certify.AddTo(*sub, mechanism.certify_by_default());
  AddMechanismOutputFlags(*sub, *args);
  sub->footer("Example:\n  synth " + name + " " + std::string(mechanism.example_task()));
  return [args, sub, &mechanism]() {
    return sub->parsed() ? RunMechanismCommand(mechanism, *args) : -1;
  };
}

}  // namespace

std::vector<Command> RegisterMechanisms(CLI::App& app) {
  std::vector<Command> commands;
  for (const Mechanism* mechanism : Mechanisms()) {
    commands.push_back(RegisterMechanism(app, *mechanism));
  }
  return commands;
}

bool IsMechanismRun(const std::string& command) { return FindMechanism(command) != nullptr; }

int ResumeMechanismRun(const std::string& dir, const std::string& command,
                       const MonodromyFlags& flags, const nlohmann::json& certify_json) {
  const Mechanism* mechanism = FindMechanism(command);
  if (!mechanism) return kExitBadInput;
  const TaskPointer task = ReadTask(*mechanism, (fs::path(dir) / "tasks.yaml").string(), nullptr);
  if (!task) return kExitBadInput;
  const CertifyFlags certify =
      CertifyFlags::FromJson(certify_json, mechanism->certify_by_default());
  return ResumeMechanism(dir, flags, certify, SetupFor(*mechanism, *task, false),
                         FinishFor(*mechanism, task));
}

}  // namespace synth::cli
