#include "src/refine/refine.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>

namespace synth {

std::string_view ToString(RefineTermination termination) {
  switch (termination) {
    case RefineTermination::kNotRun:
      return "NOT_RUN";
    case RefineTermination::kConvergence:
      return "CONVERGENCE";
    case RefineTermination::kNoConvergence:
      return "NO_CONVERGENCE";
    case RefineTermination::kFailure:
      return "FAILURE";
    case RefineTermination::kUserSuccess:
      return "USER_SUCCESS";
    case RefineTermination::kUserFailure:
      return "USER_FAILURE";
  }
  return "FAILURE";
}

RefineTermination RefineTerminationOf(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
      return RefineTermination::kConvergence;
    case ceres::NO_CONVERGENCE:
      return RefineTermination::kNoConvergence;
    case ceres::USER_SUCCESS:
      return RefineTermination::kUserSuccess;
    case ceres::USER_FAILURE:
      return RefineTermination::kUserFailure;
    default:
      return RefineTermination::kFailure;
  }
}
namespace {

template <typename T>
using Vec2 = Eigen::Matrix<T, 2, 1>;

using Point = std::array<double, 2>;  // storage of a planar unknown for Ceres

template <typename T>
Vec2<T> Load(const T* p) {
  return Vec2<T>(p[0], p[1]);
}

template <typename T>
Vec2<T> Constant(const Eigen::Vector2d& v) {
  return Vec2<T>(T(v.x()), T(v.y()));
}

template <typename T>
Vec2<T> Rotate(const T& angle, const Vec2<T>& v) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  return Vec2<T>(c * v[0] - s * v[1], s * v[0] + c * v[1]);
}

template <typename T>
T Length(const Vec2<T>& v) {
  using std::sqrt;
  return sqrt(v[0] * v[0] + v[1] * v[1]);
}

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

// The angle that turns u onto the direction of v, in (−π, π].
double AngleBetween(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return std::atan2(Cross(u, v), u.dot(v));
}

Eigen::Vector2d RotateBy(double angle, const Eigen::Vector2d& v) { return Rotate(angle, v); }

// Points X with |X − c1| = r1 and |X − c2| = r2 (a tangency within rounding gives the same point
// twice).
std::vector<Eigen::Vector2d> CircleIntersections(const Eigen::Vector2d& c1, double r1,
                                                 const Eigen::Vector2d& c2, double r2) {
  const Eigen::Vector2d delta = c2 - c1;
  const double d = delta.norm();
  if (!(d > 0)) return {};
  const double along = (r1 * r1 - r2 * r2 + d * d) / (2 * d);
  double h2 = r1 * r1 - along * along;
  if (h2 < 0) {
    if (h2 < -1e-12 * (r1 * r1 + r2 * r2)) return {};
    h2 = 0;
  }
  const double h = std::sqrt(h2);
  const Eigen::Vector2d u = delta / d;
  const Eigen::Vector2d base = c1 + along * u;
  const Eigen::Vector2d normal(-u.y(), u.x());
  return {base + h * normal, base - h * normal};
}

// The map z' = (z − centre)/scale into the coordinates the problems are solved in.
struct Normalisation {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double scale = 1;

  Eigen::Vector2d ToLocal(const Eigen::Vector2d& z) const { return (z - centre) / scale; }
  Eigen::Vector2d ToWorld(const Eigen::Vector2d& z) const { return centre + scale * z; }
  Point LocalPoint(const Eigen::Vector2d& z) const {
    const Eigen::Vector2d local = ToLocal(z);
    return {local.x(), local.y()};
  }
  Eigen::Vector2d WorldPoint(const Point& p) const { return ToWorld(Eigen::Vector2d(p[0], p[1])); }
};

Normalisation MakeNormalisation(const std::vector<Eigen::Vector2d>& task_points,
                                std::span<const Eigen::Vector2d> joints) {
  Normalisation n;
  for (const Eigen::Vector2d& p : task_points) n.centre += p;
  n.centre /= static_cast<double>(task_points.size());
  double radius = 0;
  for (const Eigen::Vector2d& p : task_points) radius = std::max(radius, (p - n.centre).norm());
  for (const Eigen::Vector2d& p : joints) radius = std::max(radius, (p - n.centre).norm());
  n.scale = radius > 0 && std::isfinite(radius) ? radius : 1.0;
  return n;
}

