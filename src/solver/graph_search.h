// Closure of a solution set under the monodromy of a fixed graph of parameter points, the
// design of Duff, Hill, Jensen, Lee, Leykin & Sommese 2019 ("Solving polynomial systems via
// homotopy continuation and monodromy", IMA J. Numer. Anal. 39): every node of the graph is a
// parameter point with its own set of known solutions, and every solution known at a node is
// tracked once along every edge at that node. A path from node a to node b pairs a point of
// a with one of b, and the same straight segment tracked back pairs them again, so each edge
// costs one path per pairing. When no pair is left untracked the sets are closed under the
// monodromy group of the graph's cycles: with c independent cycles, c random permutations.
//
// MonodromySolver walks a fresh random triangle per loop and tracks every known class around
// it; that is what its capture–recapture estimates need, and it pays for it near the end,
// when whole loops are walked to find the last few classes. Where no estimate is needed (the
// trace test's search for W′, which the test itself decides), the graph costs one path per
// point per edge: 5 edges for 2 cycles.
//
// The graph: the base (node 0), a hub (node 1), the edge base–hub, and for each of the first
// cycles a node joined to both; a cycle added later joins its node to the base and to the
// node before it. Closed sets
// that the caller rejects get one more cycle (a new node), up to max_cycles. Runs are a function of
// the seed: paths run in parallel in chunks, and results are merged in task order.
#pragma once

#include "src/core/types.h"
#include "src/solver/solution_set.h"
#include "src/solver/system.h"
#include "src/solver/tracker.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace synth {

struct GraphSearchOptions {
  int threads = 0;  // 0 = all hardware threads
  TrackerOptions tracker;
  // Relative radius for identifying two solutions (as MonodromyOptions::tolerance).
  double tolerance = 1e-8;
  // Endpoints with a larger Jacobian condition estimate are rejected as singular.
  double max_condition = 1e12;
  // Node points are |base_i|·(complex normal), |base_i| floored at this fraction of the
  // root-mean-square of the base (MonodromyOptions::loop_scale_floor).
  double loop_scale_floor = 0.1;
  std::uint64_t seed = 1;
  int cycles = 2;                 // independent cycles of the first graph
  int max_cycles = 6;             // cycles the graph may grow to when a closed set is rejected
  int chunk = 4096;               // paths between progress calls and budget checks
  double time_limit_seconds = 0;  // 0 = none

  // False, with the name of the first bad field in *why, when an option is out of range.
  // GraphSearch requires valid options (a broken precondition stops the program).
  bool Validate(std::string* why) const;
};

enum class GraphSearchEnd {
  kAccepted,     // the caller accepted a closed set
  kMaxCycles,    // closed at max_cycles and rejected
  kTimeLimit,    // time_limit_seconds ran out
  kInterrupted,  // the interrupt flag was raised
  kNoStart,      // no start solution
};
const char* ToString(GraphSearchEnd end);

struct GraphSearchProgress {
  int chunk = 0;  // 1-based, over the whole search
  int cycles = 0;
  std::int64_t known_at_base = 0;
  std::int64_t new_at_base = 0;  // in this chunk
  std::int64_t paths = 0;        // in this chunk
  std::int64_t failed = 0;       // in this chunk
  std::int64_t pending = 0;      // pairs left untracked after this chunk (known so far)
  double seconds = 0;            // since the search started
};

struct GraphSearchSummary {
  GraphSearchEnd end = GraphSearchEnd::kNoStart;
  int cycles = 0;
  int nodes = 0;
  int closures = 0;  // times the sets were closed (and shown to the caller)
  std::int64_t known_at_base = 0;
  std::int64_t paths = 0;     // straight segments tracked, re-tracks included
  std::int64_t failures = 0;  // paths that failed, or whose ends collided after a re-track
  std::int64_t jumps = 0;     // two points of one node paired with one point along one edge
  std::vector<GraphSearchProgress> chunks;
  double wall_seconds = 0;
};

class GraphSearch {
 public:
  // With symmetries (maps x ↦ σ(x) on the solutions, as MonodromySolver takes them), the
  // search works on classes: it tracks one representative per class, and a path pairs the
  // classes of its ends (monodromy commutes with the symmetries).
  GraphSearch(const PolynomialSystem& system, const VectorXc& base, GraphSearchOptions options,
              std::vector<SymmetryMap> symmetries = {});
  ~GraphSearch();

  // Tracks from the starts (solutions at the base) until accept(base set) returns true at a
  // closure, the graph reaches max_cycles, time runs out or *interrupt is raised (checked
  // between chunks). on_progress (may be empty) is called after every chunk.
  GraphSearchSummary Run(const std::vector<VectorXc>& starts,
                         const std::function<bool(const SolutionSet&)>& accept,
                         const std::function<void(const GraphSearchProgress&)>& on_progress,
                         const std::atomic<bool>* interrupt = nullptr);

  // The solutions known at the base, in the order found (only ever appended to).
  const SolutionSet& base_solutions() const;

 private:
  struct Node;
  struct Edge;
  void AddNode();
  void AddEdge(int a, int b);
  void AddCycle();

  PolynomialSystem system_;
  std::vector<SymmetryMap> symmetries_;
  VectorXc base_;
  GraphSearchOptions options_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<Edge> edges_;
};

}  // namespace synth
