// synth certify DIR | --system SYSTEM.yaml --parameters PARAMS.csv --solutions SOLUTIONS.csv:
// certify that a solution set (ours, or another solver's) is complete (trace test) and that
// every point is a distinct regular solution (Krawczyk).
#include "src/cli/certificate_scope.h"
#include "src/cli/commands.h"
#include "src/cli/monodromy_run.h"
#include "src/cli/run_support.h"
#include "src/io/run_files.h"
#include "src/io/system_file.h"
#include "src/solver/solution_set.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace synth::cli {
namespace {

struct CertifyArgs {
  std::string directory;
  std::string system_path;
  std::string parameters_path;
  std::string solutions_path;
  MonodromyFlags flags;
  CertifyFlags certify;
  bool quiet = false;  // no progress of the W' search on stderr
};

// The input files, from the run directory where not given; false when some are missing.
bool ResolveInputPaths(CertifyArgs& args) {
  namespace fs = std::filesystem;
  if (!args.directory.empty()) {
    const fs::path dir(args.directory);
    if (args.system_path.empty()) args.system_path = (dir / "system.yaml").string();
    if (args.parameters_path.empty()) args.parameters_path = (dir / "parameters.csv").string();
    if (args.solutions_path.empty()) args.solutions_path = (dir / "solutions.csv").string();
  }
  if (args.system_path.empty() || args.parameters_path.empty() || args.solutions_path.empty()) {
    std::fprintf(stderr, "give a run directory, or --system, --parameters and --solutions\n");
    return false;
  }
  return true;
}

// The set to certify: distinct points (a point listed twice is not a set of distinct
// solutions, and is refused as input); false after printing what is wrong.
bool ReadCertifyInput(const CertifyArgs& args, SystemFile* file, VectorXc* parameters,
                      std::vector<VectorXc>* points) {
  Expected<SystemFile> read = ReadSystemFile(args.system_path);
  if (!read) return PrintErrors(read.error()), false;
  *file = std::move(*read);
  Expected<VectorXc> p = ReadParametersCsv(args.parameters_path, file->system.parameters);
  if (!p) return PrintErrors(p.error()), false;
  *parameters = std::move(*p);
  Expected<std::vector<VectorXc>> x =
      ReadPointsCsv(args.solutions_path, file->system.variables, "", nullptr);
  if (!x) return PrintErrors(x.error()), false;
  *points = std::move(*x);
  if (points->empty()) {
    std::fprintf(stderr, "%s: no solutions\n", args.solutions_path.c_str());
    return false;
  }
  return true;
}

// The points as a solution set (one class each), or nullopt after naming a repeated row.
std::optional<SolutionSet> DistinctSet(const CertifyArgs& args, const PolynomialSystem& system,
                                       const VectorXc& parameters,
                                       const std::vector<VectorXc>& points) {
  MonodromyOptions defaults;
  SolutionSet distinct(system, {}, defaults.tolerance, 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int previous = distinct.FindPoint(points[i]);
    if (previous >= 0) {
      std::fprintf(stderr,
                   "%s: row %zu duplicates row %d (the same solution twice); remove duplicates "
                   "before certifying\n",
                   args.solutions_path.c_str(), i + 1, previous + 1);
      return std::nullopt;
    }
    distinct.InsertClass(points[i], parameters);
  }
  return distinct;
}

// The verdicts on stdout, the warning about uncertified points on stderr.
void PrintCertification(const CertifyArgs& args, const CertificationResult& result) {
  const TraceTestResult& trace = result.trace;
  std::printf(
      "trace test: %s, %s, %lld solutions, %lld other solutions, direction %s, form %s, at "
      "the %s%s%s\n",
      VerdictWord(trace), ResidualText(trace).c_str(), static_cast<long long>(trace.solutions),
      static_cast<long long>(trace.other_solutions), trace.direction.c_str(), trace.form.c_str(),
      result.point == "random" ? "random point" : "task", trace.message.empty() ? "" : "; ",
      trace.message.c_str());
  if (trace.passed) {
    std::printf("scope: %s (%s)\n", result.scope(), result.family.reason.c_str());
    if (!trace.form_assumption.empty()) {
      std::printf("form: traced over %s (%s)\n", trace.form.c_str(), trace.form_assumption.c_str());
    }
    // stdout has said it; stderr repeats only the warning of a component scope.
    PrintScope(result, /*quiet=*/true);
  }
  std::printf("%s\n", result.krawczyk.BriefReport().c_str());
  std::string rows;
  for (int point : UncertifiedPoints(result.krawczyk)) {
    rows += (rows.empty() ? "" : ", ") + std::to_string(point + 1);
  }
  const std::string warning = UncertifiedPointsWarning(
      result.krawczyk,
      "data row" + std::string(rows.find(',') == std::string::npos ? " " : "s ") + rows + " of " +
          args.solutions_path +
          (args.directory.empty() ? "" : " (uncertified_points in certificate.json, 0-based)"));
  if (!warning.empty()) std::fprintf(stderr, "%s\n", warning.c_str());
}

int RunCertify(CertifyArgs& args) {
  if (!ResolveInputPaths(args)) return kExitBadInput;
  SystemFile file;
  VectorXc parameters;
  std::vector<VectorXc> points;
  if (!ReadCertifyInput(args, &file, &parameters, &points)) return kExitBadInput;
  const PolynomialSystem& system = file.system;
  const std::optional<SolutionSet> distinct = DistinctSet(args, system, parameters, points);
  if (!distinct) return kExitBadInput;
  TraceTestOptions options;
  std::string why;
  if (!args.certify.ToOptions(system, args.flags, 0, &options, &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return kExitBadInput;
  }
  const Evaluator evaluator(system);
  CertifyOptions krawczyk_options;
  krawczyk_options.threads = args.flags.threads;
  CertificationResult result;
  result.requested = true;
  result.rounds = 1;
  result.krawczyk = CertifySolutions(evaluator, points, parameters, krawczyk_options);
  RunTraceTestFor(system, {}, *distinct, parameters, args.flags, args.certify, 0, !args.quiet,
                  &result);
  SetScope(system, args.flags.seed, &result);
  PrintCertification(args, result);
  if (!args.directory.empty()) {
    nlohmann::json certificate;
    AddCertification(args.directory, result, certificate, "certificate_");
    WriteOutput(args.directory, "certificate.json", certificate.dump(2) + "\n");
  }
  // The rule of a run on the same set (CertificationExitCode): a solutions file carries no
  // orbit structure, so no class can be short here.
  return CertificationExitCode(result, /*short_orbits=*/0);
}

}  // namespace

Command RegisterCertify(CLI::App& app) {
  auto args = std::make_shared<CertifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "certify",
      "Certify that a solution set is complete (trace test) and every point a distinct solution");
  sub->add_option("DIR", args->directory,
                  "Output directory of a run (system.yaml, parameters.csv, solutions.csv)");
  sub->add_option("--system", args->system_path, "System file");
  sub->add_option("--parameters", args->parameters_path, "CSV name,re,im of the parameters");
  sub->add_option("--solutions", args->solutions_path, "CSV with <v>_re,<v>_im columns");
  sub->add_option("--seed", args->flags.seed, "Seed of the trace test's random choices")
      ->check(SeedCheck());
  sub->add_option("--threads", args->flags.threads, "Worker threads (0 = all cores)")
      ->check(ThreadCountCheck());
  args->certify.certify = true;
  sub->add_option(
      "--trace-direction", args->certify.direction,
      "Parameters moved by the pencil: comma-separated names, 'all', or 'auto' (probe a few "
      "pencils with short W' searches and use the cheapest)");
  sub->add_option("--trace-form", args->certify.form,
                  "Variable defining the linear form (none: a random form)");
  sub->add_option("--trace-search", args->certify.other_search,
                  "How W' is searched: 'graph' (every point tracked once along each edge of a "
                  "fixed graph of parameter points) or 'loops' (random monodromy loops)")
      ->check(CLI::IsMember({"graph", "loops"}));
  sub->add_option("--trace-stale-loops", args->certify.other_stale_loops,
                  "With --trace-search loops: the search for W' stops after N loops without a "
                  "new point")
      ->check(CLI::PositiveNumber);
  sub->add_option("--trace-at", args->certify.point,
                  "Where the test runs: 'random' (the set moved to a random complex point) or "
                  "'task'")
      ->check(CLI::IsMember({"random", "task"}));
  sub->add_option("--certify-budget", args->certify.budget,
                  "Seconds the trace test may take (0 = no limit); over it, exit 3 with "
                  "status \"budget\"")
      ->check(SecondsCheck());
  sub->add_flag("--quiet", args->quiet, "No progress of the search for the other solutions W'");
  args->flags.quiet = true;
  return [args, sub]() { return sub->parsed() ? RunCertify(*args) : -1; };
}

}  // namespace synth::cli
