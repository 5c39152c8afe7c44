// _synth: the compiled half of the Python package (python/synth/__init__.py is the other half).
// It runs one synth command line in-process on a worker thread, so that the interpreter's thread
// stays free to report progress and to pass a Ctrl-C or a failing callback on to the command.
// The worker never touches Python objects, so it needs no GIL.
#include "src/cli/app.h"
#include "src/cli/monodromy_run.h"
#include "src/cli/run_support.h"
#include "src/estimate/capture_recapture.h"
#include "src/io/checkpoint.h"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace py = pybind11;

namespace {

// Writes all of `data` to `fd`, retrying short and interrupted writes.
void WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// Sends everything written to file descriptor 2 through a pipe, from which a thread copies it
// to the original stderr and keeps the last part: the command's messages still appear where
// they did, and the Python exception can quote them.
class StderrTee {
 public:
  StderrTee() {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe for stderr");
    std::fflush(stderr);
    saved_fd_ = ::fcntl(2, F_DUPFD_CLOEXEC, 3);
    if (saved_fd_ < 0) {  // no stderr to copy to (closed)
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error("stderr (file descriptor 2) is not open");
    }
    read_fd_ = fds[0];
    ::dup2(fds[1], 2);
    ::close(fds[1]);
    reader_ = std::thread([this] { Copy(); });
  }
  ~StderrTee() { Stop(); }
  StderrTee(const StderrTee&) = delete;
  StderrTee& operator=(const StderrTee&) = delete;

  // Puts the original stderr back; the pipe's last writer is then gone, so the reader ends.
  void Stop() {
    if (saved_fd_ < 0) return;
    std::cerr.flush();
    std::fflush(stderr);
    ::dup2(saved_fd_, 2);
    reader_.join();
    ::close(read_fd_);
    ::close(saved_fd_);
    saved_fd_ = -1;
  }

  std::string Text() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return kept_;
  }

 private:
  static constexpr std::size_t kKeptBytes = std::size_t{64} * 1024;

  void Copy() {
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::read(read_fd_, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;
      WriteAll(saved_fd_, buffer, static_cast<std::size_t>(n));
      const std::lock_guard<std::mutex> lock(mutex_);
      kept_.append(buffer, static_cast<std::size_t>(n));
      if (kept_.size() > 2 * kKeptBytes) kept_.erase(0, kept_.size() - kKeptBytes);
    }
  }

  int saved_fd_ = -1;
  int read_fd_ = -1;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::string kept_;
};

// One synth command line running on its own thread.
class CommandJob {
 public:
  explicit CommandJob(std::vector<std::string> args)
      : worker_([this, args = std::move(args)] { Run(args); }) {}
  ~CommandJob() {
    // Dropped while running (an exception between start and wait): stop the command first.
    try {
      Interrupt();
      const py::gil_scoped_release release;
      worker_.join();
    } catch (...) {  // nothing to do about a failed join at this point
    }
  }
  CommandJob(const CommandJob&) = delete;
  CommandJob& operator=(const CommandJob&) = delete;

  // Waits up to `seconds` with the GIL released; true once the command has returned.
  bool Wait(double seconds) {
    const py::gil_scoped_release release;
    std::unique_lock<std::mutex> lock(mutex_);
    // The command clears the interrupt flag when it starts; a stop asked for before that is
    // asked for again until the command has seen it.
    if (stop_requested_ && !done_) synth::cli::InterruptFlag().store(true);
    done_changed_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_; });
    return done_;
  }

  // Asks the running command to stop as on Ctrl-C (it saves what it has, then returns 130).
  void Interrupt() {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
    if (!done_) synth::cli::InterruptFlag().store(true);
  }

  bool done() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return done_;
  }
  int exit_code() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return exit_code_;
  }
  bool interrupted() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return interrupted_;
  }
  std::string stderr_text() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return stderr_text_;
  }

 private:
  void Run(const std::vector<std::string>& args) {
    int code = synth::cli::kExitRuntimeFailure;
    bool interrupted = false;
    std::string text;
    try {
      StderrTee tee;
      synth::cli::CommandLineOptions options;
      options.restore_signal_handlers = true;
      code = synth::cli::RunCommandLine(args, options);
      interrupted = synth::cli::InterruptFlag().load();
      tee.Stop();
      text = tee.Text();
    } catch (const std::exception& e) {
      text = std::string("synth: ") + e.what() + "\n";
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    exit_code_ = code;
    interrupted_ = interrupted;
    stderr_text_ = std::move(text);
    done_ = true;
    done_changed_.notify_all();
  }

  mutable std::mutex mutex_;
  std::condition_variable done_changed_;
  bool done_ = false;
  bool stop_requested_ = false;
  int exit_code_ = 0;
  bool interrupted_ = false;
  std::string stderr_text_;
  std::thread worker_;  // last: it starts in the constructor and uses the members above
};

