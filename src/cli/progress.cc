#include "src/cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace synth::cli {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char text[32];
  if (s < 60) {
    std::snprintf(text, sizeof text, "%llds", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof text, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  }
  return text;
}

double RemainingMonodromySeconds(const EtaInputs& in) {
  if (!(in.estimate > 0) || !(in.paths_per_second > 0) || !std::isfinite(in.estimate)) {
    return std::nan("");
  }
  double known = static_cast<double>(std::max<std::int64_t>(in.known, 1));
  const double total = std::max(in.estimate, known);
  double paths = static_cast<double>(std::max<std::int64_t>(in.paths_left_in_loop, 0));
  // Growth loops: K paths each, K(1 − K/N) of them new. The expected growth slows to nothing
  // near N; stop once less than half a class is missing (and after enough loops for any N).
  constexpr int kMaxLoops = 1000;
  for (int loop = 0; loop < kMaxLoops && total - known >= 0.5; ++loop) {
    paths += known;
    known += known * (1 - known / total);
  }
  paths += std::max(in.stale_loops * total, static_cast<double>(in.stale_min_paths));
  return paths / in.paths_per_second;
}

std::string FormatEstimate(const Estimate& e, std::int64_t known) {
  if (!e.available) return "n/a";
  const double floor = static_cast<double>(known);
  const double value = std::max(e.value, floor);
  char buffer[128];
  if (e.interval_caveat != nullptr) {
    // An interval that would cover the count far less often than it claims is not printed.
    std::snprintf(buffer, sizeof buffer, "%.0f (no interval: %s)", value, e.interval_caveat);
  } else if (std::isfinite(e.high)) {
    std::snprintf(buffer, sizeof buffer, "%.0f [%.0f, %.0f]", value, std::max(e.low, floor),
                  std::max(e.high, floor));
  } else {
    std::snprintf(buffer, sizeof buffer, "%.0f [%.0f, inf]", value, std::max(e.low, floor));
  }
  return buffer;
}

namespace {

// "1442 classes (8652 points)" or "36".
std::string KnownText(std::int64_t known, int orbit_size) {
  if (orbit_size <= 1) return std::to_string(known);
  return std::to_string(known) + " classes (" + std::to_string(known * orbit_size) + " points)";
}

}  // namespace

std::string FormatProgressStatus(const ProgressStatus& s) {
  const double share =
      s.paths_total > 0 ? 100.0 * static_cast<double>(s.paths_done) / s.paths_total : 0.0;
  char head[160];
  std::snprintf(head, sizeof head, "[%s] loop %d: %lld/%lld paths (%.0f%%), known ",
                FormatDuration(s.elapsed_seconds).c_str(), s.loop,
                static_cast<long long>(s.paths_done), static_cast<long long>(s.paths_total), share);
  char tail[160];
  std::snprintf(tail, sizeof tail, ", %.0f paths/s, %lld failures, ETA %s", s.paths_per_second,
                static_cast<long long>(s.failures), FormatDuration(s.eta_seconds).c_str());
  std::string retracks;
  if (s.retracks_total > 0) {
    retracks = " (re-tracking " + std::to_string(s.retracks_done) + "/" +
               std::to_string(s.retracks_total) + " paths that met)";
  }
  return head + KnownText(s.known, s.orbit_size) + retracks + ", estimate " +
         FormatEstimate(s.estimate, s.known) + tail;
}

ProgressReporter::ProgressReporter(const ProgressOptions& options)
    : options_(options),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

double ProgressReporter::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressReporter::OnPass(const PassProgress& p) {
  if (options_.quiet || !terminal_) return;
  ProgressStatus status;
  status.elapsed_seconds = Elapsed();
  status.loop = p.loop;
  status.paths_done = p.paths_done;
  status.paths_total = p.paths_total;
  status.retracks_done = p.retracks_done;
  status.retracks_total = p.retracks_total;
  status.known = p.known;
  status.orbit_size = orbit_size_;
  status.estimate = last_estimate_;
  status.paths_per_second =
      status.elapsed_seconds > 0 ? (total_paths_ + p.paths_done) / status.elapsed_seconds : 0.0;
  status.failures = failures_ + p.failures;
  status.eta_seconds = RemainingMonodromySeconds(
      {.known = p.known,
       .estimate = last_estimate_.available ? last_estimate_.value : std::nan(""),
       .paths_left_in_loop = p.paths_total - p.paths_done,
       .stale_loops = options_.stale_loops,
       .stale_min_paths = options_.stale_min_paths,
       .paths_per_second = status.paths_per_second});
  std::fprintf(stderr, "\r\033[K%s", FormatProgressStatus(status).c_str());
  line_open_ = true;
}

void ProgressReporter::OnLoop(const LoopRecord& r, const LoopEstimates& e, int orbit_size) {
  total_paths_ += r.started;
  failures_ += r.failed;
  orbit_size_ = orbit_size;
  last_estimate_ = e.likelihood.available ? e.likelihood : e.schnabel;
  if (options_.quiet) return;
  const double seconds = Elapsed();
  const double rate = seconds > 0 ? total_paths_ / seconds : 0.0;
  const double eta = RemainingMonodromySeconds(
      {.known = r.known_after,
       .estimate = last_estimate_.available ? last_estimate_.value : std::nan(""),
       .paths_left_in_loop = 0,
       .stale_loops = options_.stale_loops,
       .stale_min_paths = options_.stale_min_paths,
       .paths_per_second = rate});
  if (terminal_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(
      stderr,
      "loop %d: known %s (+%lld), recaptured %lld/%lld, estimate %s, Schnabel %s, "
      "%.0f paths/s, %lld failures, elapsed %s, ETA %s\n",
      r.loop, KnownText(r.known_after, orbit_size).c_str(), static_cast<long long>(r.new_classes),
      static_cast<long long>(r.recaptured), static_cast<long long>(r.started),
      FormatEstimate(e.likelihood, r.known_after).c_str(),
      FormatEstimate(e.schnabel, r.known_after).c_str(), rate, static_cast<long long>(failures_),
      FormatDuration(seconds).c_str(), FormatDuration(eta).c_str());
  line_open_ = false;
}

void ProgressReporter::Finish() {
  if (line_open_ && terminal_) std::fprintf(stderr, "\n");
  line_open_ = false;
}

}  // namespace synth::cli
