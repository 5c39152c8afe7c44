#include "src/solver/parameter_homotopy.h"

#include "src/core/random.h"
#include "src/solver/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <thread>

namespace synth {
namespace {

using Clock = std::chrono::steady_clock;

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
      PathResult& r = results[i];
      int accepted = 0;
      int rejected = 0;
      x = starts[i];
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
  };
  const int count = std::max(1, std::min(threads, static_cast<int>(which.size())));
  std::vector<std::thread> pool;
  for (int t = 0; t < count; ++t) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  return !interrupted();
}

// A random complex point near the middle of the segment p0 → p1, for detours: coordinate i is
// (p0_i + p1_i)/2 + max(|p0_i|, |p1_i|, floor)/2 · z with z complex normal, floor a tenth of
// the root-mean-square of the endpoints.
VectorXc DetourPoint(const VectorXc& p0, const VectorXc& p1, RandomStream& rng) {
  const Eigen::Index m = p0.size();
  const double rms =
      m > 0 ? std::sqrt((p0.squaredNorm() + p1.squaredNorm()) / (2.0 * static_cast<double>(m)))
            : 1.0;
  const double floor = std::max(0.1 * rms, 1e-12);
  VectorXc q(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double scale = std::max({std::abs(p0[i]), std::abs(p1[i]), floor});
    q[i] = 0.5 * (p0[i] + p1[i]) + 0.5 * scale * rng.ComplexNormal();
  }
  return q;
}

struct Verdict {
  std::vector<int> suspicious;  // starts whose paths failed, ended singular, or coincide
  std::int64_t failed = 0;
  std::int64_t singular = 0;
  std::int64_t coincident = 0;
};

// Inserts the regular endpoints into `set` (at parameters p1) in start order and records what
// is wrong.
Verdict Judge(const std::vector<PathResult>& results, const VectorXc& p1, double max_condition,
              SolutionSet& set) {
  Verdict verdict;
  std::vector<int> start_of_class;
  std::vector<char> flagged(results.size(), 0);
  auto flag = [&](int i) {
    if (!flagged[static_cast<std::size_t>(i)]) {
      flagged[static_cast<std::size_t>(i)] = 1;
      verdict.suspicious.push_back(i);
    }
  };
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PathResult& r = results[i];
    const int start = static_cast<int>(i);
    if (r.status != PathStatus::kSuccess || !(r.condition < max_condition)) {
      ++verdict.failed;
      if (r.status == PathStatus::kSingular ||
          (r.status == PathStatus::kSuccess && !(r.condition < max_condition))) {
        ++verdict.singular;
      }
      flag(start);
      continue;
    }
    const double accuracy = AccuracyFromCondition(r.condition);
    const int known = set.FindClass(r.x, accuracy);
    if (known >= 0) {
      ++verdict.coincident;
      flag(start_of_class[static_cast<std::size_t>(known)]);
      flag(start);
      continue;
    }
    set.InsertClass(r.x, p1, accuracy);
    start_of_class.push_back(start);
  }
  std::sort(verdict.suspicious.begin(), verdict.suspicious.end());
  return verdict;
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
    case ParameterHomotopyTermination::kNotRun: return "not_run";
    case ParameterHomotopyTermination::kSuccess: return "success";
    case ParameterHomotopyTermination::kFailed: return "failed";
    case ParameterHomotopyTermination::kInterrupted: return "interrupted";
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
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  summary.threads = std::max(threads, 1);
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
  auto judge = [&]() {
    result.solutions.emplace(system, symmetries, options.tolerance, options.seed);
    return Judge(result.paths, p1, options.max_condition, *result.solutions);
  };
  auto interrupted = [&]() {
    summary.message = "interrupted";
    result.solutions.reset();
    return finish(ParameterHomotopyTermination::kInterrupted);
  };
  // Route 0 is the segment; routes 1..detours pass through a random point q. Every path of one
  // attempt takes the same route: two routes differ by a monodromy loop, which permutes the
  // endpoints, so mixing them could send two starts to one solution and miss another.
  const TrackerOptions strict = tracker_options.Stricter();
  RandomStream rng(options.seed, 0xde7042);
  Verdict verdict;
  for (int route_index = 0; route_index <= options.detours; ++route_index) {
    std::vector<VectorXc> route = {p0, p1};
    if (route_index > 0) {
      route = {p0, DetourPoint(p0, p1, rng), p1};
      summary.retracked += summary.paths;
      ++summary.detours;
    }
    if (!TrackAll(evaluator, tracker_options, summary.threads, starts, all, route, result.paths,
                  interrupt)) {
      return interrupted();
    }
    verdict = judge();
    if (!verdict.suspicious.empty() && options.retrack) {
      // Second tries along the same route with stricter step control.
      summary.retracked += static_cast<std::int64_t>(verdict.suspicious.size());
      if (!TrackAll(evaluator, strict, summary.threads, starts, verdict.suspicious, route,
                    result.paths, interrupt)) {
        return interrupted();
      }
      verdict = judge();
    }
    if (verdict.suspicious.empty() || !options.retrack) break;
  }
  summary.failed = verdict.failed;
  summary.singular = verdict.singular;
  summary.coincident = verdict.coincident;
  summary.points = result.solutions->num_points();
  if (verdict.failed == 0 && verdict.coincident == 0) {
    return finish(ParameterHomotopyTermination::kSuccess);
  }
  std::ostringstream why;
  if (verdict.failed > 0) {
    why << verdict.failed << " of " << summary.paths << " paths did not reach a regular solution";
    if (verdict.singular > 0) why << " (" << verdict.singular << " singular)";
  }
  if (verdict.coincident > 0) {
    if (verdict.failed > 0) why << "; ";
    why << verdict.coincident << " endpoints coincide with another (path jumping)";
  }
  summary.message = why.str();
  result.solutions.reset();
  return finish(ParameterHomotopyTermination::kFailed);
}

}  // namespace synth
