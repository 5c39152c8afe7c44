#include "src/solver/trace_certificate.h"

#include "src/core/parallel_for.h"
#include "src/core/random.h"
#include "src/core/stopwatch.h"
#include "src/solver/evaluator.h"
#include "src/solver/linear_solver.h"
#include "src/solver/tracker.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

namespace synth {

std::string_view ToString(TraceTestStatus status) {
  switch (status) {
    case TraceTestStatus::kNotRun:
      return "not_run";
    case TraceTestStatus::kPassed:
      return "passed";
    case TraceTestStatus::kFailed:
      return "failed";
    case TraceTestStatus::kBudget:
      return "budget";
    case TraceTestStatus::kInterrupted:
      return "interrupted";
    case TraceTestStatus::kNoOtherStart:
      return "no_other_start";
  }
  return "not_run";
}

bool TraceTestOptions::Validate(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(pass_threshold > 0 && pass_threshold < 1)) return fail("pass_threshold must be in (0, 1)");
  if (other_extra_looks < 0) return fail("other_extra_looks must be >= 0");
  if (graph_cycles < 1) return fail("graph_cycles must be >= 1");
  if (graph_stale_min_paths < 0) return fail("graph_stale_min_paths must be >= 0");
  if (graph_max_cycles < graph_cycles) return fail("graph_max_cycles must be >= graph_cycles");
  if (pencil_redraws < 0) return fail("pencil_redraws must be >= 0");
  if (!(stop_recapture >= 0 && stop_recapture <= 1))
    return fail("stop_recapture must be in [0, 1]");
  if (!(budget_seconds >= 0) || std::isinf(budget_seconds)) {
    return fail("budget_seconds must be finite and >= 0");
  }
  return monodromy.Validate(why);
}