bool AllFinite(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

bool AllFinite(std::span<const Eigen::Vector2d> points) {
  return std::all_of(points.begin(), points.end(),
                     [](const Eigen::Vector2d& p) { return AllFinite(p); });
}

void SetFailure(RefineSummary& summary, std::string message) {
  summary.termination = RefineTermination::kFailure;
  summary.message = std::move(message);
}

// What every refinement checks first: valid options and at least `needed` tasks (`what`
// names them, e.g. "task points"). On failure the summary says why.
template <typename Options>
bool CheckInputs(const Options& options, int tasks, int needed, const std::string& what,
                 RefineSummary& summary) {
  std::string why;
  if (!options.Validate(&why)) {
    SetFailure(summary, "options: " + why);
    return false;
  }
  if (tasks < needed) {
    SetFailure(summary, "needs at least " + std::to_string(needed) + " " + what + ", got " +
                            std::to_string(tasks));
    return false;
  }
  return true;
}

double MaxAbsResidual(ceres::Problem& problem) {
  double cost = 0;
  std::vector<double> residuals;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals, nullptr, nullptr);
  double largest = 0;
  for (double r : residuals) largest = std::max(largest, std::abs(r));
  return largest;
}

// ---- four-bar ---------------------------------------------------------------------------

// One configuration of a four-bar: the crank angle and the coupler rotation from
// configuration 0.
struct FourBarConfiguration {
  double crank = 0;
  Complex theta = 1;
};

// The configuration of `m` whose coupler point is nearest `point`: inverse kinematics when the
// crank circle meets the circle of radius |P0 − C0| about the point (the assembly that best
// closes the rocker), otherwise a scan of the crank angle over both assemblies.
FourBarConfiguration NearestConfiguration(const MadeUpFourBar& m, const Eigen::Vector2d& point) {
  const Complex c0(m.C0.x(), m.C0.y()), p0(m.P0.x(), m.P0.y()), a(m.A.x(), m.A.y());
  FourBarConfiguration best;
  if (const std::optional<Complex> theta = FindCouplerRotation(m, point, 1e300)) {
    best.theta = *theta;
    const Complex c = Complex(point.x(), point.y()) - *theta * (p0 - c0);
    best.crank = std::arg((c - a) / (c0 - a));
    return best;
  }
  const double coupler = (m.D0 - m.C0).norm();
  const double rocker = (m.D0 - m.B).norm();
  double best_distance = std::numeric_limits<double>::infinity();
  constexpr int kSteps = 720;
  for (int k = 0; k < kSteps; ++k) {
    const double t = 2 * std::numbers::pi * k / kSteps;
    const Eigen::Vector2d c = m.A + RotateBy(t, m.C0 - m.A);
    for (const Eigen::Vector2d& d : CircleIntersections(c, coupler, m.B, rocker)) {
      const double turn = AngleBetween(m.D0 - m.C0, d - c);
      const double distance = (c + RotateBy(turn, m.P0 - m.C0) - point).norm();
      if (distance < best_distance) {
        best_distance = distance;
        best.crank = t;
        best.theta = std::polar(1.0, turn);
      }
    }
  }
  return best;
}

// r_j = |C_j − A| − |C0 − A|, s_j = |D_j − B| − |D0 − B| with the coupler point at P_j.
struct FourBarPointResidual {
  Eigen::Vector2d p0, pj;

  template <typename T>
  bool operator()(const T* a_ptr, const T* b_ptr, const T* c0_ptr, const T* d0_ptr, const T* phi,
                  T* residual) const {
    const Vec2<T> a = Load(a_ptr), b = Load(b_ptr), c0 = Load(c0_ptr), d0 = Load(d0_ptr);
    const Vec2<T> P0 = Constant<T>(p0), Pj = Constant<T>(pj);
    const Vec2<T> cj = Pj + Rotate(phi[0], Vec2<T>(c0 - P0));
    const Vec2<T> dj = Pj + Rotate(phi[0], Vec2<T>(d0 - P0));
    residual[0] = Length(Vec2<T>(cj - a)) - Length(Vec2<T>(c0 - a));
    residual[1] = Length(Vec2<T>(dj - b)) - Length(Vec2<T>(d0 - b));
    return true;
  }
};

// Coupler point residual P0 − X_0 of configuration 0.
struct FitFirstPointResidual {
  Eigen::Vector2d x0;

