#include "src/solver/trace_certificate.h"

#include "src/core/random.h"
#include "src/solver/start_pair.h"
#include "src/solver/test_systems.h"

#include <gtest/gtest.h>

namespace synth {
namespace {

TraceTestOptions Options(std::uint64_t seed) {
  TraceTestOptions options;
  options.seed = seed;
  options.monodromy.seed = seed;
  options.monodromy.threads = 2;
  return options;
}

TEST(TraceTest, CertifiesTheCompleteDenseQuadraticSet) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(6), 1);
  ASSERT_EQ(solved.solutions.size(), 64u);
  const TraceTestResult result =
      RunTraceTest(solved.system, solved.parameters, solved.solutions, Options(1));
  EXPECT_TRUE(result.performed);
  EXPECT_TRUE(result.passed) << "residual " << result.residual << " " << result.message;
  EXPECT_LT(result.residual, 1e-10);
  EXPECT_GT(result.other_solutions, 0);
  std::printf("dense quadratic n=6: trace residual %.3g, %lld other solutions\n", result.residual,
              static_cast<long long>(result.other_solutions));
}

TEST(TraceTest, FailsWhenAnyOneSolutionIsRemoved) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(6), 2);
  ASSERT_EQ(solved.solutions.size(), 64u);
  RandomStream rng(2, 5);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<VectorXc> missing = solved.solutions;
    const std::size_t removed = static_cast<std::size_t>(rng.Uniform() * missing.size());
    missing.erase(missing.begin() + static_cast<std::ptrdiff_t>(removed));
    const TraceTestResult result =
        RunTraceTest(solved.system, solved.parameters, missing, Options(10 + trial));
    EXPECT_FALSE(result.passed) << "trial " << trial << " residual " << result.residual;
    EXPECT_GT(result.residual, 1e-6) << "trial " << trial;
  }
}

TEST(TraceTest, CertifiesCyclicFiveWithRandomAndOneParameterDirections) {
  const SolvedFamily solved = SolveFamilyByMonodromy(CyclicFamily(5), 3);
  ASSERT_EQ(solved.solutions.size(), 70u);
  const TraceTestResult random =
      RunTraceTest(solved.system, solved.parameters, solved.solutions, Options(3));
  EXPECT_TRUE(random.passed) << "residual " << random.residual << " " << random.message;
  TraceTestOptions one = Options(4);
  one.direction_parameters = {0};
  const TraceTestResult single =
      RunTraceTest(solved.system, solved.parameters, solved.solutions, one);
  EXPECT_TRUE(single.passed) << "residual " << single.residual << " " << single.message;
  EXPECT_EQ(single.direction, "c0");
  EXPECT_EQ(single.form, "random");
  std::printf(
      "cyclic-5: random direction residual %.3g (%lld others); direction c0 residual %.3g (%lld "
      "others)\n",
      random.residual, static_cast<long long>(random.other_solutions), single.residual,
      static_cast<long long>(single.other_solutions));

  std::vector<VectorXc> missing = solved.solutions;
  missing.pop_back();
  EXPECT_FALSE(RunTraceTest(solved.system, solved.parameters, missing, one).passed);
}

// A form on one variable whose value determines a solution, with the trace over that variable
// and λ: a complete set passes with an auxiliary set no larger than a random form's, and a set
// short of any one point fails.
TEST(TraceTest, AFormOnADeterminingVariableCertifiesAndCatchesAMissingPoint) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(5), 5);
  ASSERT_EQ(solved.solutions.size(), 32u);
  TraceTestOptions options = Options(5);
  options.direction_parameters = {0};
  options.form_variables = {0};
  options.form_assumption = "x0 separates the solutions of a dense system";
  const TraceTestResult result =
      RunTraceTest(solved.system, solved.parameters, solved.solutions, options);
  EXPECT_TRUE(result.passed) << "residual " << result.residual << " " << result.message;
  EXPECT_EQ(result.form, solved.system.variables[0]);
  EXPECT_EQ(result.form_assumption, options.form_assumption);
  TraceTestOptions random = Options(5);
  random.direction_parameters = {0};
  const TraceTestResult full =
      RunTraceTest(solved.system, solved.parameters, solved.solutions, random);
  EXPECT_TRUE(full.passed) << full.message << " residual " << full.residual << " bending "
                           << full.bending_residual << " W' " << full.other_solutions;
  EXPECT_LE(result.other_solutions, full.other_solutions);
  std::printf("dense quadratic n=5, direction %s: W' %lld with the form on %s, %lld random\n",
              result.direction.c_str(), static_cast<long long>(result.other_solutions),
              result.form.c_str(), static_cast<long long>(full.other_solutions));
  for (std::size_t removed : {0u, 7u, 31u}) {
    std::vector<VectorXc> missing = solved.solutions;
    missing.erase(missing.begin() + static_cast<std::ptrdiff_t>(removed));
    const TraceTestResult short_set =
        RunTraceTest(solved.system, solved.parameters, missing, options);
    EXPECT_FALSE(short_set.passed) << "removed " << removed << " residual " << short_set.residual;
  }
}