namespace {

using Clock = SteadyClock;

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

// The pencil's direction v and form ℓ(x) = Σ a_i x_{support_i} − 1.
struct Pencil {
  VectorXc v;
  std::vector<int> support;
  VectorXc a;  // one coefficient per support variable
  std::string direction;
  std::string form;
};

Pencil ChoosePencil(const PolynomialSystem& system, const VectorXc& p_star,
                    const std::vector<VectorXc>& solutions, const TraceTestOptions& options,
                    RandomStream& rng) {
  const int n = system.num_variables();
  const int m = system.num_parameters();
  Pencil pencil;
  // Direction v, scaled like p*.
  const double rms = p_star.norm() / std::sqrt(static_cast<double>(m));
  pencil.v = VectorXc::Zero(m);
  std::vector<int> moved = options.direction_parameters;
  if (moved.empty()) {
    for (int j = 0; j < m; ++j) moved.push_back(j);
    pencil.direction = "all";
  } else {
    for (int j : moved) {
      if (!pencil.direction.empty()) pencil.direction += ",";
      pencil.direction += system.parameters[static_cast<std::size_t>(j)];
    }
  }
  for (int j : moved) {
    pencil.v[j] = std::max({std::abs(p_star[j]), 0.1 * rms, 1e-8}) * rng.ComplexNormal();
  }
  // The form is scaled to the size of the solutions so that ℓ = 0 cuts through the region
  // where they live.
  const int s =
      options.form_variables.empty() ? n : static_cast<int>(options.form_variables.size());
  double mean_norm = 0;
  for (int i = 0; i < s; ++i) {
    pencil.support.push_back(options.form_variables.empty() ? i : options.form_variables[i]);
  }
  for (const VectorXc& w : solutions) {
    double squares = 0;
    for (int k : pencil.support) squares += std::norm(w[k]);
    mean_norm += std::sqrt(squares);
  }
  mean_norm = std::max(mean_norm / static_cast<double>(solutions.size()), 1e-8);
  pencil.a = VectorXc(s);
  for (int i = 0; i < s; ++i) pencil.a[i] = rng.ComplexNormal() / mean_norm;
  if (options.form_variables.empty()) {
    pencil.form = "random";
  } else {
    for (int k : pencil.support) {
      if (!pencil.form.empty()) pencil.form += ",";
      pencil.form += system.variables[static_cast<std::size_t>(k)];
    }
  }
  return pencil;
}

// H(x, λ; P, A) = [F(x; P + λ v); Σ A_i x_{support_i} − 1], based at (P, A) = (p*, a).
struct AuxiliaryFamily {
  PolynomialSystem system;
  VectorXc base;
};

AuxiliaryFamily MakeAuxiliaryFamily(const PolynomialSystem& system, const VectorXc& p_star,
                                    const Pencil& pencil) {
  ExpressionPool& pool = *system.pool;
  const int m = system.num_parameters();
  AuxiliaryFamily family;
  PolynomialSystem& other = family.system;
  other.variables = system.variables;
  other.variables.push_back("lambda_");
  other.parameters = system.parameters;
  for (int k : pencil.support) other.parameters.push_back("form_" + std::to_string(k));
  other.pool = system.pool;
  other.equations = PencilEquations(system, p_star, pencil.v, /*keep_parameters=*/true);
  ExprId form = pool.Constant(-1.0);
  for (std::size_t i = 0; i < pencil.support.size(); ++i) {
    form = pool.Add(
        form, pool.Mul(pool.Parameter(m + static_cast<int>(i)), pool.Variable(pencil.support[i])));
  }
  other.equations.push_back(form);
  family.base = VectorXc(m + static_cast<Eigen::Index>(pencil.support.size()));
  family.base << p_star, pencil.a;
  return family;
}

// A start point of H from a point w of W: (w, λ0) solves H at P0 = p* − λ0 v with the form's
// coefficients A0 = r/(r·w) on its support (so ℓ(w) = 0 there), for random λ0 and r. None when
// r·w vanishes.
struct OtherStart {
  VectorXc start;       // (w, λ0)
  VectorXc start_base;  // (P0, A0)
};

std::optional<OtherStart> OtherStartFrom(const VectorXc& w, const AuxiliaryFamily& family,
                                         const VectorXc& p_star, const Pencil& pencil,
                                         RandomStream& rng) {
  const int s = static_cast<int>(pencil.support.size());
  const Complex lambda0 = rng.ComplexNormal();
  const VectorXc r = rng.ComplexNormalVector(s);
  Complex dot = 0;
  for (int i = 0; i < s; ++i) dot += r[i] * w[pencil.support[static_cast<std::size_t>(i)]];
  if (std::abs(dot) < 1e-12 * std::max(1.0, w.norm())) return std::nullopt;
  OtherStart out;
  out.start.resize(w.size() + 1);
  out.start << w, lambda0;
  out.start_base.resize(family.base.size());
  out.start_base << p_star - lambda0 * pencil.v, r / dot;
  return out;
}

// One point of W′: the start from a point of W, tracked to the base (up to 10 tries).
std::optional<VectorXc> FindOtherStart(const AuxiliaryFamily& family, const VectorXc& p_star,
                                       const std::vector<VectorXc>& solutions, const Pencil& pencil,
                                       const TrackerOptions& tracker_options, RandomStream& rng,
                                       std::int64_t* paths) {
  const Evaluator evaluator(family.system);
  Tracker tracker(evaluator, tracker_options);
  for (int attempt = 0; attempt < 10; ++attempt) {
    const VectorXc& w = solutions[static_cast<std::size_t>(attempt) % solutions.size()];
    const std::optional<OtherStart> start = OtherStartFrom(w, family, p_star, pencil, rng);
    if (!start) continue;
    const PathResult path = tracker.Track(start->start, start->start_base, family.base);
    ++*paths;
    if (path.status == PathStatus::kSuccess) return path.x;
  }
  return std::nullopt;
}

// More starts for the W′ search, one path from each point w of W: (w, λ0) solves the auxiliary
// family at P0 = p* − λ0 v with the form's coefficients r/(r·w) on its support, and is
// tracked from there to the base, as FindOtherStart does for one. Each path is one segment,
// against the three of a loop path, and lands on some point of W′, so the first loops of the
// search, which would mostly grow the set, are replaced by #W cheaper paths. The random λ0 and
// r are drawn in order before the paths run, so the seeds do not depend on the threads.
std::vector<VectorXc> SeedOtherPoints(const AuxiliaryFamily& family, const VectorXc& p_star,
                                      const std::vector<VectorXc>& solutions, const Pencil& pencil,
                                      const TraceTestOptions& options, RandomStream& rng,
                                      std::int64_t* paths) {
  std::vector<std::optional<OtherStart>> starts;
  for (const VectorXc& w : solutions)
    starts.push_back(OtherStartFrom(w, family, p_star, pencil, rng));
  const int threads = ResolveThreads(options.monodromy.threads);
  const Evaluator evaluator(family.system);
  std::vector<std::unique_ptr<Tracker>> trackers;
  for (int t = 0; t < threads; ++t) {
    trackers.push_back(std::make_unique<Tracker>(evaluator, options.monodromy.tracker));
  }
  std::vector<VectorXc> ends(starts.size());
  ParallelFor(static_cast<int>(starts.size()), threads, [&](int t, int k) {
    const std::optional<OtherStart>& start = starts[static_cast<std::size_t>(k)];
    if (!start) return;
    const PathResult path =
        trackers[static_cast<std::size_t>(t)]->Track(start->start, start->start_base, family.base);
    if (path.status == PathStatus::kSuccess) ends[static_cast<std::size_t>(k)] = path.x;
  });
  *paths += static_cast<std::int64_t>(starts.size());
  std::vector<VectorXc> found;
  for (VectorXc& end : ends) {
    if (end.size() > 0) found.push_back(std::move(end));
  }
  return found;
}

// Pairs of the vectors that lie within 1e-8·max(1, ‖u‖) of each other: sorted by a random
// projection, so that only neighbours in that order are compared.
std::int64_t CoincidentPairs(const std::vector<const VectorXc*>& points, std::uint64_t seed,
                             std::uint64_t stream) {
  if (points.empty()) return 0;
  const VectorXc direction = RandomStream(seed, stream).ComplexNormalVector(points.front()->size());
  std::vector<std::pair<double, const VectorXc*>> keys;
  for (const VectorXc* point : points) {
    keys.emplace_back((direction.transpose() * *point)(0).real(), point);
  }
  std::sort(keys.begin(), keys.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::int64_t pairs = 0;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    for (std::size_t j = i + 1; j < keys.size(); ++j) {
      const VectorXc& u = *keys[i].second;
      const VectorXc& w = *keys[j].second;
      const double radius = 1e-8 * std::max(1.0, u.norm());
      if (keys[j].first - keys[i].first > radius * direction.norm()) break;
      if ((u - w).norm() <= radius) ++pairs;
    }
  }
  return pairs;
}

struct Verdict {
  bool passed = false;
  double residual = 0;
  double bending_residual = 0;
  std::int64_t failures = 0;
  std::int64_t jumps = 0;
  // With the trace over the form's support: pairs of points whose support coordinates
  // coincide, which would make the test speak for the support's image only.
  std::int64_t separation_collisions = 0;
};

// The pencil G(x, λ; t) = [F(x; p* + λ v); ℓ(x)·λ + t] over a growing list of points (W lifted
// to λ = 0 first, then W′ in the order of its search): every point is tracked from t = 0 to t1
// once, and the verdict is evaluated over all points tracked so far.
class PencilPaths {
 public:
  PencilPaths(const PolynomialSystem& system, const VectorXc& p_star, const Pencil& pencil,
              const std::vector<VectorXc>& solutions, const TraceTestOptions& options,
              RandomStream& rng)
      : n_(system.num_variables()),
        w_(solutions.size()),
        seed_(options.seed),
        pass_threshold_(options.pass_threshold),
        threads_(ResolveThreads(options.monodromy.threads)) {
    if (!options.form_assumption.empty() && static_cast<int>(pencil.support.size()) < n_) {
      traced_ = pencil.support;
      traced_.push_back(n_);  // λ
    }
    ExpressionPool& pool = *system.pool;
    PolynomialSystem g;
    g.variables = system.variables;
    g.variables.push_back("lambda_");
    g.parameters = {"t_"};
    g.pool = system.pool;
    g.equations = PencilEquations(system, p_star, pencil.v, /*keep_parameters=*/false);
    ExprId ell = pool.Constant(-1.0);
    for (std::size_t i = 0; i < pencil.support.size(); ++i) {
      const Complex c = pencil.a[static_cast<Eigen::Index>(i)];
      if (c != Complex(0.0)) {
        ell = pool.Add(ell, pool.Mul(pool.Constant(c), pool.Variable(pencil.support[i])));
      }
    }
    g.equations.push_back(pool.Add(pool.Mul(ell, pool.Variable(n_)), pool.Parameter(0)));
    evaluator_ = std::make_unique<Evaluator>(g);
    t1_ = 0.5 * rng.ComplexNormal();
    for (int d = 0; d < kDetours; ++d) detours_.push_back(0.5 * rng.ComplexNormal());
    for (int t = 0; t < threads_; ++t) {
      trackers_.push_back(std::make_unique<Tracker>(*evaluator_, options.monodromy.tracker));
      strict_.push_back(
          std::make_unique<Tracker>(*evaluator_, options.monodromy.tracker.Stricter()));
      tangent_workspaces_.push_back(std::make_unique<TangentWorkspace>(*evaluator_, n_ + 1));
    }
    for (const VectorXc& w : solutions) {
      VectorXc lifted(n_ + 1);
      lifted << w, Complex(0.0);
      points_.push_back(std::move(lifted));
    }
  }