  template <typename T>
  bool operator()(const T* p0_ptr, T* residual) const {
    residual[0] = p0_ptr[0] - T(x0.x());
    residual[1] = p0_ptr[1] - T(x0.y());
    return true;
  }
};

// Coupler point residual P_j − X_j and weighted rocker closure of configuration (t_j, φ_j).
struct FitPointResidual {
  Eigen::Vector2d xj;
  const double* weight = nullptr;  // the current stage's closure weight

  template <typename T>
  bool operator()(const T* a_ptr, const T* b_ptr, const T* c0_ptr, const T* d0_ptr, const T* p0_ptr,
                  const T* pose, T* residual) const {
    const Vec2<T> a = Load(a_ptr), b = Load(b_ptr), c0 = Load(c0_ptr), d0 = Load(d0_ptr);
    const Vec2<T> p0 = Load(p0_ptr);
    const Vec2<T> cj = a + Rotate(pose[0], Vec2<T>(c0 - a));
    const Vec2<T> dj = cj + Rotate(pose[1], Vec2<T>(d0 - c0));
    const Vec2<T> pj = cj + Rotate(pose[1], Vec2<T>(p0 - c0));
    residual[0] = pj[0] - T(xj.x());
    residual[1] = pj[1] - T(xj.y());
    residual[2] = T(*weight) * (Length(Vec2<T>(dj - b)) - Length(Vec2<T>(d0 - b)));
    return true;
  }
};

// ---- Watt I -------------------------------------------------------------------------------

// The loops L1_j, L2_j, L3_j of pose j in real coordinates; `turn` = φ_j − φ_1.
struct Watt1PoseResidual {
  Eigen::Vector2d p1, pj;
  double turn = 0;

  template <typename T>
  bool operator()(const T* a_ptr, const T* b_ptr, const T* c_ptr, const T* d_ptr, const T* e_ptr,
                  const T* f_ptr, const T* g_ptr, const T* theta, T* residual) const {
    const Vec2<T> a = Load(a_ptr), b = Load(b_ptr), c = Load(c_ptr), d = Load(d_ptr);
    const Vec2<T> e = Load(e_ptr), f = Load(f_ptr), g = Load(g_ptr);
    const Vec2<T> P1 = Constant<T>(p1), Pj = Constant<T>(pj);
    const T task_turn(turn);
    const Vec2<T> f_task = Pj + Rotate(task_turn, Vec2<T>(f - P1));
    const Vec2<T> g_task = Pj + Rotate(task_turn, Vec2<T>(g - P1));
    const Vec2<T> l1 =
        a + Rotate(theta[0], Vec2<T>(c - a)) + Rotate(theta[2], Vec2<T>(f - c)) - f_task;
    const Vec2<T> l2 =
        b + Rotate(theta[1], Vec2<T>(d - b)) + Rotate(theta[2], Vec2<T>(f - d)) - f_task;
    const Vec2<T> l3 =
        a + Rotate(theta[0], Vec2<T>(e - a)) + Rotate(theta[3], Vec2<T>(g - e)) - g_task;
    residual[0] = l1[0];
    residual[1] = l1[1];
    residual[2] = l2[0];
    residual[3] = l2[1];
    residual[4] = l3[0];
    residual[5] = l3[1];
    return true;
  }
};

}  // namespace

