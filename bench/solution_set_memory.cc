// Memory of a solution set and what saving it costs: fills a SolutionSet of the Watt I
// eight-pose system (70 unknowns, solutions in cognate pairs under Ω) with random points, then
// writes the checkpoint twice: streamed from the set (what synth does) and, for comparison,
// formatted in one string from a copied MonodromyState (an in-memory copy). Reports resident
// bytes per point and, for each write, its time and how much the peak resident size grew.
//
//   build/bench/solution_set_memory [points] [directory]
//
// points: solutions to store (default 1,700,000, i.e. 850,000 pairs); directory: where the
// checkpoint files go (default /tmp; each is about 3 KB per pair).
#include "src/core/random.h"
#include "src/io/checkpoint.h"
#include "src/io/file_util.h"
#include "src/mechanisms/watt1.h"
#include "src/solver/monodromy.h"
#include "src/solver/solution_set.h"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace {

// A field of /proc/self/status ("VmRSS", "VmHWM") in bytes.
long long StatusBytes(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::atoll(line.c_str() + field.size() + 1) * 1024;
  }
  return -1;
}

// Makes VmHWM start again from the current resident size (Linux ≥ 4.0).
void ResetPeak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double MiB(long long bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

}  // namespace

int main(int argc, char** argv) {
  using namespace synth;
  const long long points = argc > 1 ? std::atoll(argv[1]) : 1700000;
  const std::string directory = argc > 2 ? argv[2] : "/tmp";
  const Watt1Problem problem = BuildWatt1Problem(Watt1Variant::kEightPoses);
  const int n = problem.system.num_variables();
  RandomStream rng(1, 1);
  VectorXc p(problem.system.num_parameters());
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] = rng.ComplexNormal();

  SolutionSet set(problem.system, problem.symmetries, 1e-8, 1);
  const long long rss0 = StatusBytes("VmRSS");
  const auto t0 = std::chrono::steady_clock::now();
  // Points of log-uniform scale from 1 to 1e4, as the Watt I solutions (some have pivots far
  // away, most do not), and accuracies as the solver gives them: 1% known to only 1e-7 to 1e-6
  // relative, 0.5% to 1e-5 (condition estimates near 1e9 and 1e11). The lookups must depend on
  // neither.
  auto random_point = [&rng, n](VectorXc& x) {
    const double scale = std::pow(10.0, 4 * rng.Uniform());
    for (int i = 0; i < n; ++i) x[i] = scale * rng.ComplexNormal();
  };
  auto random_accuracy = [&rng]() {
    const double u = rng.Uniform();
    if (u < 0.01) return std::pow(10.0, -7 + rng.Uniform());
    return u < 0.015 ? 1e-5 : 0.0;
  };
  VectorXc x(n);
  while (set.num_points() < points) {
    random_point(x);
    set.InsertClass(x, p, random_accuracy());
  }
  const double insert_seconds = Seconds(t0);
  const long long rss1 = StatusBytes("VmRSS");
  const double per_point = static_cast<double>(rss1 - rss0) / static_cast<double>(set.num_points());
  std::printf("solution set: %d points in %d classes, %d unknowns, filled in %.1f s\n",
              set.num_points(), set.num_classes(), n, insert_seconds);
  std::printf("resident: %.0f MiB, %.0f bytes per point (the coordinates alone: %d)\n",
              MiB(rss1 - rss0), per_point, 16 * n);

  // Rank 0's share of each result at this size (docs/cluster-runs.md): the merge of a pass
  // classifies every endpoint (FindClass, and InsertClass when it is new) and groups the
  // starts by end class in a std::map. Known endpoints are perturbed by 1e-11 relative, as
  // two trackings of one solution differ.
  const int batch = 1000;
  const int rounds = 20;
  const int points_before = set.num_points();
  std::vector<VectorXc> known_points, new_points;
  for (int k = 0; k < batch * rounds; ++k) {
    const int i = static_cast<int>(rng.Uniform() * set.num_points()) % set.num_points();
    VectorXc y = set.point(i);
    for (int j = 0; j < n; ++j) y[j] += 1e-11 * std::abs(y[j]) * rng.ComplexNormal();
    known_points.push_back(y);
    random_point(x);
    new_points.push_back(x);
  }
  auto t_lookup = std::chrono::steady_clock::now();
  int found = 0;
  for (const VectorXc& y : known_points) found += set.FindClass(y, 1e-12) >= 0;
  const double lookup_ms = 1e3 * Seconds(t_lookup) / rounds;
  auto t_insert = std::chrono::steady_clock::now();
  int inserted = 0;
  for (const VectorXc& y : new_points) {
    if (set.FindClass(y, 1e-12) < 0) {
      set.InsertClass(y, p, 1e-12);
      ++inserted;
    }
  }
  const double insert_ms = 1e3 * Seconds(t_insert) / rounds;
  // The grouping of a pass over every class: its cost per 1000 starts.
  const int starts = set.num_classes();
  auto t_group = std::chrono::steady_clock::now();
  {
    std::map<int, std::vector<int>> by_class;
    for (int i = 0; i < starts; ++i) by_class[(i * 7919) % starts].push_back(i);
  }
  const double group_ms = 1e3 * Seconds(t_group) * batch / starts;
  std::printf(
      "per %d results at %d points: lookup of known points %.2f ms (%d of %d found), "
      "lookup and insertion of new classes %.2f ms (%d inserted), grouping by class %.2f ms\n",
      batch, points_before, lookup_ms, found, batch * rounds, insert_ms, inserted, group_ms);

  std::vector<LoopRecord> loops(20);
  MonodromyStateView view;
  view.base_parameters = &p;
  view.num_representatives = set.num_classes();
  view.representative = [&set](std::int64_t c) -> const VectorXc& {
    return set.representative(static_cast<int>(c));
  };
  view.loops = &loops;

  const std::string streamed = (std::filesystem::path(directory) / "streamed.ckpt").string();
  ResetPeak();
  long long before = StatusBytes("VmHWM");
  auto t1 = std::chrono::steady_clock::now();
  std::string error;
  if (!WriteCheckpoint(streamed, view, "bench", &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const double stream_seconds = Seconds(t1);
  const long long stream_peak = StatusBytes("VmHWM") - before;
  const auto file_bytes = std::filesystem::file_size(streamed);
  std::printf("streamed checkpoint: %.0f MiB file in %.1f s, peak resident +%.1f MiB\n",
              MiB(static_cast<long long>(file_bytes)), stream_seconds, MiB(stream_peak));
  std::filesystem::remove(streamed);

  const std::string copied = (std::filesystem::path(directory) / "copied.ckpt").string();
  ResetPeak();
  before = StatusBytes("VmHWM");
  t1 = std::chrono::steady_clock::now();
  {
    const MonodromyState state = view.ToState();
    if (!WriteFileAtomically(copied, FormatCheckpoint(state, "bench"), &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
  }
  const double copy_seconds = Seconds(t1);
  const long long copy_peak = StatusBytes("VmHWM") - before;
  std::printf("copied then formatted: %.1f s, peak resident +%.0f MiB\n", copy_seconds,
              MiB(copy_peak));
  std::printf("streaming/copy ratio: time %.2f, extra peak memory %.4f\n",
              stream_seconds / copy_seconds,
              copy_peak > 0 ? static_cast<double>(stream_peak) / copy_peak : 0.0);
  std::filesystem::remove(copied);
  return 0;
}