// x_i^2 = p_i: x0 does not determine a solution (x1 = ±√p1 share it). Declared anyway, the
// test must not pass: the points that share (x0, λ) are counted and fail it.
TEST(TraceTest, AFormWhoseVariablesDoNotSeparateTheSolutionsFails) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DecoupledSquaresFamily(2), 6);
  ASSERT_EQ(solved.solutions.size(), 4u);
  TraceTestOptions options = Options(6);
  options.form_variables = {0};
  options.form_assumption = "wrongly declared";
  const TraceTestResult result =
      RunTraceTest(solved.system, solved.parameters, solved.solutions, options);
  EXPECT_FALSE(result.passed);
  EXPECT_NE(result.message.find("share the form's variables"), std::string::npos) << result.message;
}

// A W′ search that stops after a single loop without a new point (no bound on the odds) often
// stops short on a small set; the further look after a failing verdict finds the rest, so a
// complete set passes for every seed, and some seed needed the look.
TEST(TraceTest, LooksFurtherForTheOtherSolutionsBeforeFailingACompleteSet) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(4), 5);
  ASSERT_EQ(solved.solutions.size(), 16u);
  int looked = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    TraceTestOptions options = Options(seed);
    options.other_search = OtherSearch::kLoops;
    options.monodromy.stale_loops = 1;
    options.monodromy.stale_miss_bound = 0;
    options.other_extra_looks = 4;
    // Without the early stop on a pass, so that a short W' search must fail and look again,
    // and without the seeds from W, which give a W' this small at once.
    options.stop_recapture = 0;
    options.seed_from_solutions = false;
    const TraceTestResult result =
        RunTraceTest(solved.system, solved.parameters, solved.solutions, options);
    EXPECT_TRUE(result.passed) << "seed " << seed << " residual " << result.residual << " "
                               << result.message;
    EXPECT_EQ(result.other_solutions, 32) << "seed " << seed;
    looked += result.other_extra_looks > 0 ? 1 : 0;
  }
  EXPECT_GT(looked, 0);
}

TEST(TraceTest, InvalidOptionsAreReportedNotRun) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(3), 1);
  TraceTestOptions options = Options(1);
  options.graph_max_cycles = 1;  // below graph_cycles
  const TraceTestResult result =
      RunTraceTest(solved.system, solved.parameters, solved.solutions, options);
  EXPECT_FALSE(result.performed);
  EXPECT_FALSE(result.passed);
  EXPECT_NE(result.message.find("graph_max_cycles"), std::string::npos) << result.message;
}

// The graph search and the loop search are two independent ways to W′: on complete sets both
// pass with the same #W′, and on a set missing one point both fail.
TEST(TraceTest, TheGraphAndTheLoopSearchFindTheSameOtherSolutions) {
  for (const PolynomialSystem& system : {DenseQuadraticFamily(5), KatsuraFamily(5)}) {
    const SolvedFamily solved = SolveFamilyByMonodromy(system, 3);
    ASSERT_EQ(solved.solutions.size(), 32u);
    std::vector<VectorXc> short_set(solved.solutions.begin() + 1, solved.solutions.end());
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      std::int64_t other[2] = {0, 0};
      for (OtherSearch search : {OtherSearch::kGraph, OtherSearch::kLoops}) {
        TraceTestOptions options = Options(seed);
        options.other_search = search;
        const TraceTestResult complete =
            RunTraceTest(solved.system, solved.parameters, solved.solutions, options);
        EXPECT_TRUE(complete.passed) << "seed " << seed << " " << complete.message;
        other[search == OtherSearch::kGraph ? 0 : 1] = complete.other_solutions;
        EXPECT_EQ(complete.other_graph.nodes > 0, search == OtherSearch::kGraph);
        const TraceTestResult missing =
            RunTraceTest(solved.system, solved.parameters, short_set, options);
        EXPECT_FALSE(missing.passed) << "seed " << seed;
        EXPECT_EQ(missing.status, TraceTestStatus::kFailed) << "seed " << seed;
        if (search == OtherSearch::kGraph) {
          // The short W failed every closure; cycles were added until enough found nothing.
          EXPECT_GE(missing.other_extra_looks, 1) << "seed " << seed;
          EXPECT_EQ(missing.other_graph.cycles, options.graph_cycles + missing.other_extra_looks);
          EXPECT_EQ(missing.other_graph.closures, missing.other_extra_looks + 1);
          EXPECT_LT(missing.other_graph.cycles, options.graph_max_cycles);
        }
      }
      EXPECT_EQ(other[0], other[1]) << "seed " << seed;
      EXPECT_GT(other[0], 0);
    }
  }
}

}  // namespace
}  // namespace synth