  // Makes points after W equal the points of the W′ set (appending new ones). A resumed search
  // rebuilds its set from the representatives in order, so the points tracked so far stay its
  // first ones; should they not, every W′ point is taken again.
  void Sync(const SolutionSet& other) {
    std::size_t have = points_.size() - w_;
    for (std::size_t i = 0; i < have; ++i) {
      if (i >= static_cast<std::size_t>(other.num_points()) ||
          other.point(static_cast<int>(i)) != points_[w_ + i]) {
        points_.resize(w_);
        tracked_ = std::min(tracked_, w_);
        have = 0;
        break;
      }
    }
    for (int i = static_cast<int>(have); i < other.num_points(); ++i) {
      points_.push_back(other.point(i));
    }
  }

  // Tracks the pencil paths of the points not tracked yet, and takes each point's tangent
  // dy/dt at t = 0 from the implicit function theorem (J_y ẏ = −∂G/∂t), which replaces a
  // second path: the trace is linear exactly when T(t1) = T(0) + t1·T'(0) at a random t1.
  void TrackNew() {
    const std::size_t end = points_.size();
    if (tracked_ >= end) return;
    at1_.resize(end);
    tangent_.resize(end);
    ok_.resize(end, 0);
    const std::size_t begin = tracked_;
    VectorXc t0v(1), t1v(1);
    t0v[0] = 0.0;
    t1v[0] = t1_;
    ParallelFor(static_cast<int>(end - begin), threads_, [&](int t, int i) {
      Tracker& tracker = *trackers_[static_cast<std::size_t>(t)];
      Tracker& strict = *strict_[static_cast<std::size_t>(t)];
      const std::size_t k = begin + static_cast<std::size_t>(i);
      PathResult r1 = tracker.Track(points_[k], t0v, t1v);
      // A failed path is tried again with stricter step control, first straight and then along
      // detours 0 -> t_mid -> t1: the trace only needs the whole fibre at t1, which does not
      // depend on the route (distinctness is checked in Evaluate).
      if (r1.status != PathStatus::kSuccess) {
        ++retried_;
        r1 = strict.Track(points_[k], t0v, t1v);
        for (int detour = 0; detour < kDetours && r1.status != PathStatus::kSuccess; ++detour) {
          VectorXc mid(1);
          mid[0] = detours_[static_cast<std::size_t>(detour)];
          PathResult first = strict.Track(points_[k], t0v, mid);
          if (first.status != PathStatus::kSuccess) continue;
          r1 = strict.Track(first.x, mid, t1v);
        }
      }
      const bool tangent_ok = TangentAtZero(
          points_[k], t0v, *tangent_workspaces_[static_cast<std::size_t>(t)], tangent_[k]);
      ok_[k] = r1.status == PathStatus::kSuccess && tangent_ok;
      if (ok_[k]) at1_[k] = std::move(r1.x);
    });
    paths_ += static_cast<std::int64_t>(end - begin);
    tracked_ = end;
  }

