#include "src/solver/graph_search.h"

#include "src/core/check.h"
#include "src/core/parallel_for.h"
#include "src/core/random.h"
#include "src/core/stopwatch.h"
#include "src/solver/evaluator.h"
#include "src/solver/monodromy.h"
#include "src/solver/solution_set.h"

#include <algorithm>
#include <chrono>
#include <string>

namespace synth {
namespace {

using Clock = SteadyClock;

// pair values other than a point index.
constexpr int kUntracked = -1;
constexpr int kFailed = -2;

struct Task {
  int edge = 0;
  bool from_a = true;  // from the edge's node a to b, else b to a
  int point = 0;
};

}  // namespace

struct GraphSearch::Node {
  VectorXc p;
  std::unique_ptr<SolutionSet> set;
};

// pair_a[i]: the point of b that point i of a is paired with along this edge (or kUntracked,
// kFailed); pair_b likewise.
struct GraphSearch::Edge {
  int a = 0;
  int b = 0;
  std::vector<int> pair_a;
  std::vector<int> pair_b;
};

const char* ToString(GraphSearchEnd end) {
  switch (end) {
    case GraphSearchEnd::kAccepted:
      return "accepted";
    case GraphSearchEnd::kMaxCycles:
      return "max_cycles";
    case GraphSearchEnd::kTimeLimit:
      return "time_limit";
    case GraphSearchEnd::kInterrupted:
      return "interrupted";
    case GraphSearchEnd::kNoStart:
      return "no_start";
  }
  return "unknown";
}

bool GraphSearchOptions::Validate(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (threads < 0) return fail("threads must be >= 0");
  if (!(tolerance > 0 && tolerance < 1)) return fail("tolerance must be in (0, 1)");
  if (!(max_condition > 1)) return fail("max_condition must be > 1");
  if (!(loop_scale_floor >= 0)) return fail("loop_scale_floor must be >= 0");
  if (cycles < 1) return fail("cycles must be >= 1");
  if (max_cycles < cycles) return fail("max_cycles must be >= cycles");
  if (chunk < 1) return fail("chunk must be >= 1");
  if (!(time_limit_seconds >= 0)) return fail("time_limit_seconds must be >= 0");
  return true;
}

GraphSearch::GraphSearch(const PolynomialSystem& system, const VectorXc& base,
                         GraphSearchOptions options, std::vector<SymmetryMap> symmetries)
    : system_(system),
      symmetries_(std::move(symmetries)),
      base_(base),
      options_(std::move(options)) {
  std::string why;
  SYNTH_CHECK(options_.Validate(&why), "GraphSearch", "invalid options: " + why);
  options_.tracker.max_condition = options_.max_condition;
  AddNode();  // the base
  AddNode();  // the hub
  AddEdge(0, 1);
  for (int c = 0; c < options_.cycles; ++c) AddCycle();
}

GraphSearch::~GraphSearch() = default;

const SolutionSet& GraphSearch::base_solutions() const { return *nodes_.front()->set; }

void GraphSearch::AddNode() {
  auto node = std::make_unique<Node>();
  const std::size_t index = nodes_.size();
  if (index == 0) {
    node->p = base_;
  } else {
    RandomStream rng(options_.seed, 2000 + index);
    const Eigen::VectorXd scales = RandomPointScales(base_, options_.loop_scale_floor);
    node->p.resize(scales.size());
    for (Eigen::Index i = 0; i < scales.size(); ++i) node->p[i] = scales[i] * rng.ComplexNormal();
  }
  node->set = std::make_unique<SolutionSet>(system_, symmetries_, options_.tolerance,
                                            options_.seed + index);
  nodes_.push_back(std::move(node));
}

void GraphSearch::AddEdge(int a, int b) {
  Edge edge;
  edge.a = a;
  edge.b = b;
  edges_.push_back(std::move(edge));
}

// The first options_.cycles nodes are joined to the base and the hub (node 1); a node added
// after a rejected closure closes the triangle base, previous node, new node instead. Cycles
// that all passed through the hub would all share the edge base–hub, and where that edge's
// geometry makes a branch point hard to wind around (a sign of x² = p whose base and hub
// values have nearly the same argument), no added cycle would wind around it either.
void GraphSearch::AddCycle() {
  AddNode();
  const int node = static_cast<int>(nodes_.size()) - 1;
  AddEdge(0, node);
  AddEdge(node - 2 < options_.cycles ? 1 : node - 1, node);
}

GraphSearchSummary GraphSearch::Run(
    const std::vector<VectorXc>& starts, const std::function<bool(const SolutionSet&)>& accept,
    const std::function<void(const GraphSearchProgress&)>& on_progress,
    const std::atomic<bool>* interrupt) {
  const auto started = Clock::now();
  GraphSearchSummary summary;
  auto finish = [&](GraphSearchEnd end) {
    summary.end = end;
    summary.cycles = static_cast<int>(nodes_.size()) - 2;
    summary.nodes = static_cast<int>(nodes_.size());
    summary.known_at_base = base_solutions().num_points();
    summary.wall_seconds = SecondsSince(started);
    return summary;
  };
  SolutionSet& base_set = *nodes_.front()->set;
  for (const VectorXc& x : starts) {
    if (x.size() == system_.num_variables() && base_set.FindClass(x) < 0) {
      base_set.InsertClass(x, base_);
    }
  }
  if (base_set.num_points() == 0) return finish(GraphSearchEnd::kNoStart);

  const Evaluator evaluator(system_);
  const int threads = ResolveThreads(options_.threads);
  std::vector<std::unique_ptr<Tracker>> trackers;
  for (int t = 0; t < threads; ++t) {
    trackers.push_back(std::make_unique<Tracker>(evaluator, options_.tracker));
  }
  Tracker strict_tracker(evaluator, options_.tracker.Stricter());

  std::vector<Task> pending;
  std::vector<Task> chunk;
  std::vector<PathResult> results;
  std::size_t cursor = 0;
  int chunk_index = 0;

  auto sizes_synced = [&]() {
    for (Edge& e : edges_) {
      e.pair_a.resize(
          static_cast<std::size_t>(nodes_[static_cast<std::size_t>(e.a)]->set->num_classes()),
          kUntracked);
      e.pair_b.resize(
          static_cast<std::size_t>(nodes_[static_cast<std::size_t>(e.b)]->set->num_classes()),
          kUntracked);
    }
  };
  auto pair_of = [&](const Task& task) -> int& {
    Edge& e = edges_[static_cast<std::size_t>(task.edge)];
    return (task.from_a ? e.pair_a : e.pair_b)[static_cast<std::size_t>(task.point)];
  };
  auto gather = [&]() {
    sizes_synced();
    pending.clear();
    cursor = 0;
    for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
      const Edge& edge = edges_[static_cast<std::size_t>(e)];
      for (int i = 0; i < static_cast<int>(edge.pair_a.size()); ++i) {
        if (edge.pair_a[static_cast<std::size_t>(i)] == kUntracked) pending.push_back({e, true, i});
      }
      for (int j = 0; j < static_cast<int>(edge.pair_b.size()); ++j) {
        if (edge.pair_b[static_cast<std::size_t>(j)] == kUntracked)
          pending.push_back({e, false, j});
      }
    }
  };
  auto endpoints = [&](const Task& task, const Node** from, const Node** to) {
    const Edge& e = edges_[static_cast<std::size_t>(task.edge)];
    *from = nodes_[static_cast<std::size_t>(task.from_a ? e.a : e.b)].get();
    *to = nodes_[static_cast<std::size_t>(task.from_a ? e.b : e.a)].get();
  };
  // Files the end of a path into the target node's set and pairs it; false on a collision
  // (the target point is paired with another start along this edge).
  auto file = [&](const Task& task, const PathResult& r) {
    Edge& e = edges_[static_cast<std::size_t>(task.edge)];
    SolutionSet& target = *nodes_[static_cast<std::size_t>(task.from_a ? e.b : e.a)]->set;
    const VectorXc& p_target = nodes_[static_cast<std::size_t>(task.from_a ? e.b : e.a)]->p;
    const double accuracy = AccuracyFromCondition(r.condition);
    int j = target.FindClass(r.x, accuracy);
    if (j < 0) j = target.InsertClass(r.x, p_target, accuracy);
    std::vector<int>& back = task.from_a ? e.pair_b : e.pair_a;
    back.resize(static_cast<std::size_t>(target.num_classes()), kUntracked);
    int& partner = back[static_cast<std::size_t>(j)];
    if (partner != kUntracked && partner != kFailed && partner != task.point) return false;
    partner = task.point;
    pair_of(task) = j;
    return true;
  };