bool RefineOptions::Validate(std::string* why) const {
  auto fail = [why](const char* field, const char* expected) {
    if (why) *why = std::string(field) + " must be " + expected;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations", ">= 1");
  if (!(function_tolerance >= 0)) return fail("function_tolerance", ">= 0");
  if (!(gradient_tolerance >= 0)) return fail("gradient_tolerance", ">= 0");
  if (!(parameter_tolerance >= 0)) return fail("parameter_tolerance", ">= 0");
  if (num_threads < 1) return fail("num_threads", ">= 1");
  return true;
}

bool FourBarFitOptions::Validate(std::string* why) const {
  if (!(closure_weight > 0 && std::isfinite(closure_weight))) {
    if (why) *why = "closure_weight must be finite and > 0";
    return false;
  }
  if (!(initial_closure_weight > 0 && initial_closure_weight <= closure_weight)) {
    if (why) *why = "initial_closure_weight must be in (0, closure_weight]";
    return false;
  }
  if (!(closure_weight_growth > 1 && std::isfinite(closure_weight_growth))) {
    if (why) *why = "closure_weight_growth must be finite and > 1";
    return false;
  }
  std::string solver_why;
  if (!solver.Validate(&solver_why)) {
    if (why) *why = "solver." + solver_why;
    return false;
  }
  return true;
}

bool RefineSummary::converged() const {
  return termination == RefineTermination::kConvergence ||
         termination == RefineTermination::kUserSuccess;
}

std::string RefineSummary::BriefReport() const {
  std::ostringstream out;
  out << "refine: " << ToString(termination) << ", " << iterations << " iterations, "
      << num_parameters << " parameters, " << num_residuals << " residuals, max residual "
      << initial_max_residual << " -> " << max_residual << " (" << relative_residual
      << " relative), " << seconds << " s";
  if (!message.empty()) out << "; " << message;
  return out.str();
}

FourBarRefineResult RefineFourBar(const MadeUpFourBar& initial,
                                  const std::vector<Eigen::Vector2d>& points, FixedPivots fixed,
                                  const RefineOptions& options,
                                  std::span<const Complex> initial_rotations) {
  FourBarRefineResult result;
  result.linkage = initial;
  RefineSummary& summary = result.summary;
  const int n = static_cast<int>(points.size());
  if (!CheckInputs(options, n, 2, "task points", summary)) return result;
  if (!initial_rotations.empty() && static_cast<int>(initial_rotations.size()) != n - 1) {
    SetFailure(summary, "needs " + std::to_string(n - 1) + " initial rotations, got " +
                            std::to_string(initial_rotations.size()));
    return result;
  }
  const std::array<Eigen::Vector2d, 5> joints = {initial.A, initial.B, initial.C0, initial.D0,
                                                 initial.P0};
  if (!AllFinite(points) || !AllFinite(joints)) {
    SetFailure(summary, "task points and initial joints must be finite");
    return result;
  }

  std::vector<double> phi(static_cast<std::size_t>(n - 1));
  for (int j = 1; j < n; ++j) {
    phi[j - 1] = initial_rotations.empty()
                     ? std::arg(NearestConfiguration(initial, points[j]).theta)
                     : std::arg(initial_rotations[j - 1]);
  }

  const Normalisation norm = MakeNormalisation(points, joints);
  Point a = norm.LocalPoint(initial.A), b = norm.LocalPoint(initial.B);
  Point c0 = norm.LocalPoint(initial.C0), d0 = norm.LocalPoint(initial.D0);
  const Eigen::Vector2d p0 = norm.ToLocal(points[0]);
  ceres::Problem problem;
  for (int j = 1; j < n; ++j) {
    auto* cost = new ceres::AutoDiffCostFunction<FourBarPointResidual, 2, 2, 2, 2, 2, 1>(
        new FourBarPointResidual{p0, norm.ToLocal(points[j])});
    problem.AddResidualBlock(cost, nullptr, a.data(), b.data(), c0.data(), d0.data(), &phi[j - 1]);
  }
  if (fixed.A) problem.SetParameterBlockConstant(a.data());
  if (fixed.B) problem.SetParameterBlockConstant(b.data());

  summary.scale = norm.scale;
  summary.initial_max_residual = norm.scale * MaxAbsResidual(problem);
  SolveRefinement(options, problem, summary);
  summary.max_residual = norm.scale * MaxAbsResidual(problem);
  summary.relative_residual = summary.max_residual / norm.scale;

  if (!fixed.A) result.linkage.A = norm.WorldPoint(a);
  if (!fixed.B) result.linkage.B = norm.WorldPoint(b);
  result.linkage.C0 = norm.WorldPoint(c0);
  result.linkage.D0 = norm.WorldPoint(d0);
  result.linkage.P0 = points[0];
  result.coupler_rotations.clear();
  for (double angle : phi) result.coupler_rotations.push_back(std::polar(1.0, angle));
  return result;
}

FourBarFitResult FitFourBar(const MadeUpFourBar& initial,
                            const std::vector<Eigen::Vector2d>& points, FixedPivots fixed,
                            const FourBarFitOptions& options) {
  FourBarFitResult result;
  result.linkage = initial;
  RefineSummary& summary = result.summary;
  const int n = static_cast<int>(points.size());
  if (!CheckInputs(options, n, 9 - 2 * fixed.count(), "task points", summary)) return result;
  const std::array<Eigen::Vector2d, 5> joints = {initial.A, initial.B, initial.C0, initial.D0,
                                                 initial.P0};
  if (!AllFinite(points) || !AllFinite(joints)) {
    SetFailure(summary, "task points and initial joints must be finite");
    return result;
  }

  std::vector<std::array<double, 2>> poses(static_cast<std::size_t>(n - 1));
  for (int j = 1; j < n; ++j) {
    const FourBarConfiguration configuration = NearestConfiguration(initial, points[j]);
    poses[j - 1] = {configuration.crank, std::arg(configuration.theta)};
  }

  const Normalisation norm = MakeNormalisation(points, joints);
  Point a = norm.LocalPoint(initial.A), b = norm.LocalPoint(initial.B);
  Point c0 = norm.LocalPoint(initial.C0), d0 = norm.LocalPoint(initial.D0);
  Point p0 = norm.LocalPoint(initial.P0);
  double weight = options.initial_closure_weight;
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FitFirstPointResidual, 2, 2>(
                               new FitFirstPointResidual{norm.ToLocal(points[0])}),
                           nullptr, p0.data());
  for (int j = 1; j < n; ++j) {
    auto* cost = new ceres::AutoDiffCostFunction<FitPointResidual, 3, 2, 2, 2, 2, 2, 2>(
        new FitPointResidual{norm.ToLocal(points[j]), &weight});
    problem.AddResidualBlock(cost, nullptr, a.data(), b.data(), c0.data(), d0.data(), p0.data(),
                             poses[j - 1].data());
  }
  if (fixed.A) problem.SetParameterBlockConstant(a.data());
  if (fixed.B) problem.SetParameterBlockConstant(b.data());

  // Point distances and the largest closure error of the current unknowns, world units.
  auto measure = [&](std::vector<double>* errors, double* max_closure) {
    errors->assign(static_cast<std::size_t>(n), 0.0);
    *max_closure = 0;
    const Eigen::Vector2d A(a[0], a[1]), B(b[0], b[1]), C0(c0[0], c0[1]), D0(d0[0], d0[1]);
    const Eigen::Vector2d P0(p0[0], p0[1]);
    (*errors)[0] = norm.scale * (P0 - norm.ToLocal(points[0])).norm();
    for (int j = 1; j < n; ++j) {
      const std::array<double, 2>& pose = poses[j - 1];
      const Eigen::Vector2d cj = A + RotateBy(pose[0], C0 - A);
      const Eigen::Vector2d dj = cj + RotateBy(pose[1], D0 - C0);
      const Eigen::Vector2d pj = cj + RotateBy(pose[1], P0 - C0);
      (*errors)[j] = norm.scale * (pj - norm.ToLocal(points[j])).norm();
      *max_closure =
          std::max(*max_closure, norm.scale * std::abs((dj - B).norm() - (D0 - B).norm()));
    }
  };

  std::vector<double> errors;
  double max_closure = 0;
  measure(&errors, &max_closure);
  summary.scale = norm.scale;
  summary.initial_max_residual = *std::max_element(errors.begin(), errors.end());
  for (bool last = false; !last; weight *= options.closure_weight_growth) {
    last = weight >= options.closure_weight;
    if (last) weight = options.closure_weight;
    RefineSummary stage;
    SolveRefinement(options.solver, problem, stage);
    ++result.stages;
    summary.termination = stage.termination;
    summary.message = stage.message;
    summary.iterations += stage.iterations;
    summary.num_parameters = stage.num_parameters;
    summary.num_residuals = stage.num_residuals;
    if (result.stages == 1) summary.initial_cost = stage.initial_cost;
    summary.final_cost = stage.final_cost;
    summary.seconds += stage.seconds;
    if (stage.termination == RefineTermination::kFailure) break;
  }
  measure(&errors, &max_closure);

  double sum_squares = 0;
  for (double e : errors) sum_squares += e * e;
  result.errors = errors;
  result.max_error = *std::max_element(errors.begin(), errors.end());
  result.rms_error = std::sqrt(sum_squares / n);
  result.max_closure_error = max_closure;
  summary.max_residual = result.max_error;
  summary.relative_residual = result.max_error / norm.scale;

  if (!fixed.A) result.linkage.A = norm.WorldPoint(a);
  if (!fixed.B) result.linkage.B = norm.WorldPoint(b);
  result.linkage.C0 = norm.WorldPoint(c0);
  result.linkage.D0 = norm.WorldPoint(d0);
  result.linkage.P0 = norm.WorldPoint(p0);
  result.crank_angles = {0.0};
  result.coupler_rotations = {Complex(1.0)};
  for (const std::array<double, 2>& pose : poses) {
    result.crank_angles.push_back(pose[0]);
    result.coupler_rotations.push_back(std::polar(1.0, pose[1]));
  }
  return result;
}

