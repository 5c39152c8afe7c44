#include "src/solver/monodromy.h"

#include "src/core/check.h"
#include "src/core/parallel_for.h"
#include "src/core/random.h"
#include "src/core/stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

namespace synth {
namespace {

using Clock = SteadyClock;

constexpr MonodromyTermination kAllTerminations[] = {
    MonodromyTermination::kNotRun,      MonodromyTermination::kStaleLoops,
    MonodromyTermination::kTargetCount, MonodromyTermination::kStoppedByRule,
    MonodromyTermination::kTimeLimit,   MonodromyTermination::kInterrupted,
    MonodromyTermination::kMaxLoops,    MonodromyTermination::kFailed};

}  // namespace

std::string_view ToString(MonodromyTermination termination) {
  switch (termination) {
    case MonodromyTermination::kNotRun:
      return "not_run";
    case MonodromyTermination::kStaleLoops:
      return "stale_loops";
    case MonodromyTermination::kTargetCount:
      return "target_count";
    case MonodromyTermination::kStoppedByRule:
      return "coverage";
    case MonodromyTermination::kTimeLimit:
      return "time_limit";
    case MonodromyTermination::kInterrupted:
      return "interrupted";
    case MonodromyTermination::kMaxLoops:
      return "max_loops";
    case MonodromyTermination::kFailed:
      return "failed";
  }
  return "unknown";
}

bool MonodromyTerminationFromString(std::string_view text, MonodromyTermination* termination) {
  for (MonodromyTermination t : kAllTerminations) {
    if (ToString(t) == text) {
      *termination = t;
      return true;
    }
  }
  return false;
}

bool MonodromyOptions::Validate(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (threads < 0) return fail("threads must be >= 0 (0 = all cores)");
  if (stale_loops < 1) return fail("stale_loops must be >= 1");
  if (!(stale_miss_bound >= 0 && stale_miss_bound < 1)) {
    return fail("stale_miss_bound must be in [0, 1)");
  }
  if (stale_min_paths < 0) return fail("stale_min_paths must be >= 0");
  if (target_count < 0) return fail("target_count must be >= 0");
  if (time_limit_seconds < 0) return fail("time_limit_seconds must be >= 0");
  if (max_loops < 1) return fail("max_loops must be >= 1");
  if (!(tolerance > 0 && tolerance < 1e-2)) return fail("tolerance must be in (0, 1e-2)");
  if (!(max_condition > 1)) return fail("max_condition must be > 1");
  if (!(loop_scale_floor >= 0)) return fail("loop_scale_floor must be >= 0");
  if (!(callback_interval_seconds > 0)) return fail("callback_interval_seconds must be > 0");
  std::string tracker_why;
  if (!tracker.Validate(&tracker_why)) return fail("tracker." + tracker_why);
  return true;
}

std::string MonodromySummary::BriefReport() const {
  std::ostringstream out;
  out << "monodromy: " << ToString(termination) << ", " << classes << " classes";
  if (orbit_size > 1) out << " (" << points << " points, orbit size " << orbit_size << ")";
  out << ", " << loops.size() << " loops, " << paths_tracked << " paths (" << segments_tracked
      << " segments), " << path_failures << " failures, " << wall_seconds << " s";
  if (!message.empty()) out << "; " << message;
  if (short_orbits > 0) {
    out << "\nwarning: " << short_orbits << " of the " << classes
        << " classes have fewer points than the orbit size " << orbit_size
        << " (two distinct solutions closer than the identification tolerance, or two classes "
           "of one orbit): the count of "
        << points << " points is short";
  }
  return out.str();
}

int TrackLoop(Tracker& tracker, const LoopStart& start, const VectorXc& base, const VectorXc& q1,
              const VectorXc& q2, PathResult& result, VectorXc& at_q2) {
  at_q2.resize(0);
  int accepted = 0;
  int rejected = 0;
  int segments = 0;
  auto segment = [&](const VectorXc& from, const VectorXc& p_from, const VectorXc& p_to) {
    tracker.Track(from, p_from, p_to, result);
    accepted += result.accepted_steps;
    rejected += result.rejected_steps;
    ++segments;
  };
  if (start.at_q1) {
    segment(*start.x, q1, q2);
  } else {
    segment(*start.x, base, q1);
    if (result.status == PathStatus::kSuccess) {
      const VectorXc mid = result.x;
      segment(mid, q1, q2);
    }
  }
  if (result.status == PathStatus::kSuccess) {
    at_q2 = result.x;
    segment(at_q2, q2, base);
  }
  result.accepted_steps = accepted;
  result.rejected_steps = rejected;
  return segments;
}

MonodromySolver::MonodromySolver(const PolynomialSystem& system,
                                 std::vector<SymmetryMap> symmetries, MonodromyOptions options)
    : system_(system), symmetries_(std::move(symmetries)), options_(options), evaluator_(system_) {
  options_.tracker.max_condition = options_.max_condition;
}

double ObservedCatchRate(const std::vector<LoopRecord>& loops) {
  if (loops.empty()) return 1.0;
  const double known = static_cast<double>(loops.back().known_after);
  double found = 0;
  double expected = 0;
  for (const LoopRecord& r : loops) {
    const double before = static_cast<double>(r.known_after - r.new_classes);
    // Only the late loops say how catchable the last classes are.
    if (2 * before < known) continue;
    const double tracked = static_cast<double>(std::max<std::int64_t>(r.started - r.failed, 0));
    expected += (known - before) * tracked / known;
    found += static_cast<double>(r.new_classes);
  }
  if (!(expected > 0)) return 1.0;
  return std::min(1.0, found / expected);
}

bool MonodromySolver::StaleLoopsSuffice() const {
  if (stale_ < options_.stale_loops) return false;
  if (options_.stale_miss_bound <= 0) return true;
  // A state handed in as finished (a warm start) has stale loops without records.
  if (stale_ > static_cast<int>(loops_.size())) return true;
  std::int64_t stale_paths = 0;
  for (int k = 1; k <= stale_; ++k) {
    const LoopRecord& r = loops_[loops_.size() - static_cast<std::size_t>(k)];
    stale_paths += std::max<std::int64_t>(r.started - r.failed, 0);
  }
  if (stale_paths < options_.stale_min_paths) return false;
  const double rate = ObservedCatchRate(loops_);
  double miss = 1.0;
  for (int k = 1; k <= stale_; ++k) {
    const LoopRecord& r = loops_[loops_.size() - static_cast<std::size_t>(k)];
    const double known = static_cast<double>(r.known_after);
    const double tracked = static_cast<double>(std::max<std::int64_t>(r.started - r.failed, 0));
    miss *= std::clamp(1.0 - rate * tracked / (known + 1.0), 0.0, 1.0);
  }
  return miss <= options_.stale_miss_bound;
}

namespace {

// Loop points are drawn at the scale of the base point's parameters, but the branch points of a
// family sit where its fixed coefficients put them: for x² + a·y − 1, y² − b·x + 2i from a base
// with |a|, |b| < 1, hundreds of such loops never wind around one. Long runs (past the loops
// that large problems need) therefore draw every other point on a wider scale, growing in
// turn to 64 times. The factor depends on the loop index alone, so consecutive loops still
// share their common point and a resumed run draws the same points.
constexpr int kWideLoopPointsFrom = 32;

double LoopPointWidening(int j) {
  if (j <= kWideLoopPointsFrom || j % 2 == 0) return 1.0;
  constexpr double kFactors[] = {4.0, 16.0, 64.0};
  return kFactors[(j / 2) % 3];
}

}  // namespace

VectorXc MonodromySolver::LoopPoint(int j) const {
  RandomStream rng(options_.seed, 1000 + static_cast<std::uint64_t>(j));
  const Eigen::VectorXd scales = RandomPointScales(base_, options_.loop_scale_floor);
  const double widening = LoopPointWidening(j);
  VectorXc q(scales.size());
  for (Eigen::Index i = 0; i < scales.size(); ++i) {
    q[i] = widening * scales[i] * rng.ComplexNormal();
  }
  return q;
}

MonodromySolver::Handover MonodromySolver::LastHandover() const {
  // A widened point (the long runs of small problems) is a worse place for a trace test than
  // a fresh point at the base's scale: Boon's W' lost 2 of its 40 points at one 16 times as
  // wide. Small problems move their whole set cheaply anyway.
  if (loops_.empty() || handover_loop_ != static_cast<int>(loops_.size()) + 1 ||
      static_cast<int>(handover_.size()) != solutions_->num_classes() ||
      LoopPointWidening(handover_loop_) != 1.0) {
    return {};
  }
  return Handover{LoopPoint(handover_loop_), &handover_};
}

MonodromySolver::Loop MonodromySolver::MakeLoop(int loop_index) const {
  return Loop{LoopPoint(loop_index), LoopPoint(loop_index + 1)};
}

Eigen::VectorXd RandomPointScales(const VectorXc& base, double floor_fraction) {
  const Eigen::Index m = base.size();
  const double rms = m > 0 ? base.norm() / std::sqrt(static_cast<double>(m)) : 1.0;
  const double floor = std::max(floor_fraction * rms, 1e-12);
  Eigen::VectorXd scales(m);
  for (Eigen::Index i = 0; i < m; ++i) scales[i] = std::max(std::abs(base[i]), floor);
  return scales;
}

MonodromyState MonodromySolver::State() const {
  MonodromyState state;
  state.base_parameters = base_;
  if (solutions_) {
    for (int c = 0; c < solutions_->num_classes(); ++c) {
      state.representatives.push_back(solutions_->representative(c));
    }
  }
  state.loops = loops_;
  state.stale = stale_;
  state.paths_tracked = paths_tracked_;
  state.path_failures = path_failures_;
  state.elapsed_seconds = elapsed_before_;
  state.pending_loop = pending_loop_;
  state.pending = pending_;
  state.segments_tracked = segments_tracked_;
  state.handover_loop = handover_loop_;
  state.handover = handover_;
  return state;
}

MonodromyState MonodromyStateView::ToState() const {
  MonodromyState state;
  if (base_parameters) state.base_parameters = *base_parameters;
  state.representatives.reserve(static_cast<std::size_t>(num_representatives));
  for (std::int64_t c = 0; c < num_representatives; ++c) {
    state.representatives.push_back(representative(c));
  }
  if (loops) state.loops = *loops;
  state.stale = stale;
  state.paths_tracked = paths_tracked;
  state.path_failures = path_failures;
  state.elapsed_seconds = elapsed_seconds;
  state.pending_loop = pending_loop;
  state.pending.reserve(static_cast<std::size_t>(num_pending));
  for (std::int64_t i = 0; i < num_pending; ++i) {
    const PendingPathRef path = pending(i);
    state.pending.push_back({path.start, path.status, *path.x, path.accepted_steps,
                             path.rejected_steps, path.at_q2 ? *path.at_q2 : VectorXc()});
  }
  state.segments_tracked = segments_tracked;
  state.handover_loop = handover_loop;
  state.handover.reserve(static_cast<std::size_t>(num_handover));
  for (std::int64_t c = 0; c < num_handover; ++c) state.handover.push_back(handover(c));
  return state;
}

MonodromyStateView ViewOf(const MonodromyState& state) {
  MonodromyStateView view;
  view.base_parameters = &state.base_parameters;
  view.num_representatives = static_cast<std::int64_t>(state.representatives.size());
  view.representative = [&state](std::int64_t c) -> const VectorXc& {
    return state.representatives[static_cast<std::size_t>(c)];
  };
  view.loops = &state.loops;
  view.stale = state.stale;
  view.paths_tracked = state.paths_tracked;
  view.path_failures = state.path_failures;
  view.elapsed_seconds = state.elapsed_seconds;
  view.pending_loop = state.pending_loop;
  view.num_pending = static_cast<std::int64_t>(state.pending.size());
  view.pending = [&state](std::int64_t i) {
    const PendingPath& path = state.pending[static_cast<std::size_t>(i)];
    return PendingPathRef{path.start,          path.status,         &path.x,
                          path.accepted_steps, path.rejected_steps, &path.at_q2};
  };
  view.segments_tracked = state.segments_tracked;
  view.handover_loop = state.handover_loop;
  view.num_handover = static_cast<std::int64_t>(state.handover.size());
  view.handover = [&state](std::int64_t c) -> const VectorXc& {
    return state.handover[static_cast<std::size_t>(c)];
  };
  return view;
}

MonodromyStateView MonodromySolver::View() const {
  MonodromyStateView view;
  view.base_parameters = &base_;
  if (solutions_) {
    view.num_representatives = solutions_->num_classes();
    view.representative = [this](std::int64_t c) -> const VectorXc& {
      return solutions_->representative(static_cast<int>(c));
    };
  }
  view.loops = &loops_;
  view.stale = stale_;
  view.paths_tracked = paths_tracked_;
  view.path_failures = path_failures_;
  view.elapsed_seconds = elapsed_before_;
  view.pending_loop = pending_loop_;
  view.num_pending = static_cast<std::int64_t>(pending_.size());
  view.pending = [this](std::int64_t i) {
    const PendingPath& path = pending_[static_cast<std::size_t>(i)];
    return PendingPathRef{path.start,          path.status,         &path.x,
                          path.accepted_steps, path.rejected_steps, &path.at_q2};
  };
  view.segments_tracked = segments_tracked_;
  view.handover_loop = handover_loop_;
  view.num_handover = static_cast<std::int64_t>(handover_.size());
  view.handover = [this](std::int64_t c) -> const VectorXc& {
    return handover_[static_cast<std::size_t>(c)];
  };
  return view;
}

MonodromySummary MonodromySolver::Solve(const VectorXc& base_parameters,
                                        const std::vector<VectorXc>& starts,
                                        const MonodromyCallbacks& callbacks,
                                        const std::atomic<bool>* interrupt) {
  base_ = base_parameters;
  solutions_.emplace(system_, symmetries_, options_.tolerance, options_.seed);
  loops_.clear();
  stale_ = 0;
  paths_tracked_ = 0;
  path_failures_ = 0;
  elapsed_before_ = 0;
  pending_loop_ = 0;
  pending_.clear();
  segments_tracked_ = 0;
  handover_loop_ = 0;
  handover_.clear();
  Tracker tracker(evaluator_, options_.tracker);
  for (const VectorXc& start : starts) {
    VectorXc x = start;
    const RefineResult refined = tracker.Refine(x, base_, 1e-13, 10);
    if (!(refined.condition <= options_.max_condition)) continue;
    // Newton stalls at about condition × eps; a start that close to a regular solution is one.
    const double accuracy = AccuracyFromCondition(refined.condition);
    if (!refined.converged && !(refined.last_update <= accuracy)) continue;
    if (solutions_->FindPoint(x, accuracy) >= 0) continue;
    solutions_->InsertClass(x, base_, accuracy);
  }
  if (solutions_->num_classes() == 0) {
    MonodromySummary summary;
    summary.termination = MonodromyTermination::kFailed;
    summary.message = "no start solution is a regular solution at the base parameters";
    summary.seed = options_.seed;
    return summary;
  }
  return Run(callbacks, interrupt);
}

MonodromySummary MonodromySolver::Resume(const MonodromyState& state,
                                         const MonodromyCallbacks& callbacks,
                                         const std::atomic<bool>* interrupt) {
  base_ = state.base_parameters;
  solutions_.emplace(system_, symmetries_, options_.tolerance, options_.seed);
  for (const VectorXc& rep : state.representatives) {
    if (solutions_->FindPoint(rep) < 0) solutions_->InsertClass(rep, base_);
  }
  loops_ = state.loops;
  stale_ = state.stale;
  paths_tracked_ = state.paths_tracked;
  path_failures_ = state.path_failures;
  elapsed_before_ = state.elapsed_seconds;
  pending_loop_ = state.pending_loop;
  pending_ = state.pending;
  segments_tracked_ = state.segments_tracked;
  handover_loop_ = state.handover_loop;
  handover_ = state.handover;
  // Handovers belong to the classes in the state's order; a state whose classes merged on
  // reading (a different tolerance) cannot use them.
  if (static_cast<int>(handover_.size()) != solutions_->num_classes()) handover_.clear();
  return Run(callbacks, interrupt);
}

MonodromySummary MonodromySolver::Run(const MonodromyCallbacks& callbacks,
                                      const std::atomic<bool>* interrupt) {
  const auto t0 = Clock::now();
  const int threads = ResolveThreads(options_.threads);
  std::vector<std::unique_ptr<Tracker>> trackers;
  for (int t = 0; t < threads; ++t) {
    trackers.push_back(std::make_unique<Tracker>(evaluator_, options_.tracker));
  }
  std::vector<std::unique_ptr<Tracker>> strict_trackers;
  for (int t = 0; t < threads; ++t) {
    strict_trackers.push_back(std::make_unique<Tracker>(evaluator_, options_.tracker.Stricter()));
  }

  MonodromySummary summary;
  summary.seed = options_.seed;
  summary.threads = threads;
  auto elapsed = [&]() { return elapsed_before_ + SecondsSince(t0); };
  auto out_of_time = [&]() {
    return options_.time_limit_seconds > 0 && elapsed() >= options_.time_limit_seconds;
  };
  auto interrupted = [&]() { return interrupt && interrupt->load(std::memory_order_relaxed); };
  auto finish = [&](MonodromyTermination termination) {
    summary.termination = termination;
    summary.loops = loops_;
    summary.classes = solutions_->num_classes();
    summary.points = solutions_->num_points();
    summary.orbit_size = solutions_->orbit_size();
    summary.short_orbits = solutions_->num_short_classes();
    summary.paths_tracked = paths_tracked_;
    summary.segments_tracked = segments_tracked_;
    summary.path_failures = path_failures_;
    summary.wall_seconds = elapsed();
    return summary;
  };
  // Between passes: the solver's own state (pending_ holds an aborted pass's paths).
  auto checkpoint = [&]() {
    if (callbacks.on_checkpoint) {
      MonodromyStateView view = View();
      view.elapsed_seconds = elapsed();
      callbacks.on_checkpoint(view);
    }
  };

  while (true) {
    if (options_.target_count > 0 && solutions_->num_points() >= options_.target_count) {
      return finish(MonodromyTermination::kTargetCount);
    }
    if (StaleLoopsSuffice()) return finish(MonodromyTermination::kStaleLoops);
    if (static_cast<int>(loops_.size()) >= options_.max_loops) {
      return finish(MonodromyTermination::kMaxLoops);
    }
    if (interrupted()) {
      checkpoint();
      return finish(MonodromyTermination::kInterrupted);
    }
    if (out_of_time()) {
      checkpoint();
      return finish(MonodromyTermination::kTimeLimit);
    }

    const int loop_index = static_cast<int>(loops_.size()) + 1;
    const auto loop_t0 = Clock::now();
    const Loop loop = MakeLoop(loop_index);
    // The starts are the representatives of the classes known now, read in place (a copy
    // would double the memory of a large run): the set keeps its points at fixed addresses
    // while this pass's endpoints are merged into it. A class that the previous loop's last
    // segment reached starts from that segment's point at q1 instead. The trackers read only
    // this table, never the set, which the merge below changes while they run.
    const int num_starts = solutions_->num_classes();
    const bool has_handover = handover_loop_ == loop_index;
    std::vector<LoopStart> starts(static_cast<std::size_t>(num_starts));
    for (int i = 0; i < num_starts; ++i) {
      if (has_handover && i < static_cast<int>(handover_.size()) &&
          handover_[static_cast<std::size_t>(i)].size() > 0) {
        starts[static_cast<std::size_t>(i)] = {&handover_[static_cast<std::size_t>(i)], true};
      } else {
        starts[static_cast<std::size_t>(i)] = {&solutions_->representative(i), false};
      }
    }

    std::vector<PathResult> results(static_cast<std::size_t>(num_starts));
    std::vector<VectorXc> at_q2(static_cast<std::size_t>(num_starts));
    std::unique_ptr<std::atomic<char>[]> done(
        new std::atomic<char>[static_cast<std::size_t>(num_starts)]);
    for (int i = 0; i < num_starts; ++i) done[static_cast<std::size_t>(i)].store(0);
    std::int64_t already_done = 0;
    if (pending_loop_ == loop_index) {
      for (PendingPath& path : pending_) {
        if (path.start < 0 || path.start >= num_starts) continue;
        PathResult& r = results[static_cast<std::size_t>(path.start)];
        r.status = path.status;
        r.x = std::move(path.x);
        r.accepted_steps = path.accepted_steps;
        r.rejected_steps = path.rejected_steps;
        at_q2[static_cast<std::size_t>(path.start)] = std::move(path.at_q2);
        done[static_cast<std::size_t>(path.start)].store(1);
        ++already_done;
      }
    }
    pending_loop_ = 0;
    pending_.clear();

    std::atomic<int> next{0};
    std::atomic<std::int64_t> completed{already_done};
    std::atomic<std::int64_t> failed_so_far{0};
    std::atomic<std::int64_t> segments{0};
    std::atomic<bool> stop_workers{false};
    // The last path of a pass wakes the waiting loop below at once (instead of at its next
    // poll), so that no pass ends with the cores idle.
    std::mutex pass_mutex;
    std::condition_variable pass_done;
    auto count_completed = [&]() {
      if (completed.fetch_add(1) + 1 >= num_starts) {
        const std::lock_guard<std::mutex> lock(pass_mutex);
        pass_done.notify_all();
      }
    };
    auto worker = [&](int t) {
      Tracker& tracker = *trackers[static_cast<std::size_t>(t)];
      while (!stop_workers.load(std::memory_order_relaxed)) {
        const int i = next.fetch_add(1);
        if (i >= num_starts) break;
        if (done[static_cast<std::size_t>(i)].load(std::memory_order_acquire)) continue;
        PathResult& r = results[static_cast<std::size_t>(i)];
        segments.fetch_add(TrackLoop(tracker, starts[static_cast<std::size_t>(i)], base_, loop.q1,
                                     loop.q2, r, at_q2[static_cast<std::size_t>(i)]));
        if (r.status != PathStatus::kSuccess) failed_so_far.fetch_add(1);
        done[static_cast<std::size_t>(i)].store(1, std::memory_order_release);
        count_completed();
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker, t);
    if (remote_ != nullptr) {
      // The remote trackers claim paths from the same counter as the local threads.
      LoopPass pass;
      pass.loop = loop_index;
      pass.base = &base_;
      pass.q1 = &loop.q1;
      pass.q2 = &loop.q2;
      pass.start = [&starts](int i) { return starts[static_cast<std::size_t>(i)]; };
      pass.claim = [&](int max, int* indices) {
        int count = 0;
        while (count < max && !stop_workers.load(std::memory_order_relaxed)) {
          const int i = next.fetch_add(1);
          if (i >= num_starts) break;
          if (done[static_cast<std::size_t>(i)].load(std::memory_order_acquire)) continue;
          indices[count++] = i;
        }
        return count;
      };
      pass.finish = [&](int i, PathResult&& r, VectorXc&& point_at_q2, int path_segments) {
        if (r.status != PathStatus::kSuccess) failed_so_far.fetch_add(1);
        segments.fetch_add(path_segments);
        results[static_cast<std::size_t>(i)] = std::move(r);
        at_q2[static_cast<std::size_t>(i)] = std::move(point_at_q2);
        done[static_cast<std::size_t>(i)].store(1, std::memory_order_release);
        count_completed();
      };
      pool.emplace_back([this, pass = std::move(pass)]() { remote_->TrackPass(pass); });
    }
    // The merge classifies endpoints in start order (deterministic), and this thread does it
    // while the pass runs, for the finished prefix of the starts, so that on a large set the
    // lookups and insertions (tens of µs per endpoint at a million points) overlap the
    // tracking instead of following it.
    std::vector<int> end_class(static_cast<std::size_t>(num_starts), -1);
    auto classify = [&](int i) {
      const PathResult& r = results[static_cast<std::size_t>(i)];
      if (r.status != PathStatus::kSuccess) return -1;
      const double accuracy = AccuracyFromCondition(r.condition);
      const int c = solutions_->FindClass(r.x, accuracy);
      return c >= 0 ? c : solutions_->InsertClass(r.x, base_, accuracy);
    };
    int merged = 0;
    // At most about max_seconds at a time, so that the waiting loop still checks the interrupt,
    // the time limit and the progress callbacks on time.
    auto merge_finished_prefix = [&](double max_seconds) {
      const auto t0 = Clock::now();
      while (merged < num_starts &&
             done[static_cast<std::size_t>(merged)].load(std::memory_order_acquire)) {
        end_class[static_cast<std::size_t>(merged)] = classify(merged);
        ++merged;
        if (merged % 16 == 0 && SecondsSince(t0) >= max_seconds) return;
      }
    };
    auto report_progress = [&](std::int64_t paths_done, std::int64_t retracks_done,
                               std::int64_t retracks_total) {
      if (!callbacks.on_progress) return;
      PassProgress progress;
      progress.loop = loop_index;
      progress.paths_done = paths_done;
      progress.paths_total = num_starts;
      progress.failures = failed_so_far.load();
      progress.known = solutions_->num_classes();
      progress.seconds_in_pass = SecondsSince(loop_t0);
      progress.retracks_done = retracks_done;
      progress.retracks_total = retracks_total;
      callbacks.on_progress(progress);
    };
    auto last_callback = Clock::now();
    bool aborted = false;
    while (completed.load() < num_starts) {
      {
        std::unique_lock<std::mutex> lock(pass_mutex);
        pass_done.wait_for(lock, std::chrono::milliseconds(20),
                           [&]() { return completed.load() >= num_starts; });
      }
      merge_finished_prefix(0.05);
      if (SecondsSince(last_callback) >= options_.callback_interval_seconds) {
        last_callback = Clock::now();
        report_progress(completed.load(), 0, 0);
        if (callbacks.on_checkpoint) {
          // Completed paths of this pass are saved so that a resumed run repeats none of them;
          // they are read in place from `results` (only their indices are collected).
          std::vector<int> finished;
          for (int i = 0; i < num_starts; ++i) {
            if (done[static_cast<std::size_t>(i)].load(std::memory_order_acquire)) {
              finished.push_back(i);
            }
          }
          MonodromyStateView view = View();
          // The classes merged so far in this pass are not saved: a resumed run merges the
          // pass's finished paths again, in start order, and finds them the same way.
          view.num_representatives = num_starts;
          view.elapsed_seconds = elapsed();
          view.segments_tracked = segments_tracked_ + segments.load();
          view.pending_loop = loop_index;
          view.num_pending = static_cast<std::int64_t>(finished.size());
          view.pending = [&](std::int64_t k) {
            const int i = finished[static_cast<std::size_t>(k)];
            const PathResult& r = results[static_cast<std::size_t>(i)];
            return PendingPathRef{i,
                                  r.status,
                                  &r.x,
                                  r.accepted_steps,
                                  r.rejected_steps,
                                  &at_q2[static_cast<std::size_t>(i)]};
          };
          callbacks.on_checkpoint(view);
        }
      }
      // After the callbacks, which may be what raised the interrupt. Classes merged meanwhile
      // are undone by abort_pass.
      if (interrupted() || out_of_time()) {
        stop_workers.store(true);
        aborted = true;
        break;
      }
    }
    for (std::thread& th : pool) th.join();
    segments_tracked_ += segments.load();
    // Stops the run in this pass: back to the set at the start of the pass, with the finished
    // paths saved as pending, which a resumed run merges again (in start order, as here).
    auto abort_pass = [&]() {
      solutions_->TruncateClasses(num_starts);
      pending_loop_ = loop_index;
      pending_.clear();
      for (int i = 0; i < num_starts; ++i) {
        if (!done[static_cast<std::size_t>(i)].load()) continue;
        PathResult& r = results[static_cast<std::size_t>(i)];
        pending_.push_back({i, r.status, std::move(r.x), r.accepted_steps, r.rejected_steps,
                            std::move(at_q2[static_cast<std::size_t>(i)])});
      }
      checkpoint();
      return finish(interrupted() ? MonodromyTermination::kInterrupted
                                  : MonodromyTermination::kTimeLimit);
    };
    if (aborted) return abort_pass();

    // The rest of the merge in start order.
    LoopRecord record;
    record.loop = loop_index;
    record.started = num_starts;
    merge_finished_prefix(std::numeric_limits<double>::infinity());
    SYNTH_CHECK(merged == num_starts, "MonodromySolver", "a finished pass has unmerged paths");
    std::int64_t extra_paths = 0;
    for (int round = 0; round < 2; ++round) {
      std::map<int, std::vector<int>> by_class;
      for (int i = 0; i < num_starts; ++i) {
        if (end_class[static_cast<std::size_t>(i)] >= 0) {
          by_class[end_class[static_cast<std::size_t>(i)]].push_back(i);
        }
      }
      std::vector<int> colliding;
      for (const auto& [cls, members] : by_class) {
        if (members.size() > 1) colliding.insert(colliding.end(), members.begin(), members.end());
      }
      if (colliding.empty()) break;
      std::sort(colliding.begin(), colliding.end());
      if (round == 0) {
        record.jumps = static_cast<std::int64_t>(colliding.size());
        // Each path that met another is re-tracked, the whole triangle from the
        // representative (a handover's segment is suspect too), on every thread: a late Watt I
        // loop has hundreds of them, which on one thread left the other cores idle for tens of
        // seconds. The re-tracked endpoints are then classified in start order, as before.
        // An interrupt or the time limit stops the re-tracking too (at eight poses it can take
        // minutes): the pass is then saved with its original endpoints, as if stopped before.
        const int total = static_cast<int>(colliding.size());
        std::vector<PathResult> original_results;
        std::vector<VectorXc> original_at_q2;
        for (int i : colliding) {
          original_results.push_back(results[static_cast<std::size_t>(i)]);
          original_at_q2.push_back(at_q2[static_cast<std::size_t>(i)]);
        }
        std::atomic<int> next_retrack{0};
        std::atomic<int> retracked{0};
        std::atomic<bool> stop_retracks{false};
        std::atomic<std::int64_t> retrack_segments{0};
        auto retrack = [&](int t) {
          Tracker& strict = *strict_trackers[static_cast<std::size_t>(t)];
          for (int k = next_retrack.fetch_add(1); k < total && !stop_retracks.load();
               k = next_retrack.fetch_add(1)) {
            const int i = colliding[static_cast<std::size_t>(k)];
            const LoopStart from_base{&solutions_->representative(i), false};
            retrack_segments.fetch_add(TrackLoop(strict, from_base, base_, loop.q1, loop.q2,
                                                 results[static_cast<std::size_t>(i)],
                                                 at_q2[static_cast<std::size_t>(i)]));
            retracked.fetch_add(1);
          }
        };
        std::vector<std::thread> retrack_pool;
        for (int t = 0; t < std::min(threads, total); ++t) retrack_pool.emplace_back(retrack, t);
        auto last_retrack_callback = Clock::now();
        // At least one round, so that a callback sees the re-tracking however short it is.
        do {
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
          if (SecondsSince(last_retrack_callback) >= options_.callback_interval_seconds) {
            last_retrack_callback = Clock::now();
            report_progress(num_starts, retracked.load(), record.jumps);
          }
          // After the callback, which may be what raised the interrupt.
          if (interrupted() || out_of_time()) stop_retracks.store(true);
        } while (retracked.load() < total && !stop_retracks.load());
        for (std::thread& th : retrack_pool) th.join();
        if (stop_retracks.load()) {
          for (std::size_t k = 0; k < colliding.size(); ++k) {
            const std::size_t i = static_cast<std::size_t>(colliding[k]);
            results[i] = std::move(original_results[k]);
            at_q2[i] = std::move(original_at_q2[k]);
          }
          return abort_pass();
        }
        segments_tracked_ += retrack_segments.load();
        extra_paths += total;
        for (int i : colliding) end_class[static_cast<std::size_t>(i)] = classify(i);
      } else {
        // Still colliding after re-tracking: keep the first start of each class.
        for (const auto& [cls, members] : by_class) {
          for (std::size_t k = 1; k < members.size(); ++k) {
            end_class[static_cast<std::size_t>(members[k])] = -1;
          }
        }
      }
    }
    std::vector<char> seen(static_cast<std::size_t>(solutions_->num_classes()), 0);
    for (int i = 0; i < num_starts; ++i) {
      const int c = end_class[static_cast<std::size_t>(i)];
      if (c < 0) {
        ++record.failed;
        continue;
      }
      if (seen[static_cast<std::size_t>(c)]) continue;
      seen[static_cast<std::size_t>(c)] = 1;
      ++record.ended;
      if (c < num_starts) ++record.recaptured;
    }
    record.known_after = solutions_->num_classes();
    record.new_classes = record.known_after - num_starts;
    // The next loop starts at q_{k+1} for every class this loop's last segment reached.
    handover_.assign(static_cast<std::size_t>(record.known_after), VectorXc());
    for (int i = 0; i < num_starts; ++i) {
      const int c = end_class[static_cast<std::size_t>(i)];
      if (c >= 0)
        handover_[static_cast<std::size_t>(c)] = std::move(at_q2[static_cast<std::size_t>(i)]);
    }
    handover_loop_ = loop_index + 1;
    record.seconds = SecondsSince(loop_t0);
    loops_.push_back(record);
    stale_ = record.new_classes == 0 ? stale_ + 1 : 0;
    paths_tracked_ += num_starts + extra_paths;
    path_failures_ += record.failed;
    checkpoint();
    if (callbacks.on_loop && !callbacks.on_loop(record, *solutions_)) {
      return finish(MonodromyTermination::kStoppedByRule);
    }
  }
}

}  // namespace synth
