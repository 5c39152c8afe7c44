// Runs across processes started by mpirun (Open MPI): rank 0 runs the command as usual (it
// keeps the solution set and the loop bookkeeping and writes every file), the other ranks
// only track batches of paths that rank 0 sends them.
//
// Messages are flat byte buffers. A batch carries the loop's three parameter points and the
// start points of up to kPathsPerBatch paths; the answer carries each path's result. Rank 0
// keeps two batches in flight per worker so that a worker never waits for its next one.
// Waiting is done by probing and sleeping 100 µs rather than by MPI's blocking calls, which
// spin: on a machine with as many ranks as cores a spinning rank would take a core from the
// trackers.
//
// Without MPI (synth configured without Open MPI), Join fails with a message saying so.
#pragma once

#include "src/solver/evaluator.h"
#include "src/solver/monodromy.h"
#include "src/solver/tracker.h"

#include <memory>
#include <string>

namespace synth {

class Cluster {
 public:
  // Paths per batch message; a few times a worker's thread count keeps its threads busy.
  static constexpr int kPathsPerBatch = 16;

  // Initializes MPI (once per process). Null, with `why`, when synth was built without MPI or
  // MPI cannot start.
  static std::unique_ptr<Cluster> Join(std::string* why);
  // Rank 0 releases the workers (Release), then MPI is finalized.
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool leader() const { return rank_ == 0; }

  // Rank 0: the trackers to give MonodromySolver::SetRemoteTrackers (null with one rank).
  RemoteTrackers* trackers();
  // Ranks > 0: track batches with `threads` threads until rank 0 releases the workers.
  void ServeAsWorker(const Evaluator& evaluator, const TrackerOptions& options, int threads);
  // Rank 0: tells every worker to return from ServeAsWorker (idempotent).
  void Release();

 private:
  Cluster(int rank, int size);
  class Leader;

  int rank_ = 0;
  int size_ = 1;
  bool released_ = false;
  std::unique_ptr<Leader> leader_;
};

}  // namespace synth