Watt1RefineResult RefineWatt1(const Watt1JointPositions& joints, const std::vector<Pose2>& poses,
                              FixedPivots fixed,
                              const std::vector<Watt1Rotations>& initial_rotations,
                              const RefineOptions& options) {
  Watt1RefineResult result;
  result.joints = joints;
  result.rotations = initial_rotations;
  RefineSummary& summary = result.summary;
  const int n = static_cast<int>(poses.size());
  if (!CheckInputs(options, n, 2, "task poses", summary)) return result;
  if (static_cast<int>(initial_rotations.size()) != n) {
    SetFailure(summary, "needs one initial rotation entry per pose (" + std::to_string(n) +
                            "), got " + std::to_string(initial_rotations.size()));
    return result;
  }
  std::vector<Eigen::Vector2d> positions;
  bool finite = AllFinite(joints);
  for (const Pose2& pose : poses) {
    positions.push_back(pose.position);
    finite = finite && AllFinite(pose.position) && std::isfinite(pose.angle);
  }
  for (const Watt1Rotations& r : initial_rotations) {
    finite = finite && std::all_of(r.begin(), r.end(), [](double v) { return std::isfinite(v); });
  }
  if (!finite) {
    SetFailure(summary, "joints, poses and initial rotations must be finite");
    return result;
  }

  const Normalisation norm = MakeNormalisation(positions, joints);
  std::array<Point, kWatt1NumJoints> x;
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = norm.LocalPoint(joints[k]);
  std::vector<Watt1Rotations> theta(initial_rotations.begin() + 1, initial_rotations.end());
  const Eigen::Vector2d p1 = norm.ToLocal(poses[0].position);
  ceres::Problem problem;
  for (int j = 1; j < n; ++j) {
    auto* cost = new ceres::AutoDiffCostFunction<Watt1PoseResidual, 6, 2, 2, 2, 2, 2, 2, 2, 4>(
        new Watt1PoseResidual{p1, norm.ToLocal(poses[j].position),
                              poses[j].angle - poses[0].angle});
    problem.AddResidualBlock(cost, nullptr, x[0].data(), x[1].data(), x[2].data(), x[3].data(),
                             x[4].data(), x[5].data(), x[6].data(), theta[j - 1].data());
  }
  if (fixed.A) problem.SetParameterBlockConstant(x[0].data());
  if (fixed.B) problem.SetParameterBlockConstant(x[1].data());

  summary.scale = norm.scale;
  summary.initial_max_residual = norm.scale * MaxAbsResidual(problem);
  SolveRefinement(options, problem, summary);
  summary.max_residual = norm.scale * MaxAbsResidual(problem);
  summary.relative_residual = summary.max_residual / norm.scale;

  for (std::size_t k = 0; k < x.size(); ++k) {
    const bool kept = (k == 0 && fixed.A) || (k == 1 && fixed.B);
    if (!kept) result.joints[k] = norm.WorldPoint(x[k]);
  }
  result.rotations.assign(1, Watt1Rotations{0, 0, 0, 0});
  result.rotations.insert(result.rotations.end(), theta.begin(), theta.end());
  return result;
}

void SolveRefinement(const RefineOptions& options, ceres::Problem& problem,
                     RefineSummary& summary) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.num_threads = options.num_threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary result;
  ceres::Solve(solver, &problem, &result);
  summary.termination = RefineTerminationOf(result.termination_type);
  summary.message = result.message;
  summary.iterations = result.num_successful_steps + result.num_unsuccessful_steps;
  summary.num_parameters = result.num_parameters_reduced;
  summary.num_residuals = result.num_residuals_reduced;
  summary.initial_cost = result.initial_cost;
  summary.final_cost = result.final_cost;
  summary.seconds = result.total_time_in_seconds;
}

RefineOptions PolishingOptions(RefineOptions options) {
  options.max_iterations = std::max(options.max_iterations, 200);
  options.function_tolerance = std::min(options.function_tolerance, 1e-20);
  options.gradient_tolerance = std::min(options.gradient_tolerance, 1e-20);
  options.parameter_tolerance = std::min(options.parameter_tolerance, 1e-18);
  return options;
}

}  // namespace synth