  Verdict Evaluate() const {
    Verdict verdict;
    const int traced = traced_.empty() ? n_ + 1 : static_cast<int>(traced_.size());
    VectorXc sum0 = VectorXc::Zero(traced), sum1 = sum0, slope = sum0;
    VectorXc y0(traced), y1(traced), dy(traced);
    double size = 0;
    double bending = 0;
    for (std::size_t k = 0; k < tracked_; ++k) {
      if (!ok_[k]) {
        ++verdict.failures;
        continue;
      }
      if (traced_.empty()) {
        y0 = points_[k];
        y1 = at1_[k];
        dy = tangent_[k];
      } else {
        for (int i = 0; i < traced; ++i) {
          const int c = traced_[static_cast<std::size_t>(i)];
          y0[i] = points_[k][c];
          y1[i] = at1_[k][c];
          dy[i] = tangent_[k][c];
        }
      }
      sum0 += y0;
      sum1 += y1;
      slope += dy;
      size += std::max(y0.norm(), y1.norm());
      bending += ((y1 - y0) - t1_ * dy).norm();
    }
    verdict.separation_collisions = SupportCollisions();
    // The endpoints at t1 must be distinct; a collision means a path jumped.
    std::vector<const VectorXc*> ends;
    for (std::size_t k = 0; k < tracked_; ++k) {
      if (ok_[k]) ends.push_back(&at1_[k]);
    }
    verdict.jumps = CoincidentPairs(ends, seed_, 0x5ee);
    const VectorXc defect = (sum1 - sum0) - t1_ * slope;
    verdict.residual = defect.norm() / std::max(size, 1e-300);
    verdict.bending_residual = defect.norm() / std::max(bending, 1e-300);
    // The bending scale catches a missing point that is small beside the others, but when
    // every point moves almost linearly its total is itself near the rounding, and then the
    // bending residual is rounding over rounding (4e-9 for a complete dense quadratic set
    // whose residual was 1e-15). Below kRoundingResidual, a tenth of the smallest residual a
    // complete Alt set has shown, the defect is rounding on the size scale too, and the
    // bending scale is not asked: a missing point that small escapes either scale.
    const bool bent =
        verdict.bending_residual >= pass_threshold_ && verdict.residual >= kRoundingResidual;
    verdict.passed = verdict.failures == 0 && verdict.jumps == 0 &&
                     verdict.residual < pass_threshold_ && !bent &&
                     verdict.separation_collisions == 0;
    return verdict;
  }

