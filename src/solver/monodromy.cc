#include "src/solver/monodromy.h"

#include "src/core/parallel_for.h"
#include "src/core/random.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

namespace synth {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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
  out << ", " << loops.size() << " loops, " << paths_tracked << " paths, " << path_failures
      << " failures, " << wall_seconds << " s";
  if (!message.empty()) out << "; " << message;
  return out.str();
}

void TrackLoop(Tracker& tracker, const VectorXc& start, const VectorXc& base, const VectorXc& p1,
               const VectorXc& p2, PathResult& result) {
  int accepted = 0;
  int rejected = 0;
  tracker.Track(start, base, p1, result);
  accepted += result.accepted_steps;
  rejected += result.rejected_steps;
  if (result.status == PathStatus::kSuccess) {
    const VectorXc mid = result.x;
    tracker.Track(mid, p1, p2, result);
    accepted += result.accepted_steps;
    rejected += result.rejected_steps;
  }
  if (result.status == PathStatus::kSuccess) {
    const VectorXc mid = result.x;
    tracker.Track(mid, p2, base, result);
    accepted += result.accepted_steps;
    rejected += result.rejected_steps;
  }
  result.accepted_steps = accepted;
  result.rejected_steps = rejected;
}

MonodromySolver::MonodromySolver(const PolynomialSystem& system,
                                 std::vector<SymmetryMap> symmetries, MonodromyOptions options)
    : system_(system), symmetries_(std::move(symmetries)), options_(options), evaluator_(system_) {
  options_.tracker.max_condition = options_.max_condition;
}

bool MonodromySolver::StaleLoopsSuffice() const {
  if (stale_ < options_.stale_loops) return false;
  if (options_.stale_miss_bound <= 0) return true;
  // A state handed in as finished (a warm start) has stale loops without records.
  if (stale_ > static_cast<int>(loops_.size())) return true;
  double miss = 1.0;
  for (int k = 1; k <= stale_; ++k) {
    const LoopRecord& r = loops_[loops_.size() - static_cast<std::size_t>(k)];
    const double known = static_cast<double>(r.known_after);
    const double unseen = static_cast<double>(r.failed + (r.known_after - r.started) + 1);
    miss *= std::min(1.0, unseen / (known + 1.0));
  }
  return miss <= options_.stale_miss_bound;
}

