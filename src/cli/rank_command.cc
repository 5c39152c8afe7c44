// synth rank DIR [--filter EXPR]... [--sort COLUMN]... [--out OUT]: re-filters and re-orders
// the candidates of a finished mechanism run without solving again (src/io/candidate_filter.h).
#include "src/cli/commands.h"
#include "src/cli/run_support.h"
#include "src/io/candidate_filter.h"
#include "src/io/csv.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

namespace synth::cli {
namespace {

namespace fs = std::filesystem;

// The tables of a run keyed by candidate; linkages.csv must be there.
constexpr const char* kCandidateTables[] = {"linkages.csv", "configurations.csv", "fit_errors.csv"};

struct RankArgs {
  std::string directory;
  std::string out;  // default DIRECTORY/ranked
  std::vector<std::string> filters;
  std::vector<std::string> sort;
};

Expected<CandidateSelection> ParseSelection(const RankArgs& args) {
  CandidateSelection selection;
  for (const std::string& text : args.filters) {
    Expected<RowFilter> filter = ParseRowFilter(text);
    if (!filter) return std::unexpected(filter.error());
    selection.filters.push_back(std::move(*filter));
  }
  for (const std::string& text : args.sort) {
    Expected<SortKey> key = ParseSortKey(text);
    if (!key) return std::unexpected(key.error());
    selection.sort.push_back(std::move(*key));
  }
  return selection;
}

Expected<std::vector<CandidateTable>> ReadCandidateTables(const std::string& directory) {
  std::vector<CandidateTable> tables;
  for (const char* name : kCandidateTables) {
    const fs::path path = fs::path(directory) / name;
    if (!fs::exists(path) && !tables.empty()) continue;
    Expected<CsvTable> table = ReadCsvFile(path.string());
    if (!table) return std::unexpected(table.error());
    tables.push_back({name, std::move(*table)});
  }
  return tables;
}

int RunRank(const RankArgs& args) {
  Expected<CandidateSelection> selection = ParseSelection(args);
  Expected<std::vector<CandidateTable>> tables = ReadCandidateTables(args.directory);
  if (!selection || !tables) {
    PrintErrors(!selection ? selection.error() : tables.error());
    return kExitBadInput;
  }
  Expected<CandidateSelectionResult> selected = SelectCandidates(std::move(*tables), *selection);
  if (!selected) {
    PrintErrors(selected.error());
    return kExitBadInput;
  }
  const std::string out =
      args.out.empty() ? (fs::path(args.directory) / "ranked").string() : args.out;
  std::error_code error;
  fs::create_directories(out, error);
  if (error) {
    std::fprintf(stderr, "%s: %s\n", out.c_str(), error.message().c_str());
    return kExitRuntimeFailure;
  }
  for (const CandidateTable& t : selected->tables) {
    if (!WriteOutput(out, t.file_name, FormatCsv(t.table))) return kExitRuntimeFailure;
  }
  std::fprintf(stderr, "%d of %d candidates kept (%d removed); output in %s\n", selected->kept,
               selected->kept + selected->removed, selected->removed, out.c_str());
  return kExitOk;
}

}  // namespace

Command RegisterRank(CLI::App& app) {
  auto args = std::make_shared<RankArgs>();
  CLI::App* sub = app.add_subcommand(
      "rank", "Re-filter and re-order the candidates of a finished run without solving again");
  sub->add_option("DIR", args->directory, "Run directory of synth fourbar/watt1")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--filter", args->filters,
                  "Keep only candidates with COLUMN OP VALUE, OP one of < <= > >= = != "
                  "(e.g. longest_link<100); repeatable")
      ->type_name("EXPR")
      ->check(RowFilterCheck());
  sub->add_option("--sort", args->sort,
                  "Order by COLUMN (ascending) or -COLUMN (descending); repeatable, the first "
                  "is primary; without it the run's ranking is kept")
      ->type_name("COLUMN");
  sub->add_option("--out", args->out, "Output directory (default DIR/ranked)")
      ->check(NonEmptyPathCheck());
  sub->footer(
      "Example:\n  synth rank synth-out/fourbar-five-points --filter 'longest_link<100' "
      "--filter grashof=crank_rocker");
  return [args, sub]() { return sub->parsed() ? RunRank(*args) : -1; };
}

}  // namespace synth::cli
