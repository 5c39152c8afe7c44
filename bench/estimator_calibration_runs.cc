// estimator_calibration_runs [--seeds FIRST-LAST] NAME CLASSES DIR [NAME CLASSES DIR ...]
//
// Coverage of the 95% intervals on real monodromy runs: for every problem NAME whose true class
// count CLASSES is known, reads the loop logs DIR/*.csv (loops.csv of one run each, as
// bench/estimator_calibration_runs.sh records them), recomputes every estimate from the loop
// counts exactly as synth does (EstimateLoops, window 3, z = 1.96) and prints one Markdown table
// per problem: for Lincoln–Petersen, Chapman, Schnabel and the likelihood-ratio interval, the
// share of loops whose interval contains CLASSES, by the loop's recaptures R. Loops that started
// with every class known (S = CLASSES) are left out: their intervals are trivially right. Also
// printed per bucket: the median width of the finite intervals relative to CLASSES, so that
// coverage bought by width shows, and for the likelihood ratio a table by the fraction known
// with the share of misses below N. docs/estimator-calibration.md shows the output.
#include "src/estimate/calibration.h"
#include "src/io/run_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace {

constexpr const char* kUsage =
    "usage: estimator_calibration_runs [--seeds FIRST-LAST] NAME CLASSES DIR [NAME CLASSES DIR "
    "...]\n"
    "  --seeds  read only DIR/<seed>.csv for FIRST <= seed <= LAST (default: every DIR/*.csv)\n"
    "  NAME     problem name for the table\n"
    "  CLASSES  its true number of solution classes\n"
    "  DIR      a folder of loop logs (loops.csv of one run each, any name ending .csv)\n";

struct Problem {
  std::string name;
  std::int64_t classes = 0;
  std::vector<synth::SimulatedLoop> loops;  // loops with S < classes, of every run
  // The same loops with the likelihood-ratio interval of the hypergeometric model alone
  // (dispersion 1), to show what the run's dispersion changes.
  std::vector<synth::SimulatedLoop> plain_loops;
  int runs = 0;
  int incomplete_runs = 0;  // runs that ended with fewer than `classes` known
};

// Seeds to read: every DIR/*.csv when `all`, else only DIR/<seed>.csv with first ≤ seed ≤ last.
struct SeedRange {
  bool all = true;
  long long first = 0, last = 0;
  bool Contains(const std::filesystem::path& file) const {
    if (all) return true;
    const std::string stem = file.stem().string();
    long long seed = 0;
    const auto [ptr, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), seed);
    return ec == std::errc() && ptr == stem.data() + stem.size() && first <= seed && seed <= last;
  }
};

// Reads the DIR/*.csv in `seeds` into problem->loops (sorted by file name, so the order is
// stable).
bool ReadRuns(const std::string& dir, const SeedRange& seeds, Problem* problem) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".csv" && seeds.Contains(entry.path())) {
      files.push_back(entry.path());
    }
  }
  if (error) {
    std::fprintf(stderr, "estimator_calibration_runs: %s: %s\n", dir.c_str(),
                 error.message().c_str());
    return false;
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& file : files) {
    synth::Expected<std::vector<synth::LoopCounts>> counts =
        synth::ReadLoopCounts(file.string(), nullptr);
    if (!counts) {
      std::fprintf(stderr, "estimator_calibration_runs: %s: cannot read the loop log\n",
                   file.c_str());
      return false;
    }
    const std::vector<synth::LoopEstimates> estimates =
        synth::EstimateLoops(*counts, synth::EstimatorOptions{});
    const std::vector<synth::LoopEstimates> plain_estimates =
        synth::EstimateLoops(*counts, synth::EstimatorOptions{.scale_by_dispersion = false});
    if (counts->empty() || counts->back().known_after < problem->classes) {
      ++problem->incomplete_runs;
    }
    for (std::size_t k = 0; k < counts->size(); ++k) {
      if ((*counts)[k].started >= problem->classes) continue;
      const synth::SimulatedLoop loop{.run = problem->runs,
                                      .loop = static_cast<int>(k),
                                      .counts = (*counts)[k],
                                      .estimates = estimates[k]};
      problem->loops.push_back(loop);
      synth::SimulatedLoop plain = loop;
      plain.estimates = plain_estimates[k];
      problem->plain_loops.push_back(plain);
    }
    ++problem->runs;
  }
  return true;
}

// "93.4% (812)": the coverage and the number of loops with the estimate available.
std::string Cell(const synth::CoverageCount& count) {
  if (count.available == 0) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.1f%% (%lld)", 100.0 * count.Rate(),
                static_cast<long long>(count.available));
  return buffer;
}