MonodromySolver::Loop MonodromySolver::MakeLoop(int loop_index) const {
  RandomStream rng(options_.seed, 1000 + static_cast<std::uint64_t>(loop_index));
  const Eigen::VectorXd scales = RandomPointScales(base_, options_.loop_scale_floor);
  Loop loop;
  loop.p1.resize(scales.size());
  loop.p2.resize(scales.size());
  for (Eigen::Index i = 0; i < scales.size(); ++i) {
    loop.p1[i] = scales[i] * rng.ComplexNormal();
    loop.p2[i] = scales[i] * rng.ComplexNormal();
  }
  return loop;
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
    state.pending.push_back(
        {path.start, path.status, *path.x, path.accepted_steps, path.rejected_steps});
  }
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
    return PendingPathRef{path.start, path.status, &path.x, path.accepted_steps,
                          path.rejected_steps};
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
    return PendingPathRef{path.start, path.status, &path.x, path.accepted_steps,
                          path.rejected_steps};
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
  Tracker strict_tracker(evaluator_, options_.tracker.Stricter());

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
    summary.paths_tracked = paths_tracked_;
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
    // The starts are the representatives of the classes known now, read in place: the set
    // does not change until the pass is over (a copy would double the memory of a large run).
    const int num_starts = solutions_->num_classes();
    auto start = [this](int i) -> const VectorXc& { return solutions_->representative(i); };

    std::vector<PathResult> results(static_cast<std::size_t>(num_starts));
    std::unique_ptr<std::atomic<char>[]> done(
        new std::atomic<char>[static_cast<std::size_t>(num_starts)]);
    for (int i = 0; i < num_starts; ++i) done[static_cast<std::size_t>(i)].store(0);
    std::int64_t already_done = 0;
    if (pending_loop_ == loop_index) {
      for (const PendingPath& path : pending_) {
        if (path.start < 0 || path.start >= num_starts) continue;
        PathResult& r = results[static_cast<std::size_t>(path.start)];
        r.status = path.status;
        r.x = path.x;
        r.accepted_steps = path.accepted_steps;
        r.rejected_steps = path.rejected_steps;
        done[static_cast<std::size_t>(path.start)].store(1);
        ++already_done;
      }
    }
    pending_loop_ = 0;
    pending_.clear();

    std::atomic<int> next{0};
    std::atomic<std::int64_t> completed{already_done};
    std::atomic<std::int64_t> failed_so_far{0};
    std::atomic<bool> stop_workers{false};
    auto worker = [&](int t) {
      Tracker& tracker = *trackers[static_cast<std::size_t>(t)];
      while (!stop_workers.load(std::memory_order_relaxed)) {
        const int i = next.fetch_add(1);
        if (i >= num_starts) break;
        if (done[static_cast<std::size_t>(i)].load(std::memory_order_acquire)) continue;
        PathResult& r = results[static_cast<std::size_t>(i)];
        TrackLoop(tracker, start(i), base_, loop.p1, loop.p2, r);
        if (r.status != PathStatus::kSuccess) failed_so_far.fetch_add(1);
        done[static_cast<std::size_t>(i)].store(1, std::memory_order_release);
        completed.fetch_add(1);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker, t);
    if (remote_ != nullptr) {
      // The remote trackers claim paths from the same counter as the local threads.
      LoopPass pass;
      pass.loop = loop_index;
      pass.base = &base_;
      pass.p1 = &loop.p1;
      pass.p2 = &loop.p2;
      pass.start = start;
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
      pass.finish = [&](int i, PathResult&& r) {
        if (r.status != PathStatus::kSuccess) failed_so_far.fetch_add(1);
        results[static_cast<std::size_t>(i)] = std::move(r);
        done[static_cast<std::size_t>(i)].store(1, std::memory_order_release);
        completed.fetch_add(1);
      };
      pool.emplace_back([this, pass = std::move(pass)]() { remote_->TrackPass(pass); });
    }
    auto last_callback = Clock::now();
    bool aborted = false;
    while (completed.load() < num_starts) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!aborted && (interrupted() || out_of_time())) {
        stop_workers.store(true);
        aborted = true;
      }
      if (SecondsSince(last_callback) >= options_.callback_interval_seconds) {
        last_callback = Clock::now();
        if (callbacks.on_progress) {
          PassProgress progress;
          progress.loop = loop_index;
          progress.paths_done = completed.load();
          progress.paths_total = num_starts;
          progress.failures = failed_so_far.load();
          progress.known = solutions_->num_classes();
          progress.seconds_in_pass = SecondsSince(loop_t0);
          callbacks.on_progress(progress);
        }
        if (callbacks.on_checkpoint && !aborted) {
          // Completed paths of this pass are saved so that a resumed run repeats none of them;
          // they are read in place from `results` (only their indices are collected).
          std::vector<int> finished;
          for (int i = 0; i < num_starts; ++i) {
            if (done[static_cast<std::size_t>(i)].load(std::memory_order_acquire)) {
              finished.push_back(i);
            }
          }
          MonodromyStateView view = View();
          view.elapsed_seconds = elapsed();
          view.pending_loop = loop_index;
          view.num_pending = static_cast<std::int64_t>(finished.size());
          view.pending = [&](std::int64_t k) {
            const int i = finished[static_cast<std::size_t>(k)];
            const PathResult& r = results[static_cast<std::size_t>(i)];
            return PendingPathRef{i, r.status, &r.x, r.accepted_steps, r.rejected_steps};
          };
          callbacks.on_checkpoint(view);
        }
      }
      if (aborted) break;
    }
    for (std::thread& th : pool) th.join();
    if (aborted) {
      pending_loop_ = loop_index;
      pending_.clear();
      for (int i = 0; i < num_starts; ++i) {
        if (!done[static_cast<std::size_t>(i)].load()) continue;
        PathResult& r = results[static_cast<std::size_t>(i)];
        pending_.push_back({i, r.status, std::move(r.x), r.accepted_steps, r.rejected_steps});
      }
      checkpoint();
      return finish(interrupted() ? MonodromyTermination::kInterrupted
                                  : MonodromyTermination::kTimeLimit);
    }

    // Merge in start order (deterministic).
    LoopRecord record;
    record.loop = loop_index;
    record.started = num_starts;
    std::vector<int> end_class(static_cast<std::size_t>(num_starts), -1);
    auto classify = [&](int i) {
      const PathResult& r = results[static_cast<std::size_t>(i)];
      if (r.status != PathStatus::kSuccess) return -1;
      const double accuracy = AccuracyFromCondition(r.condition);
      const int c = solutions_->FindClass(r.x, accuracy);
      return c >= 0 ? c : solutions_->InsertClass(r.x, base_, accuracy);
    };
    for (int i = 0; i < num_starts; ++i) end_class[static_cast<std::size_t>(i)] = classify(i);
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
        for (int i : colliding) {
          TrackLoop(strict_tracker, start(i), base_, loop.p1, loop.p2,
                    results[static_cast<std::size_t>(i)]);
          ++extra_paths;
          end_class[static_cast<std::size_t>(i)] = classify(i);
        }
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