  // What TangentAtZero works in, one per thread.
  struct TangentWorkspace {
    TangentWorkspace(const Evaluator& evaluator, int size)
        : ws(evaluator.MakeWorkspace()), f(size), dt(size), jacobian(size, size), lu(size) {}
    EvaluatorWorkspace ws;
    VectorXc f, dt;
    MatrixXc jacobian;
    DenseLuSolver lu;
  };

  // dy/dt at t = 0 of the pencil path through y (J_y ẏ = −∂G/∂t) into `tangent`; false when
  // J_y is singular or the solve is not accurate.
  bool TangentAtZero(const VectorXc& y, const VectorXc& t0, TangentWorkspace& w,
                     VectorXc& tangent) const {
    evaluator_->EvaluateWithJacobian(y.data(), t0.data(), w.f.data(), w.jacobian.data(), w.ws);
    evaluator_->EvaluateParameterJacobian(y.data(), t0.data(), w.dt.data(), w.ws);
    if (!w.jacobian.allFinite() || !w.lu.Factor(w.jacobian)) return false;
    tangent.resize(n_ + 1);
    w.lu.Solve(w.dt.data(), tangent.data(), /*negate=*/true);
    if (!tangent.allFinite()) return false;
    return (w.jacobian * tangent + w.dt).norm() <= 1e-8 * (1 + w.dt.norm());
  }

  // Pairs of points at t = 0 with the same traced coordinates (x_S, λ), counted when the
  // trace is over the form's support only.
  std::int64_t SupportCollisions() const {
    if (traced_.empty()) return 0;
    std::vector<VectorXc> images(tracked_, VectorXc(traced_.size()));
    std::vector<const VectorXc*> pointers;
    for (std::size_t k = 0; k < tracked_; ++k) {
      for (std::size_t i = 0; i < traced_.size(); ++i) {
        images[k][static_cast<Eigen::Index>(i)] = points_[k][traced_[i]];
      }
      pointers.push_back(&images[k]);
    }
    return CoincidentPairs(pointers, seed_, 0x5e9);
  }

  std::size_t num_points() const { return points_.size(); }
  std::int64_t paths() const { return paths_; }
  std::int64_t retried() const { return retried_.load(); }

 private:
  static constexpr int kDetours = 8;
  static constexpr double kRoundingResidual = 1e-14;
  int n_;
  std::size_t w_;
  std::uint64_t seed_;
  double pass_threshold_;
  int threads_;
  std::vector<int> traced_;  // coordinates the trace sums (form support and λ); empty = all
  std::unique_ptr<Evaluator> evaluator_;
  Complex t1_;
  std::vector<Complex> detours_;
  std::vector<std::unique_ptr<Tracker>> trackers_, strict_;
  std::vector<std::unique_ptr<TangentWorkspace>> tangent_workspaces_;
  std::vector<VectorXc> points_, at1_, tangent_;
  std::vector<char> ok_;
  std::size_t tracked_ = 0;
  std::int64_t paths_ = 0;
  std::atomic<std::int64_t> retried_{0};
};

bool Interrupted(const std::atomic<bool>* interrupt) { return interrupt && interrupt->load(); }

}  // namespace

