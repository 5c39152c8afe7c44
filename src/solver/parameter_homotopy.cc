#include "src/solver/parameter_homotopy.h"

#include "src/core/parallel_for.h"
#include "src/solver/evaluator.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <memory>
#include <sstream>
#include <thread>

namespace synth {
namespace {

using Clock = std::chrono::steady_clock;

// Tracks `start` along the polygon `route` (parameter points) into r; the step counts are
// summed over the legs.
void TrackPolygon(Tracker& tracker, const VectorXc& start, const std::vector<VectorXc>& route,
                  VectorXc& x, PathResult& r) {
  int accepted = 0;
  int rejected = 0;
  x = start;
  for (std::size_t leg = 0; leg + 1 < route.size(); ++leg) {
    tracker.Track(x, route[leg], route[leg + 1], r);
    accepted += r.accepted_steps;
    rejected += r.rejected_steps;
    if (r.status != PathStatus::kSuccess) break;
    x = r.x;
  }
  r.accepted_steps = accepted;
  r.rejected_steps = rejected;
}

// Tracks starts[i] for every i in `which` into results[i] along the polygon `route` (parameter
// points, the first p0 and the last p1), with one tracker per thread. Returns false when the
// interrupt flag stopped the work.
bool TrackAll(const Evaluator& evaluator, const TrackerOptions& tracker_options, int threads,
              const std::vector<VectorXc>& starts, const std::vector<int>& which,
              const std::vector<VectorXc>& route, std::vector<PathResult>& results,
              const std::atomic<bool>* interrupt) {
  auto interrupted = [interrupt]() {
    return interrupt != nullptr && interrupt->load(std::memory_order_relaxed);
  };
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    Tracker tracker(evaluator, tracker_options);
    VectorXc x;
    while (!interrupted()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= which.size()) break;
      const std::size_t i = static_cast<std::size_t>(which[k]);
      TrackPolygon(tracker, starts[i], route, x, results[i]);
    }
  };
  const int count = std::max(1, std::min(threads, static_cast<int>(which.size())));
  std::vector<std::thread> pool;
  for (int t = 0; t < count; ++t) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  return !interrupted();
}

bool Regular(const PathResult& r, double max_condition) {
  return r.status == PathStatus::kSuccess && r.condition < max_condition;
}

// The starts whose paths did not end in a regular solution, or whose endpoint is a solution
// (modulo the symmetries) that another start's path also reached; in start order.
std::vector<int> Suspicious(const PolynomialSystem& system,
                            const std::vector<SymmetryMap>& symmetries,
                            const std::vector<PathResult>& results, const VectorXc& p1,
                            const ParameterHomotopyOptions& options) {
  SolutionSet set(system, symmetries, options.tolerance, options.seed);
  std::vector<int> start_of_class;
  std::vector<char> flagged(results.size(), 0);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PathResult& r = results[i];
    if (!Regular(r, options.max_condition)) {
      flagged[i] = 1;
      continue;
    }
    const double accuracy = AccuracyFromCondition(r.condition);
    const int known = set.FindClass(r.x, accuracy);
    if (known >= 0) {
      flagged[i] = 1;
      flagged[static_cast<std::size_t>(start_of_class[static_cast<std::size_t>(known)])] = 1;
      continue;
    }
    set.InsertClass(r.x, p1, accuracy);
    start_of_class.push_back(static_cast<int>(i));
  }
  std::vector<int> suspicious;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (flagged[i]) suspicious.push_back(static_cast<int>(i));
  }
  return suspicious;
}

}  // namespace

bool ParameterHomotopyOptions::Validate(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (threads < 0) return fail("threads must be >= 0 (0 = all cores)");
  if (!(max_condition > 1)) return fail("max_condition must be > 1");
  if (!(tolerance > 0 && tolerance < 1e-2)) return fail("tolerance must be in (0, 1e-2)");
  if (detours < 0) return fail("detours must be >= 0");
  std::string tracker_why;
  if (!tracker.Validate(&tracker_why)) return fail("tracker." + tracker_why);
  return true;
}