// Median of (high − low)/classes over the finite available intervals of the loops whose R lies
// in [min, max); "—" when there are none, "∞" when most are unbounded.
std::string MedianWidth(const Problem& problem, std::span<const synth::SimulatedLoop> loops,
                        synth::Estimate synth::LoopEstimates::*which, std::int64_t min,
                        std::int64_t max) {
  std::vector<double> widths;
  for (const synth::SimulatedLoop& loop : loops) {
    const std::int64_t r = loop.counts.recaptured;
    const synth::Estimate& e = loop.estimates.*which;
    if (r < min || r >= max || !e.available) continue;
    widths.push_back((e.high - e.low) / static_cast<double>(problem.classes));
  }
  if (widths.empty()) return "—";
  std::sort(widths.begin(), widths.end());
  const double median = widths[widths.size() / 2];
  if (!std::isfinite(median)) return "∞";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", median);
  return buffer;
}

// The likelihood-ratio interval at R ≥ 5 by the fraction known S/N when the loop started: its
// coverage, the share of loops whose interval lay wholly below N, and the mean of R/(S·E/N), the
// recaptures against what a random permutation would give (1 on the ideal model).
void PrintLikelihoodByFractionKnown(const Problem& problem) {
  const double truth = static_cast<double>(problem.classes);
  const double edges[] = {0.0, 0.25, 0.5, 0.75, 0.9, 1.0};
  std::printf("| likelihood ratio, R ≥ 5, S/N | loops | cover | below | mean R / (S·E/N) |\n");
  std::printf("|---|---:|---:|---:|---:|\n");
  for (std::size_t b = 0; b + 1 < std::size(edges); ++b) {
    std::int64_t loops = 0, covered = 0, below = 0;
    double ratio_sum = 0;
    for (const synth::SimulatedLoop& loop : problem.loops) {
      const synth::LoopCounts& c = loop.counts;
      const double fraction = static_cast<double>(c.started) / truth;
      const synth::Estimate& e = loop.estimates.likelihood;
      if (c.recaptured < 5 || fraction < edges[b] || fraction >= edges[b + 1] || !e.available) {
        continue;
      }
      ++loops;
      covered += e.low <= truth && truth <= e.high;
      below += e.high < truth;
      ratio_sum += static_cast<double>(c.recaptured) * truth /
                   (static_cast<double>(c.started) * static_cast<double>(c.ended));
    }
    if (loops == 0) continue;
    const double n = static_cast<double>(loops);
    std::printf("| [%.2f, %.2f) | %lld | %.1f%% | %.1f%% | %.2f |\n", edges[b], edges[b + 1],
                static_cast<long long>(loops), 100.0 * static_cast<double>(covered) / n,
                100.0 * static_cast<double>(below) / n, ratio_sum / n);
  }
  std::printf("\n");
}

// One line per problem: the likelihood-ratio interval's coverage at R ≥ 5 with the run's
// dispersion (what synth reports) and with dispersion 1, against the 93–97% band.
void PrintSummary(std::span<const Problem> problems) {
  const std::int64_t at_least_five[] = {5};
  std::printf("### Likelihood-ratio interval at R ≥ 5, all problems\n\n");
  std::printf(
      "| problem | runs | loops | cover (as reported) | cover (dispersion 1) | in 93–97%% |\n");
  std::printf("|---|---:|---:|---:|---:|---|\n");
  for (const Problem& problem : problems) {
    const double truth = static_cast<double>(problem.classes);
    const synth::CoverageCount reported =
        synth::TabulateCoverage(problem.loops, truth, at_least_five)[0].likelihood;
    const synth::CoverageCount plain =
        synth::TabulateCoverage(problem.plain_loops, truth, at_least_five)[0].likelihood;
    const double rate = reported.Rate();
    std::printf("| %s | %d | %lld | %.1f%% | %.1f%% | %s |\n", problem.name.c_str(), problem.runs,
                static_cast<long long>(reported.available), 100.0 * rate, 100.0 * plain.Rate(),
                reported.available > 0 && rate >= 0.93 && rate <= 0.97 ? "yes" : "no");
  }
  std::printf("\n");
}