// A number, or None where loops.csv leaves the field empty.
py::object NumberOrNone(bool present, double value) {
  return present ? py::object(py::float_(value)) : py::object(py::none());
}

// One loop as a dict with the names of loops.csv's columns: the counts, and the
// likelihood-ratio estimate of this loop alone (the one the live display shows).
py::dict LoopDict(const synth::LoopRecord& r, const synth::LoopEstimates& e) {
  py::dict loop;
  loop["loop"] = r.loop;
  loop["started"] = r.started;
  loop["ended"] = r.ended;
  loop["recaptured"] = r.recaptured;
  loop["new"] = r.new_classes;
  loop["failed"] = r.failed;
  loop["jumps"] = r.jumps;
  loop["known_after"] = r.known_after;
  loop["seconds"] = r.seconds;
  const synth::Estimate& lr = e.likelihood;
  const bool trusted = lr.available && lr.interval_caveat == nullptr;
  loop["likelihood"] = NumberOrNone(lr.available, lr.value);
  loop["likelihood_low"] = NumberOrNone(trusted, lr.low);
  loop["likelihood_high"] = NumberOrNone(trusted, lr.high);
  // As loops.csv: the single-loop intervals share one caveat, which Chapman's always carries.
  const char* caveat =
      lr.interval_caveat != nullptr ? lr.interval_caveat : e.chapman.interval_caveat;
  loop["interval_note"] = caveat == nullptr ? "" : caveat;
  loop["likelihood_dispersion"] = NumberOrNone(lr.available, e.likelihood_dispersion);
  return loop;
}

// The loops of a checkpoint file, or None when the file is missing or unreadable (being
// replaced, or not yet written).
py::object CheckpointLoops(const std::string& path) {
  std::vector<synth::LoopEstimates> estimates;
  synth::Expected<synth::MonodromyState> state = [&] {
    const py::gil_scoped_release release;
    synth::Expected<synth::MonodromyState> read = synth::ReadCheckpoint(path, nullptr);
    if (read) {
      std::vector<synth::LoopCounts> counts;
      for (const synth::LoopRecord& r : read->loops) {
        counts.push_back({r.started, r.ended, r.recaptured, r.known_after});
      }
      estimates = synth::EstimateLoops(counts, synth::EstimatorOptions{});
    }
    return read;
  }();
  if (!state) return py::none();
  py::list loops;
  for (std::size_t k = 0; k < state->loops.size() && k < estimates.size(); ++k) {
    loops.append(LoopDict(state->loops[k], estimates[k]));
  }
  return std::move(loops);
}

}  // namespace

PYBIND11_MODULE(_synth, module) {
  module.doc() = "synth's command line, run in-process (use the synth package, not this)";
  py::class_<CommandJob>(module, "CommandJob")
      .def(py::init<std::vector<std::string>>(), py::arg("args"),
           "Starts `synth ARGS...` on a worker thread.")
      .def("wait", &CommandJob::Wait, py::arg("seconds"),
           "Waits up to `seconds`; True once the command has returned.")
      .def("interrupt", &CommandJob::Interrupt, "Stops the command as Ctrl-C would.")
      .def_property_readonly("done", &CommandJob::done)
      .def_property_readonly("exit_code", &CommandJob::exit_code)
      .def_property_readonly("interrupted", &CommandJob::interrupted,
                             "Whether SIGINT/SIGTERM (or interrupt()) reached the command.")
      .def_property_readonly("stderr", &CommandJob::stderr_text,
                             "The last 64 KiB or more of what the command wrote to stderr.");
  module.def(
      "command_options",
      [](const std::string& command) {
        std::vector<std::pair<std::string, bool>> options;
        for (const synth::cli::CommandOption& o : synth::cli::CommandOptions(command)) {
          options.emplace_back(o.name, o.takes_value);
        }
        return options;
      },
      py::arg("command"), "(long option name, takes a value) for each option of a command.");
  module.def("checkpoint_loops", &CheckpointLoops, py::arg("path"),
             "The loop records of a checkpoint.txt, or None when it cannot be read.");
  module.attr("checkpoint_file") = synth::cli::kCheckpointFile;
  module.attr("exit_codes") = py::dict(py::arg("ok") = synth::cli::kExitOk,
                                       py::arg("runtime_failure") = synth::cli::kExitRuntimeFailure,
                                       py::arg("bad_input") = synth::cli::kExitBadInput,
                                       py::arg("not_certified") = synth::cli::kExitNotCertified,
                                       py::arg("interrupted") = synth::cli::kExitInterrupted);
}
