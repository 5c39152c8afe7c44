#include "src/cli/run_support.h"
#include "src/io/candidate_filter.h"

#include "src/core/input_limits.h"
#include "src/io/file_util.h"
#include "src/io/svg_plot.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace synth::cli {

std::atomic<bool>& InterruptFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
void HandleInterrupt(int) { InterruptFlag().store(true); }
}  // namespace

void InstallInterruptHandler() {
  InterruptFlag();  // construct before any signal can arrive
  std::signal(SIGINT, HandleInterrupt);
  // SIGTERM too: batch schedulers, and mpirun on Ctrl-C, stop jobs with it.
  std::signal(SIGTERM, HandleInterrupt);
}

namespace {

// The whole of `text` as an integer of type T, or nullopt.
template <typename T>
std::optional<T> WholeInteger(const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

}  // namespace

CLI::Validator ThreadCountCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<int> value = WholeInteger<int>(text);
        if (value && *value >= 0 && *value <= kMaxThreads) return {};
        return "'" + text + "' is not a thread count: expected an integer from 0 (all cores) to " +
               std::to_string(kMaxThreads);
      },
      "0.." + std::to_string(kMaxThreads), "THREADS");
}

CLI::Validator SeedCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!text.empty() && text[0] != '-' && text[0] != '+' &&
            WholeInteger<std::uint64_t>(text)) {
          return {};
        }
        return "'" + text + "' is not a seed: expected an integer from 0 to 18446744073709551615";
      },
      "0..2^64-1", "SEED");
}

CLI::Validator SecondsCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0;
        const char* end = text.data() + text.size();
        auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (ec == std::errc() && ptr == end && std::isfinite(value) && value >= 0) return {};
        return "'" + text + "' is not a duration: expected a finite number of seconds >= 0";
      },
      "SEC >= 0", "SECONDS");
}

CLI::Validator CountCheck(std::int64_t max) {
  return CLI::Validator(
      [max](std::string& text) -> std::string {
        const std::optional<std::int64_t> value = WholeInteger<std::int64_t>(text);
        if (value && *value >= 1 && *value <= max) return {};
        return "'" + text + "' is not a count: expected an integer from 1 to " +
               std::to_string(max);
      },
      "1.." + std::to_string(max), "COUNT");
}

CLI::Validator CandidateIdCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<int> value = WholeInteger<int>(text);
        if (value && *value >= 0) return {};
        return "'" + text + "' is not a candidate id: expected an integer from 0 (linkages.csv's " +
               "candidate column)";
      },
      "K", "K");
}

CLI::Validator NonEmptyPathCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "an empty path" : std::string();
      },
      "PATH", "PATH");
}

bool IsRunDirectory(const std::string& dir) {
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return true;
  std::fprintf(stderr, "%s: %s\n", dir.c_str(),
               std::filesystem::exists(dir, ec) ? "not a directory (expected a run directory)"
                                                : "no such run directory");
  return false;
}

CLI::Validator RowFilterCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const Expected<RowFilter> filter = ParseRowFilter(text);
        return filter ? std::string() : filter.error().front().message;
      },
      "EXPR", "EXPR");
}

void PrintErrors(const ErrorList& errors) {
  for (const Error& e : errors) std::fprintf(stderr, "%s\n", e.ToString().c_str());
}

namespace {

// Every file a synth command writes into a run directory (and drawings/, synth draw's).
constexpr std::array<const char*, 20> kRunFiles = {"certificate_loops.csv",
                                                   "certificate_search.csv",
                                                   "certificate.json",
                                                   "checkpoint.txt",
                                                   "configurations.csv",
                                                   "estimates.svg",
                                                   "fit_errors.csv",
                                                   "linkages.csv",
                                                   "loops.csv",
                                                   "parameters.csv",
                                                   "paths.csv",
                                                   "run.json",
                                                   "solutions.csv",
                                                   "summary.json",
                                                   "system.yaml",
                                                   "tasks.yaml",
                                                   "trace_loops.csv",
                                                   "trace_search.csv",
                                                   "target_solutions.csv",
                                                   "drawings"};

// ".NAME.tmp.PID.K": the temporary file of an atomic write (file_util.h).
std::optional<long> TemporaryFileOwner(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return std::nullopt;
  const std::size_t tmp = name.rfind(".tmp.");
  if (tmp == std::string::npos || tmp == 0) return std::nullopt;
  const std::string rest = name.substr(tmp + 5);
  const std::size_t dot = rest.find('.');
  const std::optional<long> pid = WholeInteger<long>(rest.substr(0, dot));
  if (!pid || dot == std::string::npos || !WholeInteger<long>(rest.substr(dot + 1))) {
    return std::nullopt;
  }
  return pid;
}

// Removes the synth files of an earlier run (--force), so that the directory never mixes two
// runs. False (after printing why) when one cannot be removed.
bool RemoveRunFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  for (const char* name : kRunFiles) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec) {
      std::fprintf(stderr, "%s: cannot remove the earlier run's file: %s\n",
                   (fs::path(dir) / name).string().c_str(), ec.message().c_str());
      return false;
    }
  }
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (TemporaryFileOwner(name)) fs::remove(entry.path(), ec);
  }
  return true;
}

}  // namespace

void RemoveStaleTemporaryFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::optional<long> owner = TemporaryFileOwner(entry.path().filename().string());
    // Left by a process that was killed mid-write (a live owner is still writing it).
    if (owner && ::kill(static_cast<pid_t>(*owner), 0) != 0 && errno == ESRCH) {
      std::error_code remove_ec;
      fs::remove(entry.path(), remove_ec);
    }
  }
}

bool PrepareOutputDirectory(const std::string& input_path, const std::string& out, bool force,
                            std::string* directory) {
  namespace fs = std::filesystem;
  std::string dir = out;
  if (dir.empty()) dir = (fs::path("synth-out") / fs::path(input_path).stem()).string();
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!force) {
      std::fprintf(stderr, "%s: output directory exists; use --force to overwrite or --out DIR\n",
                   dir.c_str());
      return false;
    }
    if (!fs::is_directory(dir, ec)) {
      std::fprintf(stderr, "%s: exists and is not a directory\n", dir.c_str());
      return false;
    }
    if (!RemoveRunFiles(dir)) return false;
  }
  fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create directory: %s\n", dir.c_str(), ec.message().c_str());
    return false;
  }
  *directory = dir;
  return true;
}

bool WriteOutput(const std::string& directory, const std::string& name, std::string_view contents) {
  const std::string path = (std::filesystem::path(directory) / name).string();
  std::string error;
  if (!WriteFileAtomically(path, contents, &error)) {
    std::fprintf(stderr, "cannot write %s: %s\n", path.c_str(), error.c_str());
    NoteOutputWriteFailure();
    return false;
  }
  return true;
}

std::atomic<int>& OutputWriteFailures() {
  static std::atomic<int> failures{0};
  return failures;
}

void NoteOutputWriteFailure() { OutputWriteFailures().fetch_add(1); }

nlohmann::json JsonNumber(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

nlohmann::json EstimateJson(const Estimate& estimate) {
  if (!estimate.available) return {{"value", nullptr}, {"low", nullptr}, {"high", nullptr}};
  nlohmann::json json = {{"value", JsonNumber(estimate.value)},
                         {"low", JsonNumber(estimate.low)},
                         {"high", JsonNumber(estimate.high)}};
  if (estimate.interval_caveat != nullptr) json["interval_caveat"] = estimate.interval_caveat;
  return json;
}

std::string RenderRunEstimatesSvg(std::span<const LoopRecord> loops,
                                  std::span<const LoopEstimates> estimates, int window,
                                  int orbit_size) {
  constexpr int kPanels = 4;
  std::vector<std::vector<EstimateSeriesPoint>> panels(kPanels);
  for (std::size_t k = 0; k < loops.size() && k < estimates.size(); ++k) {
    const LoopEstimates& le = estimates[k];
    const Estimate* e[kPanels] = {&le.likelihood, &le.lincoln_petersen, &le.chapman, &le.schnabel};
    for (int panel = 0; panel < kPanels; ++panel) {
      // NaN ends: the plot shows the estimate without an interval (one it would not trust).
      const bool shown = e[panel]->interval_caveat == nullptr;
      panels[static_cast<std::size_t>(panel)].push_back(
          {loops[k].loop, static_cast<double>(loops[k].known_after), e[panel]->available,
           e[panel]->value, shown ? e[panel]->low : std::nan(""),
           shown ? e[panel]->high : std::nan("")});
    }
  }
  return RenderEstimatesSvg({"Likelihood ratio", "Lincoln-Petersen", "Chapman",
                             "Schnabel (window " + std::to_string(window) + ")"},
                            panels,
                            orbit_size > 1
                                ? "Estimated number of solution classes per loop (each class: " +
                                      std::to_string(orbit_size) + " solutions)"
                                : "Estimated number of solutions per loop",
                            {.counted = orbit_size > 1 ? "solution classes" : "solutions"});
}

}  // namespace synth::cli
