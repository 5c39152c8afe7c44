#include "src/solver/trace_test.h"

#include "src/core/parallel_for.h"
#include "src/core/random.h"
#include "src/solver/evaluator.h"
#include "src/solver/tracker.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace synth {

bool TraceTestOptions::Validate(std::string* why) const {
  if (!(pass_threshold > 0 && pass_threshold < 1)) {
    if (why) *why = "pass_threshold must be in (0, 1)";
    return false;
  }
  if (other_extra_looks < 0) {
    if (why) *why = "other_extra_looks must be >= 0";
    return false;
  }
  return monodromy.Validate(why);
}

namespace {

// F(x; p* + λ v) with λ the variable after x: parameter j becomes p*_j + λ v_j, or stays a
// parameter (P_j + λ v_j) when keep_parameters is set.
std::vector<ExprId> PencilEquations(const PolynomialSystem& system, const VectorXc& p_star,
                                    const VectorXc& v, bool keep_parameters) {
  ExpressionPool& pool = *system.pool;
  const int n = system.num_variables();
  const ExprId lambda = pool.Variable(n);
  std::vector<ExprId> parameter_images;
  for (int j = 0; j < system.num_parameters(); ++j) {
    const ExprId base = keep_parameters ? pool.Parameter(j) : pool.Constant(p_star[j]);
    parameter_images.push_back(
        v[j] == Complex(0.0) ? base : pool.Add(base, pool.Mul(pool.Constant(v[j]), lambda)));
  }
  std::vector<ExprId> equations;
  for (ExprId eq : system.equations) equations.push_back(pool.Substitute(eq, {}, parameter_images));
  return equations;
}

}  // namespace