TraceTestResult RunTraceTest(const PolynomialSystem& system, const VectorXc& p_star,
                             const std::vector<VectorXc>& solutions,
                             const TraceTestOptions& options,
                             const MonodromyCallbacks& other_callbacks,
                             const std::atomic<bool>* interrupt,
                             const std::vector<VectorXc>& known_other,
                             const GraphProgressCallback& graph_progress) {
  const Clock::time_point started = Clock::now();
  TraceTestResult result;
  result.solutions = static_cast<std::int64_t>(solutions.size());
  if (solutions.empty() || system.num_parameters() == 0) {
    result.message = solutions.empty() ? "no solutions to test" : "the system has no parameters";
    return result;
  }
  if (std::string why; !options.Validate(&why)) {
    result.message = "invalid options: " + why;
    return result;
  }
  RandomStream rng(options.seed, 0x7ace);
  const Pencil pencil = ChoosePencil(system, p_star, solutions, options, rng);
  result.direction = pencil.direction;
  result.form = pencil.form;
  if (static_cast<int>(pencil.support.size()) < system.num_variables()) {
    result.form_assumption = options.form_assumption;
  }
  const AuxiliaryFamily family = MakeAuxiliaryFamily(system, p_star, pencil);
  std::vector<VectorXc> other_starts = known_other;
  if (options.seed_from_solutions) {
    for (VectorXc& seed :
         SeedOtherPoints(family, p_star, solutions, pencil, options, rng, &result.paths_tracked)) {
      other_starts.push_back(std::move(seed));
    }
  }
  if (other_starts.empty()) {
    std::optional<VectorXc> start = FindOtherStart(
        family, p_star, solutions, pencil, options.monodromy.tracker, rng, &result.paths_tracked);
    if (start) other_starts.push_back(std::move(*start));
  }
  result.performed = true;
  if (other_starts.empty()) {
    result.status = TraceTestStatus::kNoOtherStart;
    result.message = "could not reach a point of the auxiliary set W'";
    return result;
  }
  auto pencil_paths =
      std::make_unique<PencilPaths>(system, p_star, pencil, solutions, options, rng);
  std::int64_t repencil_paths = 0;

  // A verdict that misses only on the bending scale, and narrowly (the residual passed, the
  // bending residual within a factor 100 of the threshold) is of the order of the rounding of
  // the points' own bending: a pencil with another t1 (below) measures it anew, before any
  // further look for W′.
  // A missing point bends the trace by about as much for any t1, so it fails that pencil too.
  auto narrow_miss = [&](const Verdict& v) {
    return v.failures == 0 && v.separation_collisions == 0 && v.residual < options.pass_threshold &&
           v.bending_residual < 100 * options.pass_threshold;
  };
  auto over_budget = [&]() {
    return options.budget_seconds > 0 && SecondsSince(started) > options.budget_seconds;
  };
  bool budget_hit = false;
  Verdict verdict;
  auto evaluate = [&](const SolutionSet& other) {
    pencil_paths->Sync(other);
    pencil_paths->TrackNew();
    verdict = pencil_paths->Evaluate();
    result.evaluated = true;
  };
  // A new t1 for every point so far (see narrow_miss); the verdict is the new pencil's.
  auto redraw = [&](const SolutionSet& other) {
    auto redrawn = std::make_unique<PencilPaths>(system, p_star, pencil, solutions, options, rng);
    repencil_paths += pencil_paths->paths();
    pencil_paths = std::move(redrawn);
    evaluate(other);
    ++result.pencil_redraws;
  };
  MonodromyCallbacks callbacks = other_callbacks;
  callbacks.on_loop = [&](const LoopRecord& record, const SolutionSet& other) {
    if (other_callbacks.on_loop && !other_callbacks.on_loop(record, other)) return false;
    if (over_budget()) {
      budget_hit = true;
      return false;
    }
    evaluate(other);
    // Lincoln–Petersen: #W′ ≈ S·E/R, so the share of W′ outside the S known points is about
    // 1 − R/E (E counts the endpoints of the paths that succeeded; a failed path says nothing
    // about W′).
    const bool near_complete = options.stop_recapture > 0 && record.ended > 0 &&
                               static_cast<double>(record.recaptured) >=
                                   options.stop_recapture * static_cast<double>(record.ended);
    if (near_complete && !verdict.passed && narrow_miss(verdict) &&
        result.pencil_redraws < options.pencil_redraws &&
        static_cast<std::int64_t>(pencil_paths->num_points()) <= options.pencil_redraw_max_points) {
      redraw(other);
    }
    if (verdict.passed && near_complete) {
      result.stopped_on_pass = true;
      return false;
    }
    if (over_budget()) {
      budget_hit = true;
      return false;
    }
    return true;
  };
  const SolutionSet* other_set = nullptr;
  std::unique_ptr<MonodromySolver> other_solver;
  std::unique_ptr<GraphSearch> graph;
  auto search_ended_early = [&]() {
    if (graph) {
      const GraphSearchEnd end = result.other_graph.end;
      if (end == GraphSearchEnd::kTimeLimit) budget_hit = true;
      return end == GraphSearchEnd::kInterrupted || budget_hit;
    }
    const MonodromyTermination t = result.other_monodromy.termination;
    if (t == MonodromyTermination::kTimeLimit) budget_hit = true;
    return t == MonodromyTermination::kInterrupted || budget_hit;
  };
  if (options.other_search == OtherSearch::kGraph) {
    GraphSearchOptions graph_options;
    graph_options.threads = options.monodromy.threads;
    graph_options.tracker = options.monodromy.tracker;
    graph_options.tolerance = options.monodromy.tolerance;
    graph_options.max_condition = options.monodromy.max_condition;
    graph_options.loop_scale_floor = options.monodromy.loop_scale_floor;
    graph_options.seed = options.monodromy.seed * 7919 + 0x9a4f;
    graph_options.cycles = options.graph_cycles;
    graph_options.max_cycles = options.graph_max_cycles;
    if (options.budget_seconds > 0) {
      graph_options.time_limit_seconds =
          std::max(options.budget_seconds - SecondsSince(started), 1e-3);
    }
    graph = std::make_unique<GraphSearch>(family.system, family.base, graph_options);
    std::int64_t last_known = 0;
    int stale_cycles = 0;
    // At each closure: a pass ends the search; a failure with every pencil path behaving says
    // W′ (or W) is short, and a larger graph (one more cycle) looks further; pencil failures
    // are for the redraws below.
    auto accept = [&](const SolutionSet& other) {
      if (over_budget()) {
        budget_hit = true;
        return true;
      }
      evaluate(other);
      if (!verdict.passed && narrow_miss(verdict) &&
          result.pencil_redraws < options.pencil_redraws &&
          static_cast<std::int64_t>(pencil_paths->num_points()) <=
              options.pencil_redraw_max_points) {
        redraw(other);
      }
      if (verdict.passed) {
        result.stopped_on_pass = true;
        return true;
      }
      if (verdict.failures > 0 || verdict.jumps > 0 || narrow_miss(verdict)) return true;
      // A short W makes every closure fail, and more cycles cannot help it: stop once
      // enough cycles in a row found no new point of W′, at least one, and as many as
      // graph_stale_min_paths paths of such cycles buy (2 paths per point per cycle), so
      // that small families, whose cycles move few points, still get many.
      const std::int64_t known = other.num_points();
      stale_cycles = known > last_known ? 0 : stale_cycles + 1;
      last_known = known;
      const double allowed =
          std::max(1.0, std::ceil(static_cast<double>(options.graph_stale_min_paths) /
                                  (2.0 * static_cast<double>(std::max<std::int64_t>(known, 1)))));
      if (stale_cycles >= allowed) return true;
      ++result.other_extra_looks;
      return false;
    };
    result.other_graph = graph->Run(other_starts, accept, graph_progress, interrupt);
    other_set = &graph->base_solutions();
    if (result.other_graph.end == GraphSearchEnd::kTimeLimit) budget_hit = true;
    result.other_monodromy.paths_tracked = result.other_graph.paths;
    result.other_monodromy.segments_tracked = result.other_graph.paths;
    result.other_monodromy.path_failures = result.other_graph.failures;
    if (result.other_graph.end == GraphSearchEnd::kInterrupted) {
      result.other_monodromy.termination = MonodromyTermination::kInterrupted;
    }
    // A closure that was not accepted for lack of cycles still has its verdict; none is owed
    // after a search cut short.
  } else {
    MonodromyOptions search_options = options.monodromy;
    // A probe with the same options walked the loops of this seed already: walking them again
    // from its points would find nothing new and count as stale.
    if (!known_other.empty()) search_options.seed = options.monodromy.seed * 7919 + 0x51ed;
    if (options.budget_seconds > 0) {
      const double left = options.budget_seconds - SecondsSince(started);
      search_options.time_limit_seconds = std::max(left, 1e-3);
    }
    other_solver = std::make_unique<MonodromySolver>(family.system, std::vector<SymmetryMap>{},
                                                     search_options);
    result.other_monodromy = other_solver->Solve(family.base, other_starts, callbacks, interrupt);
    other_set = &other_solver->solutions();
    if (!search_ended_early()) evaluate(*other_set);

    // A failing test whose paths all behaved says W or W′ is incomplete. The W′ search stopped
    // on odds, not proof, and looking further costs only its own loops and the pencil paths of
    // the points it adds, while the alternative is a failed certificate: search W′ again (as
    // many stale loops again) up to other_extra_looks times, and test again whenever it grew.
    for (int look = 0; look < options.other_extra_looks && !verdict.passed &&
                       !narrow_miss(verdict) && verdict.failures == 0 && verdict.jumps == 0 &&
                       !search_ended_early() && !Interrupted(interrupt);
         ++look) {
      MonodromyState state = other_solver->State();
      state.stale = 0;
      result.other_monodromy = other_solver->Resume(state, callbacks, interrupt);
      ++result.other_extra_looks;
      if (search_ended_early()) break;
      evaluate(*other_set);
    }
  }

  // Pencil paths that failed even on their detours leave the verdict open, not negative: a
  // pencil with another value t1 is another full test of the same W ∪ W′, and costs less than
  // the next round (more monodromy and a new W′ search). The search's own redraws count.
  while (result.pencil_redraws < options.pencil_redraws && !verdict.passed &&
         (verdict.failures > 0 || narrow_miss(verdict)) && verdict.jumps == 0 &&
         !search_ended_early() && !over_budget() && !Interrupted(interrupt) &&
         static_cast<std::int64_t>(pencil_paths->num_points()) <=
             options.pencil_redraw_max_points) {
    redraw(*other_set);
  }

  result.residual = verdict.residual;
  result.bending_residual = verdict.bending_residual;
  result.passed = verdict.passed;
  // The points of W′ found, whether or not the pencil reached them (a search cut short).
  result.other_solutions =
      other_set ? static_cast<std::int64_t>(other_set->num_points())
                : static_cast<std::int64_t>(pencil_paths->num_points() - solutions.size());
  result.paths_tracked +=
      result.other_monodromy.paths_tracked + pencil_paths->paths() + repencil_paths;
  result.path_failures += result.other_monodromy.path_failures + verdict.failures;
  result.pencil_retries = pencil_paths->retried();
  result.seconds = SecondsSince(started);
  result.status = verdict.passed ? TraceTestStatus::kPassed : TraceTestStatus::kFailed;
  if (verdict.jumps > 0) {
    result.message = std::to_string(verdict.jumps) + " pencil endpoints coincide (path jumping)";
  }
  if (verdict.failures > 0) {
    result.message = std::to_string(verdict.failures) + " pencil paths failed";
  }
  if (verdict.separation_collisions > 0) {
    result.message = std::to_string(verdict.separation_collisions) +
                     " pairs of points share the form's variables, which then do not determine "
                     "a solution; test with a random form (--trace-form random)";
  }
  if (result.other_monodromy.termination == MonodromyTermination::kInterrupted ||
      Interrupted(interrupt)) {
    result.status = TraceTestStatus::kInterrupted;
    result.message = "interrupted";
    result.passed = false;
  } else if (budget_hit && !result.passed) {
    result.status = TraceTestStatus::kBudget;
    result.message = "the time budget ran out after " + std::to_string(result.other_solutions) +
                     " points of W' (" +
                     (graph ? std::to_string(result.other_graph.paths) + " paths"
                            : std::to_string(result.other_monodromy.loops.size()) + " loops") +
                     ")";
  }
  return result;
}