std::string_view ToString(ParameterHomotopyTermination termination) {
  switch (termination) {
    case ParameterHomotopyTermination::kNotRun:
      return "not_run";
    case ParameterHomotopyTermination::kSuccess:
      return "success";
    case ParameterHomotopyTermination::kFailed:
      return "failed";
    case ParameterHomotopyTermination::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

std::string ParameterHomotopySummary::BriefReport() const {
  std::ostringstream out;
  out << "parameter homotopy: " << ToString(termination) << ", " << paths << " paths, " << failed
      << " failed (" << singular << " singular), " << coincident << " coincident, " << retracked
      << " re-tracked, " << detours << " detours, " << points << " points, " << wall_seconds
      << " s";
  if (!message.empty()) out << "; " << message;
  return out.str();
}

ParameterHomotopyResult TrackParameterHomotopy(const PolynomialSystem& system,
                                               const std::vector<SymmetryMap>& symmetries,
                                               const std::vector<VectorXc>& starts,
                                               const VectorXc& p0, const VectorXc& p1,
                                               const ParameterHomotopyOptions& options,
                                               const std::atomic<bool>* interrupt) {
  const auto t0 = Clock::now();
  ParameterHomotopyResult result;
  ParameterHomotopySummary& summary = result.summary;
  summary.threads = ResolveThreads(options.threads);
  summary.paths = static_cast<std::int64_t>(starts.size());
  auto finish = [&](ParameterHomotopyTermination termination) {
    summary.termination = termination;
    summary.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return std::move(result);
  };
  if (starts.empty()) {
    summary.message = "no start solutions";
    return finish(ParameterHomotopyTermination::kFailed);
  }

  const Evaluator evaluator(system);
  TrackerOptions tracker_options = options.tracker;
  tracker_options.max_condition = options.max_condition;
  result.paths.resize(starts.size());
  std::vector<int> all(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) all[i] = static_cast<int>(i);
  auto interrupted = [&]() {
    summary.message = "interrupted";
    return finish(ParameterHomotopyTermination::kInterrupted);
  };
  if (!TrackAll(evaluator, tracker_options, summary.threads, starts, all, {p0, p1}, result.paths,
                interrupt)) {
    return interrupted();
  }
  std::vector<int> suspicious = Suspicious(system, symmetries, result.paths, p1, options);
  const TrackerOptions strict = tracker_options.Stricter();
  if (!suspicious.empty() && options.retrack) {
    // Second tries along the segment with stricter step control.
    summary.retracked += static_cast<std::int64_t>(suspicious.size());
    if (!TrackAll(evaluator, strict, summary.threads, starts, suspicious, {p0, p1}, result.paths,
                  interrupt)) {
      return interrupted();
    }
    suspicious = Suspicious(system, symmetries, result.paths, p1, options);
  }

  // The set of every endpoint that is regular and reached by one start only.
  result.solutions.emplace(system, symmetries, options.tolerance, options.seed);
  std::vector<char> is_suspicious(starts.size(), 0);
  for (int i : suspicious) is_suspicious[static_cast<std::size_t>(i)] = 1;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    if (is_suspicious[i]) continue;
    const PathResult& r = result.paths[i];
    result.solutions->InsertClass(r.x, p1, AccuracyFromCondition(r.condition));
  }
  // Second tries for the rest, in start order (see the header): the start's other orbit
  // points along the segment, then bumps around where the path stopped (or triangles after a
  // coincidence), each for every orbit point.
  constexpr double kBumps[] = {0.002, -0.002, 0.01, -0.01, 0.05, -0.05};
  constexpr double kTriangles[] = {0.05, -0.05, 0.2, -0.2, 0.5, -0.5};
  auto at = [&](Complex t) -> VectorXc { return p0 + t * (p1 - p0); };
  Tracker tracker(evaluator, strict);
  VectorXc x;
  const int tries = std::min(options.detours, static_cast<int>(std::size(kBumps)));
  for (int i : suspicious) {
    if (!options.retrack) break;
    if (interrupt != nullptr && interrupt->load(std::memory_order_relaxed)) {
      result.solutions.reset();
      return interrupted();
    }
    PathResult& r = result.paths[static_cast<std::size_t>(i)];
    const bool stopped = r.status != PathStatus::kSuccess;
    const double s = r.s;
    SolutionSet orbit(system, symmetries, options.tolerance, options.seed);
    orbit.InsertClass(starts[static_cast<std::size_t>(i)], p0);
    auto take = [&](const PathResult& path) {
      if (!Regular(path, options.max_condition)) return false;
      const double accuracy = AccuracyFromCondition(path.condition);
      if (result.solutions->FindClass(path.x, accuracy) >= 0) return false;
      result.solutions->InsertClass(path.x, p1, accuracy);
      is_suspicious[static_cast<std::size_t>(i)] = 0;
      r = path;
      return true;
    };
    bool taken = false;
    for (int k = -1; k < tries && !taken; ++k) {
      std::vector<VectorXc> route = {p0, p1};
      if (k >= 0 && stopped) {
        const double d = std::abs(kBumps[k]);
        route = {p0, at(std::max(s - d, 0.0)), at(Complex(s, kBumps[k])), at(std::min(s + d, 1.0)),
                 p1};
      } else if (k >= 0) {
        route = {p0, at(Complex(0.5, kTriangles[k])), p1};
      }
      for (int member : orbit.class_points(0)) {
        if (k < 0 && member == 0) continue;  // the representative on the segment: done above
        PathResult path;
        TrackPolygon(tracker, orbit.point(member), route, x, path);
        ++summary.detours;
        if (take(path)) {
          taken = true;
          break;
        }
      }
    }
  }
  for (int i : suspicious) {
    if (!is_suspicious[static_cast<std::size_t>(i)]) continue;
    const PathResult& r = result.paths[static_cast<std::size_t>(i)];
    if (!Regular(r, options.max_condition)) {
      ++summary.failed;
      if (r.status == PathStatus::kSingular || r.status == PathStatus::kSuccess) {
        ++summary.singular;
      }
    } else {
      ++summary.coincident;
    }
  }
  summary.points = result.solutions->num_points();
  if (summary.failed == 0 && summary.coincident == 0) {
    return finish(ParameterHomotopyTermination::kSuccess);
  }
  std::ostringstream why;
  if (summary.failed > 0) {
    why << summary.failed << " of " << summary.paths << " paths did not reach a regular solution";
    if (summary.singular > 0) why << " (" << summary.singular << " singular)";
  }
  if (summary.coincident > 0) {
    if (summary.failed > 0) why << "; ";
    why << summary.coincident << " endpoints coincide with another (path jumping)";
  }
  summary.message = why.str();
  result.solutions.reset();
  return finish(ParameterHomotopyTermination::kFailed);
}

MovedSet MoveSolutionSet(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                         const SolutionSet& set, const VectorXc& from, const VectorXc& to,
                         const ParameterHomotopyOptions& options,
                         const std::atomic<bool>* interrupt) {
  std::vector<VectorXc> representatives;
  for (int c = 0; c < set.num_classes(); ++c) representatives.push_back(set.representative(c));
  ParameterHomotopyResult homotopy =
      TrackParameterHomotopy(system, symmetries, representatives, from, to, options, interrupt);
  MovedSet moved;
  moved.summary = homotopy.summary;
  if (!homotopy.summary.succeeded()) {
    moved.failure = homotopy.summary.message;
  } else if (homotopy.summary.points != set.num_points()) {
    moved.failure = "the moved set holds " + std::to_string(homotopy.summary.points) +
                    " points, not " + std::to_string(set.num_points());
  } else {
    moved.set_there = std::move(homotopy.solutions);
  }
  return moved;
}

}  // namespace synth
