// One exit-code rule for a run and for `synth certify` (docs/certificates.md, "Exit codes").
#include "src/cli/monodromy_run.h"
#include "src/cli/run_support.h"

#include <gtest/gtest.h>

namespace synth::cli {
namespace {

// A certificate of `total` points whose test passed for an irreducible family, with the points
// listed in `uncertified` not certified by Krawczyk's method.
CertificationResult PassedWith(int total, const std::vector<int>& uncertified) {
  CertificationResult c;
  c.requested = true;
  c.trace.performed = true;
  c.trace.passed = true;
  c.trace.status = TraceTestStatus::kPassed;
  c.family.shown = true;
  c.krawczyk.total = total;
  c.krawczyk.certificates.resize(static_cast<std::size_t>(total));
  for (SolutionCertificate& s : c.krawczyk.certificates) s.certified = true;
  for (int i : uncertified) {
    c.krawczyk.certificates[static_cast<std::size_t>(i)].certified = false;
    c.krawczyk.certificates[static_cast<std::size_t>(i)].note = "condition 4.0e+15; norm 2.0e+04";
  }
  c.krawczyk.certified = total - static_cast<int>(uncertified.size());
  return c;
}

TEST(CertificationExit, AnUncertifiedPointDoesNotMakeExit3) {
  const CertificationResult c = PassedWith(36, {17});
  EXPECT_EQ(CertificationExitCode(c, 0), kExitOk);
  MonodromySummary summary;
  summary.termination = MonodromyTermination::kStaleLoops;
  // The run's rule is the same function.
  EXPECT_EQ(ExitCodeFor(summary, &c), CertificationExitCode(c, 0));
}

TEST(CertificationExit, IncompleteOrShortIsExit3) {
  CertificationResult failed = PassedWith(36, {});
  failed.trace.passed = false;
  failed.trace.status = TraceTestStatus::kFailed;
  EXPECT_EQ(CertificationExitCode(failed, 0), kExitNotCertified);
  CertificationResult component = PassedWith(36, {});
  component.family.shown = false;
  EXPECT_EQ(CertificationExitCode(component, 0), kExitNotCertified);
  component.family.start_component_declared = true;
  EXPECT_EQ(CertificationExitCode(component, 0), kExitOk);
  EXPECT_EQ(CertificationExitCode(PassedWith(36, {}), 1), kExitNotCertified);
}

TEST(CertificationExit, UncertifiedPointsAreListedAndFlagged) {
  CertificationResult c = PassedWith(5, {1, 3});
  c.trace.performed = false;  // AddCertification writes no trace_loops.csv then
  EXPECT_EQ(UncertifiedPoints(c.krawczyk), (std::vector<int>{1, 3}));
  nlohmann::json summary;
  AddCertification("", c, summary);
  ASSERT_TRUE(summary.contains("uncertified_points"));
  EXPECT_EQ(summary["uncertified_points"], nlohmann::json::array({1, 3}));
  EXPECT_EQ(PointCertifiedColumn(summary, 0), "true");
  EXPECT_EQ(PointCertifiedColumn(summary, 1), "false");
  EXPECT_EQ(PointCertifiedColumn(summary, 3), "false");
  EXPECT_EQ(PointCertifiedColumn(nlohmann::json::object(), 1), "");  // no certificates
  const std::string warning = UncertifiedPointsWarning(c.krawczyk, "in X");
  EXPECT_NE(warning.find("2 of 5 points not certified"), std::string::npos) << warning;
  EXPECT_NE(warning.find("condition 4.0e+15"), std::string::npos) << warning;
  EXPECT_EQ(UncertifiedPointsWarning(PassedWith(5, {}).krawczyk, "in X"), "");
}

}  // namespace
}  // namespace synth::cli
