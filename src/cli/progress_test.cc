#include "src/cli/progress.h"

#include <gtest/gtest.h>

#include <cmath>

namespace synth::cli {
namespace {

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(FormatDuration(0), "0s");
  EXPECT_EQ(FormatDuration(42.4), "42s");
  EXPECT_EQ(FormatDuration(65), "1m05s");
  EXPECT_EQ(FormatDuration(3 * 3600 + 125), "3h02m");
  EXPECT_EQ(FormatDuration(std::nan("")), "?");
  EXPECT_EQ(FormatDuration(-1), "?");
}

TEST(Progress, TheEtaOfAFinishedCountIsItsStaleLoops) {
  // All 1000 classes known, 2 stale loops of 1000 paths left at 100 paths/s: 20 s, plus the
  // 300 paths left in the loop in flight.
  EXPECT_DOUBLE_EQ(RemainingMonodromySeconds({.known = 1000,
                                              .estimate = 1000,
                                              .paths_left_in_loop = 300,
                                              .stale_loops = 2,
                                              .stale_min_paths = 0,
                                              .paths_per_second = 100}),
                   23);
  // The stale floor of paths counts when it is larger than the stale loops.
  EXPECT_DOUBLE_EQ(RemainingMonodromySeconds({.known = 10,
                                              .estimate = 10,
                                              .paths_left_in_loop = 0,
                                              .stale_loops = 2,
                                              .stale_min_paths = 256,
                                              .paths_per_second = 64}),
                   4);
}

TEST(Progress, TheEtaGrowsWithWhatIsMissing) {
  const auto eta = [](std::int64_t known) {
    return RemainingMonodromySeconds({.known = known,
                                      .estimate = 8652,
                                      .paths_left_in_loop = 0,
                                      .stale_loops = 2,
                                      .stale_min_paths = 256,
                                      .paths_per_second = 1000});
  };
  // Half known: at least one loop of 4326 paths more than when all is known; and never less
  // than the two closing loops of 8652 paths (17.3 s).
  EXPECT_GE(eta(8652), 17.3);
  EXPECT_GT(eta(4326), eta(8652) + 4.3);
  EXPECT_GT(eta(100), eta(4326));
  // Nothing to go on: no ETA.
  EXPECT_TRUE(std::isnan(RemainingMonodromySeconds({.known = 5, .estimate = std::nan("")})));
  EXPECT_TRUE(
      std::isnan(RemainingMonodromySeconds({.known = 5, .estimate = 10, .paths_per_second = 0})));
}

TEST(Progress, IntervalsAreClippedAtTheKnownCount) {
  Estimate chapman{.available = true, .value = 4095, .low = -1493, .high = 9683};
  EXPECT_EQ(FormatEstimate(chapman, 1442), "4095 [1442, 9683]");
  Estimate low_value{.available = true, .value = 900, .low = 100, .high = 1500};
  EXPECT_EQ(FormatEstimate(low_value, 1442), "1442 [1442, 1500]");
  Estimate unbounded{.available = true, .value = 2000, .low = 10, .high = INFINITY};
  EXPECT_EQ(FormatEstimate(unbounded, 1442), "2000 [1442, inf]");
  EXPECT_EQ(FormatEstimate(Estimate{}, 5), "n/a");
}

TEST(Progress, TheStatusLineHasElapsedPathsAndEta) {
  ProgressStatus status;
  status.elapsed_seconds = 65;
  status.loop = 12;
  status.paths_done = 340;
  status.paths_total = 1442;
  status.known = 1442;
  status.orbit_size = 6;
  status.estimate = {.available = true, .value = 1450, .low = -3, .high = 1467};
  status.paths_per_second = 850;
  status.failures = 3;
  status.eta_seconds = 35;
  EXPECT_EQ(FormatProgressStatus(status),
            "[1m05s] loop 12: 340/1442 paths (24%), known 1442 classes (8652 points), estimate "
            "1450 [1442, 1467], 850 paths/s, 3 failures, ETA 35s");
  status.retracks_done = 7;
  status.retracks_total = 40;
  EXPECT_NE(FormatProgressStatus(status).find("(8652 points) (re-tracking 7/40 paths that met)"),
            std::string::npos)
      << FormatProgressStatus(status);
  status.retracks_total = 0;
  status.orbit_size = 1;
  status.estimate = {};
  status.eta_seconds = std::nan("");
  EXPECT_EQ(FormatProgressStatus(status),
            "[1m05s] loop 12: 340/1442 paths (24%), known 1442, estimate n/a, 850 paths/s, 3 "
            "failures, ETA ?");
}

}  // namespace
}  // namespace synth::cli
