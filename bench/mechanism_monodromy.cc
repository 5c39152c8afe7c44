// Monodromy on a mechanism problem at a random complex instance, modulo its symmetries: the
// loop log, the Schnabel estimate (window 3) at the first loop that ended with half of the
// known count found and at the first that ran with half known, each with its Cramér–Rao bound,
// wall and CPU time, and paths tracked.
//
//   build/bench/mechanism_monodromy PROBLEM [seed] [threads] [max_loops] [checkpoint]
//
// PROBLEM: alt (Alt's nine points; 1442 classes of 6), watt1-6 (Watt I, 6 poses, A and B
// given; 5754), watt1-7 (7 poses, A given; classes of 2, about 17,400 estimated in
// docs/watt1-runs.md), watt1-7b (7 poses, B given; 198,614 expected), watt1-8 (8 poses; about
// 840,300 classes of 2, an estimate). Exit status 0 when the known count is reached.
// With a checkpoint path, the state is saved there at every loop end and every 5 minutes
// during a pass, and a later call with the same path resumes from it (max_loops 0 = no limit);
// SIGINT or SIGTERM stops the run after saving.
#include "bench/mechanism_problems.h"
#include "src/estimate/capture_recapture.h"
#include "src/io/checkpoint.h"
#include "src/io/file_util.h"
#include "src/mechanisms/mechanism.h"
#include "src/solver/monodromy.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

namespace {

std::atomic<bool> g_interrupt{false};
extern "C" void OnSignal(int) { g_interrupt.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using namespace synth;
  const std::string name = argc > 1 ? argv[1] : "alt";
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
  bench::MechanismProblem problem;
  if (!bench::MakeMechanismProblem(name, seed, &problem)) {
    std::fprintf(stderr, "unknown problem '%s' (alt, watt1-6, watt1-7, watt1-7b, watt1-8)\n",
                 name.c_str());
    return 2;
  }
  MonodromyOptions options;
  options.seed = seed;
  options.threads = threads;
  if (argc > 4 && std::atoi(argv[4]) > 0) options.max_loops = std::atoi(argv[4]);
  const std::string checkpoint = argc > 5 ? argv[5] : "";
  const std::string fingerprint = name + " seed " + std::to_string(seed);
  MonodromySolver solver(problem.system, problem.symmetries, options);
  const std::int64_t known = problem.known_classes;
  std::vector<LoopCounts> counts;
  std::optional<MonodromyState> resumed;
  if (!checkpoint.empty() && std::filesystem::exists(checkpoint)) {
    std::string stored;
    Expected<MonodromyState> state = ReadCheckpoint(checkpoint, &stored);
    if (!state) {
      std::fprintf(stderr, "%s\n", ToString(state.error()).c_str());
      return 2;
    }
    if (stored != fingerprint) {
      std::fprintf(stderr, "%s is a checkpoint of '%s', not of '%s'\n", checkpoint.c_str(),
                   stored.c_str(), fingerprint.c_str());
      return 2;
    }
    resumed = std::move(*state);
    for (const LoopRecord& r : resumed->loops) counts.push_back({r.started, r.ended, r.recaptured});
    std::printf("resuming %s after loop %zu: %lld classes known, %lld paths tracked\n",
                checkpoint.c_str(), resumed->loops.size(),
                static_cast<long long>(resumed->representatives.size()),
                static_cast<long long>(resumed->paths_tracked));
  }
  bool reported_half = false;         // the first loop that ended with half known
  bool reported_half_marked = false;  // the first loop that ran with half known (its S)
  if (resumed) {
    for (const LoopRecord& r : resumed->loops) {
      reported_half |= 2 * r.known_after >= known;
      reported_half_marked |= 2 * r.started >= known;
    }
  }
  MonodromyCallbacks callbacks;
  callbacks.on_loop = [&](const LoopRecord& r, const SolutionSet&) {
    counts.push_back({r.started, r.ended, r.recaptured});
    const LoopEstimates e = EstimateLoops(counts, EstimatorOptions{}).back();
    std::printf(
        "loop %2d: started %6lld ended %6lld recaptured %6lld new %6lld failed %4lld known "
        "%6lld  %.1f s",
        r.loop, static_cast<long long>(r.started), static_cast<long long>(r.ended),
        static_cast<long long>(r.recaptured), static_cast<long long>(r.new_classes),
        static_cast<long long>(r.failed), static_cast<long long>(r.known_after), r.seconds);
    if (e.schnabel.available) {
      std::printf("  schnabel %.1f [%.1f, %s]", e.schnabel.value, e.schnabel.low,
                  std::isfinite(e.schnabel.high) ? std::to_string(e.schnabel.high).c_str() : "inf");
    }
    std::printf("\n");
    // The estimate at half, in both readings of "the loop where half are known": the first
    // loop that ended with half known, and the first that ran with half known (its marked set
    // S; the paper's "the 10th loop in which only 52% of the solutions are known"). No unbiased
    // estimate from the loops so far can have a smaller standard deviation than the bound.
    auto report = [&](const char* which) {
      const double bound = CramerRaoStandardDeviation(counts, known);
      std::printf(
          "  first loop %s half of the %lld classes known: loop %d, Schnabel %.1f, %+.2f%% "
          "(Cramer-Rao s.d. from loops 1-%d: %.1f, %.2f%%)\n",
          which, static_cast<long long>(known), r.loop, e.schnabel.value,
          100.0 * (e.schnabel.value - static_cast<double>(known)) / static_cast<double>(known),
          r.loop, bound, 100.0 * bound / static_cast<double>(known));
    };
    if (!reported_half && 2 * r.known_after >= known) {
      reported_half = true;
      report("that ended with");
    }
    if (!reported_half_marked && 2 * r.started >= known) {
      reported_half_marked = true;
      report("that ran with");
    }
    std::fflush(stdout);
    // A literature count, once reached, needs no further loops; estimated counts do.
    if (problem.count_is_known && r.known_after >= known) {
      std::printf("  the known count %lld is reached\n", static_cast<long long>(known));
      return false;
    }
    return true;
  };
  auto last_save = std::chrono::steady_clock::now();
  if (!checkpoint.empty()) {
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    callbacks.on_checkpoint = [&](const MonodromyStateView& view) {
      const auto now = std::chrono::steady_clock::now();
      if (view.pending_loop != 0 && now - last_save < std::chrono::minutes(5)) return;
      std::string error;
      if (!WriteCheckpoint(checkpoint, view, fingerprint, &error)) {
        std::fprintf(stderr, "checkpoint not saved: %s\n", error.c_str());
      }
      last_save = std::chrono::steady_clock::now();
    };
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  const MonodromySummary summary =
      resumed ? solver.Resume(*resumed, callbacks, &g_interrupt)
              : solver.Solve(problem.start.p, {problem.start.x}, callbacks, &g_interrupt);
  if (!checkpoint.empty()) {
    std::string error;
    if (!WriteCheckpoint(checkpoint, solver.View(), fingerprint, &error)) {
      std::fprintf(stderr, "checkpoint not saved: %s\n", error.c_str());
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  std::printf("%s\n%s seed %llu, threads %d: wall %.1f s, cpu %.1f s, paths %lld, %.1f paths/s\n",
              summary.BriefReport().c_str(), name.c_str(), static_cast<unsigned long long>(seed),
              threads, wall, cpu, static_cast<long long>(summary.paths_tracked),
              static_cast<double>(summary.paths_tracked) / wall);
  return summary.classes == known ? 0 : 1;
}