void PrintProblem(const Problem& problem) {
  const double truth = static_cast<double>(problem.classes);
  const std::int64_t bucket_edges[] = {0, 5, 20};  // rows [0, 5), [5, 20), [20, ∞)
  const std::int64_t at_least_five[] = {5};
  const std::vector<synth::CoverageRow> rows =
      synth::TabulateCoverage(problem.loops, truth, bucket_edges);
  const synth::CoverageRow five = synth::TabulateCoverage(problem.loops, truth, at_least_five)[0];
  std::printf("### %s (%lld classes): %d runs, %zu loops with S < N", problem.name.c_str(),
              static_cast<long long>(problem.classes), problem.runs, problem.loops.size());
  if (problem.incomplete_runs > 0) {
    std::printf(", %d runs ended short of N", problem.incomplete_runs);
  }
  std::printf("\n\n");
  std::printf(
      "| estimator | R ≥ 20 | R 5–19 | R ≥ 5 | R < 5 | median width / N (R ≥ 20, 5–19) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  struct Column {
    const char* name;
    synth::CoverageCount synth::CoverageRow::*count;
    synth::Estimate synth::LoopEstimates::*estimate;
  };
  const Column columns[] = {
      {"Lincoln–Petersen", &synth::CoverageRow::lincoln_petersen,
       &synth::LoopEstimates::lincoln_petersen},
      {"Chapman", &synth::CoverageRow::chapman, &synth::LoopEstimates::chapman},
      {"Schnabel, window 3", &synth::CoverageRow::schnabel, &synth::LoopEstimates::schnabel},
      {"likelihood ratio", &synth::CoverageRow::likelihood, &synth::LoopEstimates::likelihood},
  };
  auto print_row = [&](const char* name, std::span<const synth::CoverageRow> by_r,
                       const synth::CoverageRow& at_least,
                       std::span<const synth::SimulatedLoop> loops, const Column& c) {
    std::printf("| %s | %s | %s | %s | %s | %s, %s |\n", name, Cell(by_r[2].*c.count).c_str(),
                Cell(by_r[1].*c.count).c_str(), Cell(at_least.*c.count).c_str(),
                Cell(by_r[0].*c.count).c_str(),
                MedianWidth(problem, loops, c.estimate, 20, synth::kNoUpperBound).c_str(),
                MedianWidth(problem, loops, c.estimate, 5, 20).c_str());
  };
  for (const Column& c : columns) print_row(c.name, rows, five, problem.loops, c);
  const std::vector<synth::CoverageRow> plain_rows =
      synth::TabulateCoverage(problem.plain_loops, truth, bucket_edges);
  const synth::CoverageRow plain_five =
      synth::TabulateCoverage(problem.plain_loops, truth, at_least_five)[0];
  print_row("likelihood ratio, dispersion 1", plain_rows, plain_five, problem.plain_loops,
            columns[3]);
  std::printf("\n");
  PrintLikelihoodByFractionKnown(problem);
}

}  // namespace

int main(int argc, char** argv) {
  SeedRange seeds;
  int first_arg = 1;
  if (argc >= 3 && std::string_view(argv[1]) == "--seeds") {
    const std::string_view range = argv[2];
    const std::size_t dash = range.find('-');
    const char* end = range.data() + range.size();
    seeds.all = false;
    bool ok = dash != std::string_view::npos;
    if (ok) {
      const auto [p1, e1] = std::from_chars(range.data(), range.data() + dash, seeds.first);
      const auto [p2, e2] = std::from_chars(range.data() + dash + 1, end, seeds.last);
      ok = e1 == std::errc() && p1 == range.data() + dash && e2 == std::errc() && p2 == end &&
           seeds.first <= seeds.last;
    }
    if (!ok) {
      std::fprintf(stderr, "estimator_calibration_runs: --seeds wants FIRST-LAST, got %s\n",
                   argv[2]);
      return 2;
    }
    first_arg = 3;
  }
  if (argc - first_arg < 3 || (argc - first_arg) % 3 != 0) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::vector<Problem> problems;
  for (int i = first_arg; i + 2 < argc; i += 3) {
    Problem problem;
    problem.name = argv[i];
    const std::string_view classes = argv[i + 1];
    const auto [ptr, ec] =
        std::from_chars(classes.data(), classes.data() + classes.size(), problem.classes);
    if (ec != std::errc() || ptr != classes.data() + classes.size() || problem.classes < 1) {
      std::fprintf(stderr,
                   "estimator_calibration_runs: CLASSES must be a positive integer, got %s\n",
                   argv[i + 1]);
      return 2;
    }
    if (!ReadRuns(argv[i + 2], seeds, &problem)) return 1;
    problems.push_back(std::move(problem));
  }
  std::printf(
      "Cells: share of the loops whose 95%% interval contains the true count, with the number "
      "of loops where the estimate was available in parentheses. Loops that started with every "
      "class known are left out.\n\n");
  for (const Problem& problem : problems) PrintProblem(problem);
  PrintSummary(problems);
  return 0;
}
