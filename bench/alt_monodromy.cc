// Alt's nine-point problem at a random complex instance: monodromy modulo the relabelling and
// Roberts cognate maps, with the loop log, the Schnabel estimate (window 3) at the first loop
// where half of the 1442 classes are known, wall and CPU time, and paths tracked.
//
//   build/bench/alt_monodromy [seed] [threads]
#include "src/estimate/capture_recapture.h"
#include "src/mechanisms/fourbar.h"
#include "src/solver/monodromy.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

int main(int argc, char** argv) {
  using namespace synth;
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const FourBarProblem problem = BuildFourBarProblem(FourBarVariant::kNinePoint);
  RandomStream rng(seed, 11);
  const StartPair pair = MakeFourBarStartPair(FourBarVariant::kNinePoint, rng);
  MonodromyOptions options;
  options.seed = seed;
  options.threads = threads;
  MonodromySolver solver(problem.system, problem.symmetries, options);
  std::vector<LoopCounts> counts;
  bool reported_half = false;
  MonodromyCallbacks callbacks;
  callbacks.on_loop = [&](const LoopRecord& r, const SolutionSet&) {
    counts.push_back({r.started, r.ended, r.recaptured});
    const LoopEstimates e = EstimateLoops(counts, EstimatorOptions{}).back();
    std::printf("loop %2d: started %5lld ended %5lld recaptured %5lld new %5lld failed %3lld known %5lld",
                r.loop, static_cast<long long>(r.started), static_cast<long long>(r.ended),
                static_cast<long long>(r.recaptured), static_cast<long long>(r.new_classes),
                static_cast<long long>(r.failed), static_cast<long long>(r.known_after));
    if (e.schnabel.available) {
      std::printf("  schnabel %.1f [%.1f, %s]", e.schnabel.value, e.schnabel.low,
                  std::isfinite(e.schnabel.high) ? std::to_string(e.schnabel.high).c_str() : "inf");
    }
    std::printf("\n");
    if (!reported_half && 2 * r.known_after >= 1442) {
      reported_half = true;
      std::printf("  first loop with half of the 1442 classes known: Schnabel %.1f, %+.2f%%\n",
                  e.schnabel.value, 100.0 * (e.schnabel.value - 1442) / 1442);
    }
    std::fflush(stdout);
    return true;
  };
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  const MonodromySummary summary = solver.Solve(pair.p, {pair.x}, callbacks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  std::printf("%s\nseed %llu, threads %d: wall %.1f s, cpu %.1f s, paths %lld\n",
              summary.BriefReport().c_str(), static_cast<unsigned long long>(seed), threads, wall,
              cpu, static_cast<long long>(summary.paths_tracked));
  return summary.points == 8652 ? 0 : 1;
}