  while (true) {
    if (cursor >= pending.size()) gather();
    if (pending.empty()) {
      ++summary.closures;
      if (accept(base_set)) return finish(GraphSearchEnd::kAccepted);
      if (static_cast<int>(nodes_.size()) - 2 >= options_.max_cycles) {
        return finish(GraphSearchEnd::kMaxCycles);
      }
      AddCycle();
      continue;
    }
    if (interrupt && interrupt->load()) return finish(GraphSearchEnd::kInterrupted);
    if (options_.time_limit_seconds > 0 && SecondsSince(started) > options_.time_limit_seconds) {
      return finish(GraphSearchEnd::kTimeLimit);
    }
    // An edge's tasks from b wait for the results of its tasks from a (gathered just before
    // them): a point of b that a path from a reaches is paired and need not be tracked back.
    chunk.clear();
    while (cursor < pending.size() && static_cast<int>(chunk.size()) < options_.chunk) {
      const Task& task = pending[cursor];
      if (!task.from_a && !chunk.empty() && chunk.back().edge == task.edge && chunk.back().from_a) {
        break;
      }
      ++cursor;
      if (pair_of(task) == kUntracked) chunk.push_back(task);
    }
    if (chunk.empty()) continue;
    results.resize(chunk.size());
    ParallelFor(static_cast<int>(chunk.size()), threads, [&](int t, int k) {
      const Task& task = chunk[static_cast<std::size_t>(k)];
      const Node* from = nullptr;
      const Node* to = nullptr;
      endpoints(task, &from, &to);
      trackers[static_cast<std::size_t>(t)]->Track(from->set->representative(task.point), from->p,
                                                   to->p, results[static_cast<std::size_t>(k)]);
    });
    summary.paths += static_cast<std::int64_t>(chunk.size());
    const std::int64_t known_before = base_set.num_points();
    GraphSearchProgress progress;
    progress.chunk = ++chunk_index;
    progress.paths = static_cast<std::int64_t>(chunk.size());
    for (std::size_t k = 0; k < chunk.size(); ++k) {
      const Task& task = chunk[k];
      PathResult& r = results[k];
      if (pair_of(task) != kUntracked) continue;  // paired by the other end's path meanwhile
      if (r.status == PathStatus::kSuccess && file(task, r)) continue;
      if (r.status == PathStatus::kSuccess) {
        // Two starts paired with one end: one of the paths jumped. Track this one again with
        // stricter step control.
        ++summary.jumps;
        const Node* from = nullptr;
        const Node* to = nullptr;
        endpoints(task, &from, &to);
        strict_tracker.Track(from->set->representative(task.point), from->p, to->p, r);
        ++summary.paths;
        ++progress.paths;
        if (r.status == PathStatus::kSuccess && file(task, r)) continue;
      }
      pair_of(task) = kFailed;
      ++summary.failures;
      ++progress.failed;
    }
    progress.cycles = static_cast<int>(nodes_.size()) - 2;
    progress.known_at_base = base_set.num_points();
    progress.new_at_base = progress.known_at_base - known_before;
    std::int64_t left = 0;
    for (std::size_t k = cursor; k < pending.size(); ++k) {
      if (pair_of(pending[k]) == kUntracked) ++left;
    }
    progress.pending = left;
    progress.seconds = SecondsSince(started);
    summary.chunks.push_back(progress);
    if (on_progress) on_progress(progress);
  }
}

}  // namespace synth
