#include "src/solver/graph_search.h"

#include "src/core/random.h"
#include "src/solver/evaluator.h"
#include "src/solver/expression.h"
#include "src/solver/solution_set.h"
#include "src/solver/start_pair.h"
#include "src/solver/test_systems.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace synth {
namespace {

StartPair StartOf(const PolynomialSystem& system, std::uint64_t seed) {
  const Evaluator evaluator(system);
  RandomStream rng(seed, 99);
  StartPair pair;
  std::string why;
  EXPECT_TRUE(MakeAffineStartPair(system, evaluator, rng, &pair, &why)) << why;
  return pair;
}

TEST(GraphSearch, FindsEverySolutionAndTheFirstClosureHoldsThemForLargeGroups) {
  struct Family {
    const char* name;
    PolynomialSystem system;
    int count;
    // Measured: two cycles of Katsura-6's graph leave 54 or 56 of its 64 solutions for
    // some seeds, so more cycles are needed there.
    bool first_closure_complete;
  };
  const std::vector<Family> families = {{"dense quadratics 6", DenseQuadraticFamily(6), 64, true},
                                        {"katsura 6", KatsuraFamily(6), 64, false},
                                        {"cyclic 5", CyclicFamily(5), 70, true}};
  for (const Family& family : families) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const StartPair pair = StartOf(family.system, seed);
      GraphSearchOptions options;
      options.seed = seed;
      options.threads = 2;
      options.max_cycles = 20;
      GraphSearch search(family.system, pair.p, options);
      std::vector<int> closures;
      const GraphSearchSummary summary = search.Run({pair.x},
                                                    [&](const SolutionSet& set) {
                                                      closures.push_back(set.num_points());
                                                      return set.num_points() == family.count;
                                                    },
                                                    {});
      EXPECT_EQ(summary.end, GraphSearchEnd::kAccepted) << family.name << " seed " << seed;
      EXPECT_EQ(summary.known_at_base, family.count) << family.name << " seed " << seed;
      ASSERT_FALSE(closures.empty());
      EXPECT_EQ(summary.closures, static_cast<int>(closures.size()));
      EXPECT_EQ(summary.cycles, 1 + summary.closures);
      EXPECT_EQ(summary.nodes, summary.cycles + 2);
      EXPECT_LT(WorstResidual(family.system, search.base_solutions(), pair.p), 1e-10);
      // At least one path per point per edge (2·cycles + 1 edges) but the base's own.
      EXPECT_GE(summary.paths, 2 * summary.cycles * family.count);
      if (family.first_closure_complete) {
        EXPECT_EQ(closures[0], family.count) << family.name << " seed " << seed;
        // One path per point per edge (5 edges), and a few more: pairs tracked from both
        // ends because neither end's path had been merged yet, failed paths, re-tracks.
        EXPECT_LE(summary.paths, 6 * family.count) << family.name << " seed " << seed;
      }
    }
  }
}

TEST(GraphSearch, WorksOnClassesModuloASymmetry) {
  // Only even monomials, every coefficient a parameter: x ↦ −x maps solutions to solutions,
  // 16 points in 8 classes of 2. The search tracks one representative per class.
  const PolynomialSystem system = EvenQuadraticFamily(4);
  const SymmetryMap negate = NegationSymmetry(system);
  const StartPair pair = StartOf(system, 5);
  GraphSearchOptions options;
  options.seed = 5;
  options.threads = 2;
  GraphSearch search(system, pair.p, options, {negate});
  const GraphSearchSummary summary =
      search.Run({pair.x}, [](const SolutionSet& set) { return set.num_points() == 16; }, {});
  EXPECT_EQ(summary.end, GraphSearchEnd::kAccepted);
  EXPECT_EQ(search.base_solutions().num_points(), 16);
  EXPECT_EQ(search.base_solutions().num_classes(), 8);
  EXPECT_EQ(summary.known_at_base, 16);
  // One path per class and edge: at most 8 per edge and a few re-tracks.
  EXPECT_LE(summary.paths, 8 * (2 * summary.cycles + 1) + summary.jumps + summary.failures);
  EXPECT_LT(WorstResidual(system, search.base_solutions(), pair.p), 1e-10);
}

