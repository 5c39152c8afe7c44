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
// classes at p1). Paths that fail a check are re-tracked with stricter step control
// (TrackerOptions::Stricter) along the same route. When some still fail, every start is
// tracked again along a detour p0 → q → p1 through a random complex point q near the segment's
// middle (a segment that passes close to a parameter where a solution goes to infinity makes
// one path fail; a detour avoids it), up to `detours` times. One attempt uses one route for
// all paths: two routes differ by a monodromy loop, which permutes the endpoints, so mixing
// routes could send two starts to one solution. Paths are independent and the verdict is
// formed in start order, so the result does not depend on the thread count.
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
  // Endpoints with a larger Jacobian condition estimate count as singular.
  double max_condition = 1e10;
  // Relative radius for identifying two endpoints (as MonodromyOptions::tolerance).
  double tolerance = 1e-8;
  // Re-track failed, singular or coinciding paths with TrackerOptions::Stricter() along the
  // same route, and when some still fail track everything along up to `detours` detours.
  bool retrack = true;
  int detours = 3;
  // Seed of the detour points and of the solution set's random projection.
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
  std::string message;         // why it failed (empty on success)
  std::int64_t paths = 0;      // starts tracked
  std::int64_t failed = 0;     // paths that did not end in a regular solution (after re-tracking)
  std::int64_t singular = 0;   // of those: endpoints with condition ≥ max_condition
  std::int64_t coincident = 0; // endpoints equal to an earlier one (modulo the symmetries)
  std::int64_t retracked = 0;  // paths tracked again (stricter options or detours), summed
  int detours = 0;             // detour routes taken
  std::int64_t points = 0;     // points of the endpoints' orbit closure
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

}  // namespace synth
