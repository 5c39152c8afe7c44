// A parameter homotopy (Morgan & Sommese 1989, "Coefficient-parameter polynomial
// continuation"): a complete set of solutions of F(x; p0) = 0, one representative per class,
// is tracked along the straight segment p(s) = (1 − s)·p0 + s·p1 to F(x; p1) = 0. For generic
// complex p0 (the warm start's cache point) the segment misses the discriminant with
// probability one, so every path reaches a distinct regular solution at p1 and the endpoints
// are again a complete set.
//
// The run checks what a complete set needs: every path succeeded, every endpoint has a
// Jacobian condition estimate below max_condition, and no two endpoints are one solution
// modulo the symmetry maps (which commute with the homotopy, so the endpoints' orbits are the
// classes at p1). Paths that fail a check get second tries, in start order:
//  * the segment again with stricter step control (TrackerOptions::Stricter);
//  * the other points of the start's orbit: they end in the same class, and one of them may
//    be well conditioned where the representative's endpoint is not (the cognate labellings
//    of a linkage differ in size);
//  * detours in the complex line p(t) = p0 + t·(p1 − p0) (the segment is t in [0, 1]): a path
//    that stopped at s takes a bump 0 → s − δ → s ± iδ → s + δ → 1 around that place. The
//    side away from the branch point that stopped it is homotopic to the segment and gives the
//    segment's endpoint; the other side gives the nearly meeting path's endpoint, which is
//    already known. A path whose endpoint coincided with another takes a triangle
//    0 → 1/2 ± ih → 1.
// An endpoint is taken when it is regular and not yet known. The verdict checks that the
// endpoints are distinct regular solutions, so n classes at p1 are the whole fibre whatever
// routes were taken. Paths are independent and second tries go in start order, so the result
// does not depend on the thread count.
#pragma once

#include "src/core/types.h"
#include "src/solver/solution_set.h"
#include "src/solver/system.h"
#include "src/solver/tracker.h"

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

struct ParameterHomotopyOptions {
  // Worker threads; 0 means all hardware threads.
  int threads = 0;
  // Endpoints with a larger Jacobian condition estimate count as singular (the cap of
  // MonodromyOptions).
  double max_condition = 1e12;
  // Relative radius for identifying two endpoints (as MonodromyOptions::tolerance).
  double tolerance = 1e-8;
  // Give failed, singular or coinciding paths the second tries above; `detours` bumps (δ =
  // 0.002, 0.01, 0.05 on either side) or triangles (h = 0.05, 0.2, 0.5) each, at most 6.
  bool retrack = true;
  int detours = 6;
  // Seed of the solution sets' random projection (it does not change the result).
  std::uint64_t seed = 1;
  TrackerOptions tracker;

  bool Validate(std::string* why) const;
};

enum class ParameterHomotopyTermination {
  kNotRun,
  kSuccess,      // every endpoint is a distinct regular solution
  kFailed,       // some path failed, ended singular, or two endpoints coincide
  kInterrupted,  // the interrupt flag was raised
};

std::string_view ToString(ParameterHomotopyTermination termination);

struct ParameterHomotopySummary {
  ParameterHomotopyTermination termination = ParameterHomotopyTermination::kNotRun;
  std::string message;          // why it failed (empty on success)
  std::int64_t paths = 0;       // starts tracked
  std::int64_t failed = 0;      // paths that did not end in a regular solution (after re-tracking)
  std::int64_t singular = 0;    // of those: endpoints with condition ≥ max_condition
  std::int64_t coincident = 0;  // endpoints equal to an earlier one (modulo the symmetries)
  std::int64_t retracked = 0;   // paths tracked again with stricter options
  std::int64_t detours = 0;     // orbit-member and detour paths tracked
  std::int64_t points = 0;      // points of the endpoints' orbit closure
  int threads = 0;
  double wall_seconds = 0;

  bool succeeded() const { return termination == ParameterHomotopyTermination::kSuccess; }
  std::string BriefReport() const;
};

struct ParameterHomotopyResult {
  ParameterHomotopySummary summary;
  // Endpoint of each start, in start order (where the path stopped when it failed).
  std::vector<PathResult> paths;
  // The endpoints as a solution set at p1 (one class per start), when the run succeeded.
  std::optional<SolutionSet> solutions;
};

// Tracks every start (a solution at p0) to p1 and checks the endpoints (see above).
ParameterHomotopyResult TrackParameterHomotopy(const PolynomialSystem& system,
                                               const std::vector<SymmetryMap>& symmetries,
                                               const std::vector<VectorXc>& starts,
                                               const VectorXc& p0, const VectorXc& p1,
                                               const ParameterHomotopyOptions& options,
                                               const std::atomic<bool>* interrupt = nullptr);

// `set` (solutions at `from`) moved to `to` by a parameter homotopy of its class
// representatives. `set_there` holds the endpoints when every one is a distinct regular
// solution and their orbits hold all of the set's points; otherwise `failure` says why (a set
// that lost or merged points is no set of the same problem at `to`).
struct MovedSet {
  ParameterHomotopySummary summary;
  std::optional<SolutionSet> set_there;
  std::string failure;
};
MovedSet MoveSolutionSet(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                         const SolutionSet& set, const VectorXc& from, const VectorXc& to,
                         const ParameterHomotopyOptions& options,
                         const std::atomic<bool>* interrupt = nullptr);

}  // namespace synth