TraceTestResult RunTraceTest(const PolynomialSystem& system, const VectorXc& p_star,
                             const std::vector<VectorXc>& solutions,
                             const TraceTestOptions& options,
                             const MonodromyCallbacks& other_callbacks,
                             const std::atomic<bool>* interrupt) {
  TraceTestResult result;
  result.solutions = static_cast<std::int64_t>(solutions.size());
  const int n = system.num_variables();
  const int m = system.num_parameters();
  if (solutions.empty() || m == 0) {
    result.message = solutions.empty() ? "no solutions to test" : "the system has no parameters";
    return result;
  }
  RandomStream rng(options.seed, 0x7ace);
  ExpressionPool& pool = *system.pool;

  // Direction v, scaled like p*.
  const double rms = p_star.norm() / std::sqrt(static_cast<double>(m));
  VectorXc v = VectorXc::Zero(m);
  std::vector<int> moved = options.direction_parameters;
  if (moved.empty()) {
    for (int j = 0; j < m; ++j) moved.push_back(j);
    result.direction = "all";
  } else {
    for (int j : moved) {
      if (!result.direction.empty()) result.direction += ",";
      result.direction += system.parameters[static_cast<std::size_t>(j)];
    }
  }
  for (int j : moved) v[j] = std::max({std::abs(p_star[j]), 0.1 * rms, 1e-8}) * rng.ComplexNormal();

  // Linear form ℓ(x) = a·x − 1, scaled to the size of the solutions so that ℓ = 0 cuts
  // through the region where they live.
  double mean_norm = 0;
  for (const VectorXc& w : solutions) mean_norm += w.norm();
  mean_norm = std::max(mean_norm / static_cast<double>(solutions.size()), 1e-8);
  VectorXc a = VectorXc::Zero(n);
  if (options.form_variable >= 0) {
    double mean_abs = 0;
    for (const VectorXc& w : solutions) mean_abs += std::abs(w[options.form_variable]);
    mean_abs = std::max(mean_abs / static_cast<double>(solutions.size()), 1e-8);
    a[options.form_variable] = rng.ComplexNormal() / mean_abs;
    result.form = system.variables[static_cast<std::size_t>(options.form_variable)];
  } else {
    for (int k = 0; k < n; ++k) a[k] = rng.ComplexNormal() / mean_norm;
    result.form = "random";
  }

  // W′ by monodromy on H(x, λ; P, A) = [F(x; P + λ v); A·x − 1] at (P, A) = (p*, a).
  PolynomialSystem other;
  other.variables = system.variables;
  other.variables.push_back("lambda_");
  other.parameters = system.parameters;
  for (int k = 0; k < n; ++k) other.parameters.push_back("form_" + std::to_string(k));
  other.pool = system.pool;
  other.equations = PencilEquations(system, p_star, v, /*keep_parameters=*/true);
  ExprId form = pool.Constant(-1.0);
  for (int k = 0; k < n; ++k)
    form = pool.Add(form, pool.Mul(pool.Parameter(m + k), pool.Variable(k)));
  other.equations.push_back(form);
  VectorXc other_base(m + n);
  other_base << p_star, a;

  // A start point of H: (w0, λ0) solves H at P0 = p* − λ0 v, A0 = r/(r·w0); track it to the base.
  const Evaluator other_evaluator(other);
  Tracker other_tracker(other_evaluator);
  std::optional<VectorXc> other_start;
  for (int attempt = 0; attempt < 10 && !other_start; ++attempt) {
    const VectorXc& w0 = solutions[static_cast<std::size_t>(attempt) % solutions.size()];
    const Complex lambda0 = rng.ComplexNormal();
    VectorXc r = rng.ComplexNormalVector(n);
    const Complex dot = (r.transpose() * w0)(0);
    if (std::abs(dot) < 1e-12) continue;
    r /= dot;
    VectorXc start(n + 1);
    start << w0, lambda0;
    VectorXc start_base(m + n);
    start_base << p_star - lambda0 * v, r;
    const PathResult path = other_tracker.Track(start, start_base, other_base);
    ++result.paths_tracked;
    if (path.status == PathStatus::kSuccess) other_start = path.x;
  }
  if (!other_start) {
    result.message = "could not reach a point of the auxiliary set W'";
    result.performed = true;
    return result;
  }
  MonodromySolver other_solver(other, {}, options.monodromy);
  result.other_monodromy =
      other_solver.Solve(other_base, {*other_start}, other_callbacks, interrupt);
  if (result.other_monodromy.termination == MonodromyTermination::kInterrupted) {
    result.message = "interrupted";
    result.paths_tracked += result.other_monodromy.paths_tracked;
    return result;
  }

  // The pencil G(x, λ; t) = [F(x; p* + λ v); ℓ(x)·λ + t].
  PolynomialSystem pencil;
  pencil.variables = other.variables;
  pencil.parameters = {"t_"};
  pencil.pool = system.pool;
  pencil.equations = PencilEquations(system, p_star, v, /*keep_parameters=*/false);
  ExprId ell = pool.Constant(-1.0);
  for (int k = 0; k < n; ++k) {
    if (a[k] != Complex(0.0)) ell = pool.Add(ell, pool.Mul(pool.Constant(a[k]), pool.Variable(k)));
  }
  pencil.equations.push_back(pool.Add(pool.Mul(ell, pool.Variable(n)), pool.Parameter(0)));
  const Evaluator pencil_evaluator(pencil);

  std::vector<VectorXc> points;
  for (const VectorXc& w : solutions) {
    VectorXc lifted(n + 1);
    lifted << w, Complex(0.0);
    points.push_back(lifted);
  }

  const Complex t1 = 0.5 * rng.ComplexNormal();
  const Complex t2 = 0.5 * rng.ComplexNormal();
  VectorXc t0v(1), t1v(1), t2v(1);
  t0v[0] = 0.0;
  t1v[0] = t1;
  t2v[0] = t2;
  // A failed path is tried again with stricter step control, first straight and then along
  // detours 0 -> t_mid -> t_end: the trace only needs the whole fibre at t_end, which does not
  // depend on the route (distinctness is checked below).
  constexpr int kDetours = 8;
  std::vector<Complex> detours;
  for (int d = 0; d < kDetours; ++d) detours.push_back(0.5 * rng.ComplexNormal());
  std::vector<VectorXc> at1, at2;
  std::vector<char> ok;
  const int threads = ResolveThreads(options.monodromy.threads);
  std::vector<std::unique_ptr<Tracker>> trackers, strict_trackers;
  for (int t = 0; t < threads; ++t) {
    trackers.push_back(std::make_unique<Tracker>(pencil_evaluator, options.monodromy.tracker));
    strict_trackers.push_back(
        std::make_unique<Tracker>(pencil_evaluator, options.monodromy.tracker.Stricter()));
  }
  std::atomic<std::int64_t> retried{0};
  std::int64_t pencil_paths = 0;
  // Tracks the pencil paths of points[begin, end) to t1 and t2.
  auto track_pencil = [&](std::size_t begin) {
    const std::size_t end = points.size();
    at1.resize(end);
    at2.resize(end);
    ok.resize(end, 0);
    ParallelFor(static_cast<int>(end - begin), threads, [&](int t, int i) {
      Tracker& tracker = *trackers[static_cast<std::size_t>(t)];
      Tracker& strict = *strict_trackers[static_cast<std::size_t>(t)];
      const std::size_t k = begin + static_cast<std::size_t>(i);
      PathResult r1 = tracker.Track(points[k], t0v, t1v);
      PathResult r2 = tracker.Track(points[k], t0v, t2v);
      for (PathResult* r : {&r1, &r2}) {
        if (r->status == PathStatus::kSuccess) continue;
        ++retried;
        const VectorXc& target = r == &r1 ? t1v : t2v;
        *r = strict.Track(points[k], t0v, target);
        for (int detour = 0; detour < kDetours && r->status != PathStatus::kSuccess; ++detour) {
          VectorXc mid(1);
          mid[0] = detours[static_cast<std::size_t>(detour)];
          PathResult first = strict.Track(points[k], t0v, mid);
          if (first.status != PathStatus::kSuccess) continue;
          *r = strict.Track(first.x, mid, target);
        }
      }
      if (r1.status == PathStatus::kSuccess && r2.status == PathStatus::kSuccess) {
        at1[k] = r1.x;
        at2[k] = r2.x;
        ok[k] = 1;
      }
    });
    pencil_paths += 2 * static_cast<std::int64_t>(end - begin);
  };
  // Appends the points of W′ not yet in `points` and returns the index of the first one to
  // track. A resumed search rebuilds its set from the representatives in order, so the points
  // tracked so far stay its first ones; should they not, every W′ point is taken again.
  auto add_other_points = [&]() {
    const SolutionSet& other_set = other_solver.solutions();
    const std::size_t w = solutions.size();
    std::size_t have = points.size() - w;
    for (std::size_t i = 0; i < have; ++i) {
      if (i >= static_cast<std::size_t>(other_set.num_points()) ||
          other_set.point(static_cast<int>(i)) != points[w + i]) {
        points.resize(w);  // W's pencil paths stay valid; track_pencil resizes the rest
        ok.resize(std::min(ok.size(), w));
        have = 0;
        break;
      }
    }
    const std::size_t first = points.size();
    for (int i = static_cast<int>(have); i < other_set.num_points(); ++i) {
      points.push_back(other_set.point(i));
    }
    return first;
  };
  add_other_points();
  track_pencil(0);

  std::int64_t jumps = 0;
  std::int64_t pencil_failures = 0;
  // Evaluates the test on every point tracked so far.
  auto evaluate = [&]() {
    jumps = 0;
    pencil_failures = 0;
    VectorXc sum0 = VectorXc::Zero(n + 1), sum1 = sum0, sum2 = sum0;
    double size = 0;
    double bending = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (!ok[k]) {
        ++pencil_failures;
        continue;
      }
      sum0 += points[k];
      sum1 += at1[k];
      sum2 += at2[k];
      size += std::max({points[k].norm(), at1[k].norm(), at2[k].norm()});
      bending += ((at2[k] - points[k]) - (t2 / t1) * (at1[k] - points[k])).norm();
    }
    // Endpoints of one fibre must be distinct; a collision means a path jumped.
    for (const std::vector<VectorXc>* fibre : {&at1, &at2}) {
      std::vector<std::pair<double, std::size_t>> keys;
      const VectorXc direction = RandomStream(options.seed, 0x5ee).ComplexNormalVector(n + 1);
      for (std::size_t k = 0; k < fibre->size(); ++k) {
        if (ok[k]) keys.emplace_back((direction.transpose() * (*fibre)[k])(0).real(), k);
      }
      std::sort(keys.begin(), keys.end());
      for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
        for (std::size_t j = i + 1; j < keys.size(); ++j) {
          const VectorXc& u = (*fibre)[keys[i].second];
          const VectorXc& w = (*fibre)[keys[j].second];
          const double radius = 1e-8 * std::max(1.0, u.norm());
          if (keys[j].first - keys[i].first > radius * direction.norm()) break;
          if ((u - w).norm() <= radius) ++jumps;
        }
      }
    }
    const VectorXc defect = (sum2 - sum0) - (t2 / t1) * (sum1 - sum0);
    result.residual = defect.norm() / std::max(size, 1e-300);
    result.bending_residual = defect.norm() / std::max(bending, 1e-300);
    result.passed = pencil_failures == 0 && jumps == 0 &&
                    result.residual < options.pass_threshold &&
                    result.bending_residual < options.pass_threshold;
  };
  evaluate();

  // A failing test whose paths all behaved says W or W′ is incomplete. The W′ search stopped on
  // odds, not proof, and looking further costs only its own loops and the pencil paths of the
  // points it adds, while the alternative is a failed certificate: search W′ again (as many
  // stale loops again) up to other_extra_looks times, and test again whenever it grew.
  for (int look = 0; look < options.other_extra_looks && !result.passed && pencil_failures == 0 &&
                     jumps == 0 && !(interrupt && interrupt->load());
       ++look) {
    MonodromyState state = other_solver.State();
    state.stale = 0;
    result.other_monodromy = other_solver.Resume(state, other_callbacks, interrupt);
    ++result.other_extra_looks;
    if (result.other_monodromy.termination == MonodromyTermination::kInterrupted) break;
    const std::size_t first = add_other_points();
    if (first == points.size()) continue;  // nothing new: W itself may be incomplete
    track_pencil(first);
    evaluate();
  }

  result.other_solutions = static_cast<std::int64_t>(points.size() - solutions.size());
  result.paths_tracked += result.other_monodromy.paths_tracked + pencil_paths;
  result.path_failures += result.other_monodromy.path_failures + pencil_failures;
  result.pencil_retries = retried.load();
  result.performed = true;
  if (jumps > 0) {
    result.message = std::to_string(jumps) + " pencil endpoints coincide (path jumping)";
  }
  if (pencil_failures > 0) {
    result.message = std::to_string(pencil_failures) + " pencil paths failed";
  }
  if (result.other_monodromy.termination == MonodromyTermination::kInterrupted) {
    result.message = "interrupted";
    result.passed = false;
  }
  return result;
}

}  // namespace synth