TEST(GraphSearch, ResultsDependOnTheSeedAloneNotOnThreads) {
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = StartOf(system, 5);
  std::vector<std::vector<VectorXc>> runs;
  for (int threads : {1, 2, 3}) {
    GraphSearchOptions options;
    options.seed = 5;
    options.threads = threads;
    options.chunk = 16;  // many chunks, so that merge order matters
    GraphSearch search(system, pair.p, options);
    search.Run({pair.x}, [](const SolutionSet&) { return true; }, {});
    std::vector<VectorXc> points;
    for (int i = 0; i < search.base_solutions().num_points(); ++i) {
      points.push_back(search.base_solutions().point(i));
    }
    runs.push_back(points);
  }
  ASSERT_EQ(runs[0].size(), 64u);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t i = 0; i < runs[0].size(); ++i) EXPECT_EQ(runs[r][i], runs[0][i]);
  }
}

TEST(GraphSearch, ARejectedClosureGrowsTheGraphUntilTheSetIsComplete) {
  // (Z/2)³: a loop flips each sign or not, so the group of two loops is often intransitive and
  // the first closure short; each rejected closure adds a cycle.
  const PolynomialSystem system = DecoupledSquaresFamily(3);
  int short_first_closures = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const StartPair pair = StartOf(system, seed);
    GraphSearchOptions options;
    options.seed = seed;
    options.threads = 1;
    options.max_cycles = 40;
    GraphSearch search(system, pair.p, options);
    int closures = 0;
    const GraphSearchSummary summary = search.Run({pair.x},
                                                  [&](const SolutionSet& set) {
                                                    if (++closures == 1 && set.num_points() < 8)
                                                      ++short_first_closures;
                                                    return set.num_points() == 8;
                                                  },
                                                  {});
    EXPECT_EQ(summary.end, GraphSearchEnd::kAccepted) << "seed " << seed;
    EXPECT_EQ(summary.known_at_base, 8) << "seed " << seed;
    EXPECT_EQ(summary.closures, closures);
    EXPECT_EQ(summary.cycles, 2 + closures - 1);
  }
  // The test is about the growth: some seeds must need it.
  EXPECT_GT(short_first_closures, 0);
}

TEST(GraphSearch, EndsAtMaxCyclesOnTheTimeLimitAndWithoutAStart) {
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = StartOf(system, 2);
  GraphSearchOptions options;
  options.threads = 1;
  options.max_cycles = 3;
  {
    GraphSearch search(system, pair.p, options);
    const GraphSearchSummary summary =
        search.Run({pair.x}, [](const SolutionSet&) { return false; }, {});
    EXPECT_EQ(summary.end, GraphSearchEnd::kMaxCycles);
    EXPECT_EQ(summary.cycles, 3);
    EXPECT_EQ(summary.closures, 2);
  }
  {
    options.time_limit_seconds = 1e-9;
    options.chunk = 1;
    GraphSearch search(system, pair.p, options);
    const GraphSearchSummary summary =
        search.Run({pair.x}, [](const SolutionSet&) { return true; }, {});
    EXPECT_EQ(summary.end, GraphSearchEnd::kTimeLimit);
    EXPECT_LT(summary.known_at_base, 64);
  }
  {
    GraphSearch search(system, pair.p, GraphSearchOptions());
    const GraphSearchSummary summary = search.Run({}, [](const SolutionSet&) { return true; }, {});
    EXPECT_EQ(summary.end, GraphSearchEnd::kNoStart);
  }
  std::string why;
  GraphSearchOptions bad;
  bad.max_cycles = 1;
  EXPECT_FALSE(bad.Validate(&why));
  EXPECT_NE(why.find("max_cycles"), std::string::npos);
}

}  // namespace
}  // namespace synth
