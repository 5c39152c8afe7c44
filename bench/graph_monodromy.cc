// The main solve of a mechanism problem two ways, modulo its symmetries, at the same random
// complex start pair: MonodromySolver's random loops with their default stopping rule (two
// stale loops, the miss bound), and the graph search of src/solver/graph_search.h, closed and
// then confirmed by one more cycle that must find nothing new. Prints for each the classes
// found, the paths (straight segments) tracked, wall time and their ratios.
//
//   build/bench/graph_monodromy PROBLEM [seed] [threads]
//
// PROBLEM as for mechanism_monodromy (alt, watt1-6, ...). Exit status 0 when both found the
// known count.
#include "bench/mechanism_problems.h"
#include "src/solver/graph_search.h"
#include "src/solver/monodromy.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace synth;
  using Clock = std::chrono::steady_clock;
  const std::string name = argc > 1 ? argv[1] : "alt";
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
  bench::MechanismProblem problem;
  if (!bench::MakeMechanismProblem(name, seed, &problem)) {
    std::fprintf(stderr, "unknown problem '%s'\n", name.c_str());
    return 2;
  }

  MonodromyOptions loop_options;
  loop_options.seed = seed;
  loop_options.threads = threads;
  MonodromySolver solver(problem.system, problem.symmetries, loop_options);
  const auto loops_start = Clock::now();
  const MonodromySummary loops = solver.Solve(problem.start.p, {problem.start.x}, {});
  const double loops_seconds = std::chrono::duration<double>(Clock::now() - loops_start).count();

  GraphSearchOptions graph_options;
  graph_options.seed = seed;
  graph_options.threads = threads;
  graph_options.tracker = loop_options.tracker;
  graph_options.tolerance = loop_options.tolerance;
  graph_options.max_condition = loop_options.max_condition;
  GraphSearch search(problem.system, problem.start.p, graph_options, problem.symmetries);
  int first_closure_classes = -1;
  int last_classes = -1;
  const auto graph_start = Clock::now();
  const GraphSearchSummary graph = search.Run({problem.start.x},
                                              [&](const SolutionSet& set) {
                                                if (first_closure_classes < 0)
                                                  first_closure_classes = set.num_classes();
                                                const bool stale =
                                                    set.num_classes() == last_classes;
                                                last_classes = set.num_classes();
                                                return stale;
                                              },
                                              {});
  const double graph_seconds = std::chrono::duration<double>(Clock::now() - graph_start).count();

  std::printf("problem %s, seed %llu, %d threads, %lld classes %s\n", name.c_str(),
              static_cast<unsigned long long>(seed), threads,
              static_cast<long long>(problem.known_classes),
              problem.count_is_known ? "known" : "estimated");
  std::printf(
      "| search | classes | segments | paths | failures | wall "
      "|\n|---|---:|---:|---:|---:|---:|\n");
  std::printf("| loops (%zu loops, %s) | %d | %lld | %lld | %lld | %.2f s |\n", loops.loops.size(),
              std::string(ToString(loops.termination)).c_str(), loops.classes,
              static_cast<long long>(loops.segments_tracked),
              static_cast<long long>(loops.paths_tracked),
              static_cast<long long>(loops.path_failures), loops_seconds);
  std::printf(
      "| graph (%d cycles, %d closures, %d classes at the first) | %d | %lld | %lld | %lld | %.2f "
      "s |\n",
      graph.cycles, graph.closures, first_closure_classes, search.base_solutions().num_classes(),
      static_cast<long long>(graph.paths), static_cast<long long>(graph.paths),
      static_cast<long long>(graph.failures), graph_seconds);
  std::printf("graph/loops: segments %.2f, wall %.2f\n",
              static_cast<double>(graph.paths) / static_cast<double>(loops.segments_tracked),
              graph_seconds / loops_seconds);
  const bool both = problem.count_is_known && loops.classes == problem.known_classes &&
                    search.base_solutions().num_classes() == problem.known_classes;
  return both ? 0 : 1;
}
