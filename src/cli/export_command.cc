// synth export DIR --candidate K --format json|dxf|csv: one candidate of a mechanism run in a
// form other tools read (src/io/linkage_export.h; docs/export.md).
#include "src/cli/commands.h"
#include "src/cli/run_support.h"
#include "src/io/file_util.h"
#include "src/io/linkage_export.h"
#include "src/mechanisms/mechanism.h"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace synth::cli {
namespace {

struct ExportArgs {
  std::string directory;
  int candidate = 0;
  std::string format = "json";
  std::string out;  // empty: DIR/export/candidate-K.EXT; "-": stdout
  int frames = 180;
};

int RunExport(const ExportArgs& args) {
  ExportFormat format;
  if (!ExportFormatFromString(args.format, &format)) {
    std::fprintf(stderr, "--format: '%s' is not json, dxf or csv\n", args.format.c_str());
    return kExitBadInput;
  }
  ExportOptions options;
  options.directory = args.directory;
  options.candidate = args.candidate;
  options.frames_per_circuit = args.frames;
  options.parts = FindExportPart;
  Expected<LinkageExport> linkage = LoadLinkageExport(options);
  if (!linkage) {
    PrintErrors(linkage.error());
    return kExitBadInput;
  }
  const std::string text = FormatExport(*linkage, format);
  if (args.out == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return kExitOk;
  }
  namespace fs = std::filesystem;
  fs::path path = args.out;
  if (path.empty()) {
    path = fs::path(args.directory) / "export" /
           ("candidate-" + std::to_string(args.candidate) + "." +
            std::string(ExportExtension(format)));
  }
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  std::string error;
  if (ec || !WriteFileAtomically(path.string(), text, &error)) {
    std::fprintf(stderr, "cannot write %s: %s\n", path.string().c_str(),
                 ec ? ec.message().c_str() : error.c_str());
    return kExitRuntimeFailure;
  }
  std::fprintf(stderr, "candidate %d (%s) written to %s\n", args.candidate,
               linkage->mechanism.c_str(), path.string().c_str());
  return kExitOk;
}

}  // namespace

Command RegisterExport(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* sub = app.add_subcommand(
      "export", "One candidate of a mechanism run as JSON, DXF or CSV (docs/export.md)");
  sub->add_option("DIR", args->directory, "Run directory of synth fourbar or watt1")->required();
  sub->add_option("--candidate", args->candidate, "The candidate (linkages.csv's candidate id)")
      ->check(CandidateIdCheck());
  sub->add_option("--format", args->format, "json, dxf (R12 ASCII) or csv")
      ->check(CLI::IsMember({"json", "dxf", "csv"}));
  sub->add_option("--out", args->out,
                  "Write to FILE ('-': standard output; default DIR/export/candidate-K.FORMAT)")
      ->check(NonEmptyPathCheck());
  sub->add_option("--frames", args->frames, "Samples of the coupler curve per circuit")
      ->check(CLI::Range(60, 100000));
  return [args, sub]() { return sub->parsed() ? RunExport(*args) : -1; };
}

}  // namespace synth::cli