OtherSolutionsProbe ProbeOtherSolutions(const PolynomialSystem& system, const VectorXc& p_star,
                                        const std::vector<VectorXc>& solutions,
                                        const TraceTestOptions& options,
                                        const OtherSolutionsProbeOptions& probe,
                                        const std::atomic<bool>* interrupt) {
  const Clock::time_point started = Clock::now();
  OtherSolutionsProbe out;
  if (solutions.empty() || system.num_parameters() == 0) return out;
  RandomStream rng(options.seed, 0x7ace);
  const Pencil pencil = ChoosePencil(system, p_star, solutions, options, rng);
  out.direction = pencil.direction;
  out.form = pencil.form;
  const AuxiliaryFamily family = MakeAuxiliaryFamily(system, p_star, pencil);
  std::int64_t paths = 0;
  const std::optional<VectorXc> start =
      FindOtherStart(family, p_star, solutions, pencil, options.monodromy.tracker, rng, &paths);
  if (!start) {
    out.seconds = SecondsSince(started);
    return out;
  }
  out.reached = true;
  MonodromyOptions search_options = options.monodromy;
  search_options.max_loops = probe.max_loops;
  search_options.time_limit_seconds = probe.max_seconds;
  MonodromyCallbacks callbacks;
  callbacks.on_loop = [&](const LoopRecord& record, const SolutionSet& known) {
    if (probe.abandon_above > 0 && known.num_points() > probe.abandon_above) {
      out.abandoned = true;
      return false;
    }
    return record.recaptured < probe.min_recaptured;
  };
  MonodromySolver solver(family.system, {}, search_options);
  out.search = solver.Solve(family.base, {*start}, callbacks, interrupt);
  out.search.paths_tracked += paths;
  const SolutionSet& found = solver.solutions();
  for (int i = 0; i < found.num_points(); ++i) out.points.push_back(found.point(i));
  out.seconds = SecondsSince(started);
  return out;
}

}  // namespace synth
