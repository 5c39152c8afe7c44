// Tracker benchmark: paths per second on one thread, mean steps per path, and the ratio of the
// time per path to (accepted steps × the cost of one evaluation with Jacobian plus one LU),
// everything measured in the same run.
//
//   build/bench/tracker_bench [--paths N] [--seed S]
#include "src/core/random.h"
#include "src/solver/evaluator.h"
#include "src/solver/linear_solver.h"
#include "src/solver/test_systems.h"
#include "src/solver/tracker.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace synth {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Time of one EvaluateWithJacobian + one LU factorization + one solve at a typical point.
double StepKernelSeconds(const Evaluator& evaluator, const VectorXc& x, const VectorXc& p) {
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  const int n = evaluator.num_variables();
  DenseLuSolver lu(n);
  VectorXc f(n), dx(n);
  MatrixXc jac(n, n);
  const int reps = 20000 / std::max(1, n / 4);
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r) {
    evaluator.EvaluateWithJacobian(x.data(), p.data(), f.data(), jac.data(), ws);
    lu.Factor(jac);
    lu.Solve(f, dx);
  }
  const auto t1 = Clock::now();
  return Seconds(t0, t1) / reps;
}

struct Report {
  std::string name;
  int unknowns = 0;
  int paths = 0;
  int failures = 0;
  double seconds = 0;
  double mean_accepted = 0;
  double mean_rejected = 0;
  double kernel_seconds = 0;
};

void Print(const Report& r) {
  const double per_path = r.seconds / r.paths;
  const double ratio = per_path / (r.mean_accepted * r.kernel_seconds);
  std::printf(
      "| %s | %d | %d | %d | %.0f | %.1f | %.1f | %.2f | %.3g | %.2f |\n", r.name.c_str(),
      r.unknowns, r.paths, r.failures, r.paths / r.seconds, r.mean_accepted, r.mean_rejected,
      per_path * 1e6, r.kernel_seconds * 1e6, ratio);
}

Report DenseQuadratic(int n, int max_paths, std::uint64_t seed) {
  const PolynomialSystem system = DenseQuadraticFamily(n);
  const Evaluator evaluator(system);
  Tracker tracker(evaluator);
  RandomStream rng(seed, 1);
  const VectorXc p0 = DenseQuadraticStartParameters(n, rng.ComplexNormal());
  const VectorXc p1 = rng.ComplexNormalVector(system.num_parameters());
  std::vector<VectorXc> starts = DenseQuadraticStartSolutions(n);
  if (static_cast<int>(starts.size()) > max_paths) starts.resize(static_cast<std::size_t>(max_paths));
  Report report;
  report.name = "dense quadratic n=" + std::to_string(n);
  report.unknowns = n;
  PathResult result;
  long accepted = 0, rejected = 0;
  VectorXc sample_x = starts[0];
  const auto t0 = Clock::now();
  for (const VectorXc& start : starts) {
    tracker.Track(start, p0, p1, result);
    if (result.status != PathStatus::kSuccess) ++report.failures;
    else sample_x = result.x;
    accepted += result.accepted_steps;
    rejected += result.rejected_steps;
  }
  const auto t1 = Clock::now();
  report.paths = static_cast<int>(starts.size());
  report.seconds = Seconds(t0, t1);
  report.mean_accepted = static_cast<double>(accepted) / report.paths;
  report.mean_rejected = static_cast<double>(rejected) / report.paths;
  report.kernel_seconds = StepKernelSeconds(evaluator, sample_x, p1);
  return report;
}

// Sparse chain system: each path is a parameter homotopy from a random start pair (random x0,
// constant terms solved so that x0 is a solution) to one fixed random target.
Report SparseChain(int n, int paths, std::uint64_t seed) {
  const PolynomialSystem system = SparseChainFamily(n);
  const Evaluator evaluator(system);
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  Tracker tracker(evaluator);
  RandomStream rng(seed, 2);
  const VectorXc p1 = rng.ComplexNormalVector(system.num_parameters());
  std::vector<std::pair<VectorXc, VectorXc>> starts;
  VectorXc f(n);
  for (int k = 0; k < paths; ++k) {
    VectorXc x0 = rng.ComplexNormalVector(n);
    VectorXc p0 = rng.ComplexNormalVector(system.num_parameters());
    for (int i = 0; i < n; ++i) p0[4 * i + 3] = 0.0;
    evaluator.Evaluate(x0.data(), p0.data(), f.data(), ws);
    for (int i = 0; i < n; ++i) p0[4 * i + 3] = -f[i];
    starts.emplace_back(x0, p0);
  }
  Report report;
  report.name = "sparse chain n=" + std::to_string(n);
  report.unknowns = n;
  PathResult result;
  long accepted = 0, rejected = 0;
  VectorXc sample_x = starts[0].first;
  const auto t0 = Clock::now();
  for (const auto& [x0, p0] : starts) {
    tracker.Track(x0, p0, p1, result);
    if (result.status != PathStatus::kSuccess) ++report.failures;
    else sample_x = result.x;
    accepted += result.accepted_steps;
    rejected += result.rejected_steps;
  }
  const auto t1 = Clock::now();
  report.paths = paths;
  report.seconds = Seconds(t0, t1);
  report.mean_accepted = static_cast<double>(accepted) / paths;
  report.mean_rejected = static_cast<double>(rejected) / paths;
  report.kernel_seconds = StepKernelSeconds(evaluator, sample_x, p1);
  return report;
}

}  // namespace
}  // namespace synth

int main(int argc, char** argv) {
  int paths = 1024;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--paths") == 0) paths = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  std::printf(
      "| system | unknowns | paths | failures | paths/s | accepted steps/path | rejected "
      "steps/path | µs/path | µs (eval+Jacobian+LU) | ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  synth::Print(synth::DenseQuadratic(10, paths, seed));
  synth::Print(synth::SparseChain(24, paths, seed));
  return 0;
}
