#include "src/parallel/cluster.h"

#ifdef SYNTH_HAVE_MPI
#include <mpi.h>
#endif

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <list>
#include <thread>
#include <vector>

namespace synth {

#ifdef SYNTH_HAVE_MPI
namespace {

enum Tag : int { kTagBatch = 1, kTagResult = 2, kTagRelease = 3 };

constexpr std::chrono::microseconds kPollInterval{100};

// Appends fixed-size fields to a byte buffer; the reader takes them back in the same order.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<unsigned char>& bytes) : bytes_(bytes) { bytes_.clear(); }
  void Int(std::int64_t value) { Raw(&value, sizeof value); }
  void Double(double value) { Raw(&value, sizeof value); }
  void Complexes(const VectorXc& v) {
    Int(v.size());
    Raw(v.data(), sizeof(Complex) * static_cast<std::size_t>(v.size()));
  }

 private:
  void Raw(const void* data, std::size_t size) {
    const std::size_t offset = bytes_.size();
    bytes_.resize(offset + size);
    if (size > 0) std::memcpy(bytes_.data() + offset, data, size);
  }
  std::vector<unsigned char>& bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<unsigned char>& bytes) : bytes_(bytes) {}
  std::int64_t Int() {
    std::int64_t value = 0;
    Raw(&value, sizeof value);
    return value;
  }
  double Double() {
    double value = 0;
    Raw(&value, sizeof value);
    return value;
  }
  void Complexes(VectorXc& v) {
    const std::int64_t n = Int();
    if (n < 0 || static_cast<std::size_t>(n) * sizeof(Complex) > bytes_.size() - offset_) {
      ok_ = false;
      return;
    }
    v.resize(n);
    Raw(v.data(), sizeof(Complex) * static_cast<std::size_t>(n));
  }
  bool ok() const { return ok_; }

 private:
  void Raw(void* data, std::size_t size) {
    if (!ok_ || bytes_.size() - offset_ < size) {
      ok_ = false;
      return;
    }
    std::memcpy(data, bytes_.data() + offset_, size);
    offset_ += size;
  }
  const std::vector<unsigned char>& bytes_;
  std::size_t offset_ = 0;
  bool ok_ = true;
};

// Receives the message that MPI_Iprobe found (any size).
void ReceiveProbed(const MPI_Status& status, std::vector<unsigned char>& bytes) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  bytes.resize(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
}

[[noreturn]] void AbortOnBadMessage(const char* what) {
  std::fprintf(stderr, "synth: malformed %s message between MPI ranks\n", what);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}

}  // namespace

class Cluster::Leader : public RemoteTrackers {
 public:
  explicit Leader(int size) : size_(size) {}

  void TrackPass(const LoopPass& pass) override {
    std::vector<int> in_flight(static_cast<std::size_t>(size_), 0);
    int total_in_flight = 0;
    bool exhausted = false;
    auto send_batch = [&](int worker) {
      if (exhausted) return;
      int indices[kPathsPerBatch];
      const int count = pass.claim(kPathsPerBatch, indices);
      if (count == 0) {
        exhausted = true;
        return;
      }
      Outgoing& message = sends_.emplace_back();
      ByteWriter out(message.bytes);
      out.Int(count);
      out.Complexes(*pass.base);
      out.Complexes(*pass.q1);
      out.Complexes(*pass.q2);
      for (int k = 0; k < count; ++k) {
        const LoopStart start = pass.start(indices[k]);
        out.Int(indices[k]);
        out.Int(start.at_q1 ? 1 : 0);
        out.Complexes(*start.x);
      }
      MPI_Isend(message.bytes.data(), static_cast<int>(message.bytes.size()), MPI_BYTE, worker,
                kTagBatch, MPI_COMM_WORLD, &message.request);
      ++in_flight[static_cast<std::size_t>(worker)];
      ++total_in_flight;
    };
    for (int round = 0; round < 2; ++round) {
      for (int worker = 1; worker < size_; ++worker) send_batch(worker);
    }
    std::vector<unsigned char> bytes;
    while (total_in_flight > 0) {
      int found = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &found, &status);
      ReapSends();
      if (!found) {
        std::this_thread::sleep_for(kPollInterval);
        continue;
      }
      ReceiveProbed(status, bytes);
      ByteReader in(bytes);
      const std::int64_t count = in.Int();
      for (std::int64_t k = 0; k < count && in.ok(); ++k) {
        const int index = static_cast<int>(in.Int());
        PathResult result;
        result.status = static_cast<PathStatus>(in.Int());
        result.accepted_steps = static_cast<int>(in.Int());
        result.rejected_steps = static_cast<int>(in.Int());
        result.s = in.Double();
        result.residual = in.Double();
        result.condition = in.Double();
        in.Complexes(result.x);
        VectorXc at_q2;
        in.Complexes(at_q2);
        const int segments = static_cast<int>(in.Int());
        if (in.ok()) pass.finish(index, std::move(result), std::move(at_q2), segments);
      }
      if (!in.ok()) AbortOnBadMessage("result");
      --in_flight[static_cast<std::size_t>(status.MPI_SOURCE)];
      --total_in_flight;
      send_batch(status.MPI_SOURCE);
    }
    while (!sends_.empty()) {
      ReapSends();
      if (!sends_.empty()) std::this_thread::sleep_for(kPollInterval);
    }
  }

 private:
  struct Outgoing {
    std::vector<unsigned char> bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  // Frees the buffers of sends that have completed.
  void ReapSends() {
    for (auto it = sends_.begin(); it != sends_.end();) {
      int complete = 0;
      MPI_Test(&it->request, &complete, MPI_STATUS_IGNORE);
      it = complete ? sends_.erase(it) : std::next(it);
    }
  }

  int size_;
  std::list<Outgoing> sends_;  // a list: an Isend's buffer must not move
};

std::unique_ptr<Cluster> Cluster::Join(std::string* why) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) {
    if (why) *why = "MPI is already initialized in this process";
    return nullptr;
  }
  int provided = 0;
  // The solver calls MPI from one thread at a time, but not always the main one.
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
    if (why) *why = "MPI_Init_thread failed";
    return nullptr;
  }
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    if (why) *why = "this MPI library does not support MPI_THREAD_SERIALIZED";
    return nullptr;
  }
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return std::unique_ptr<Cluster>(new Cluster(rank, size));
}

Cluster::Cluster(int rank, int size) : rank_(rank), size_(size) {
  if (rank_ == 0 && size_ > 1) leader_ = std::make_unique<Leader>(size_);
}

Cluster::~Cluster() {
  Release();
  leader_.reset();
  MPI_Finalize();
}

RemoteTrackers* Cluster::trackers() { return leader_.get(); }

void Cluster::Release() {
  if (rank_ != 0 || released_) return;
  released_ = true;
  for (int worker = 1; worker < size_; ++worker) {
    MPI_Send(nullptr, 0, MPI_BYTE, worker, kTagRelease, MPI_COMM_WORLD);
  }
}

void Cluster::ServeAsWorker(const Evaluator& evaluator, const TrackerOptions& options,
                            int threads) {
  threads = std::max(threads, 1);
  std::vector<std::unique_ptr<Tracker>> trackers;
  for (int t = 0; t < threads; ++t)
    trackers.push_back(std::make_unique<Tracker>(evaluator, options));
  std::vector<unsigned char> bytes;
  std::vector<unsigned char> answer;
  VectorXc base, q1, q2;
  std::vector<int> indices;
  std::vector<VectorXc> starts;
  std::vector<char> starts_at_q1;
  std::vector<PathResult> results;
  std::vector<VectorXc> at_q2;
  std::vector<int> segments;
  while (true) {
    int found = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &found, &status);
    if (!found) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    ReceiveProbed(status, bytes);
    if (status.MPI_TAG == kTagRelease) return;
    ByteReader in(bytes);
    const std::int64_t count = in.Int();
    in.Complexes(base);
    in.Complexes(q1);
    in.Complexes(q2);
    if (count < 0 || count > kPathsPerBatch) AbortOnBadMessage("batch");
    const auto n = static_cast<std::size_t>(count);
    indices.resize(n);
    starts.resize(n);
    starts_at_q1.resize(n);
    results.assign(n, PathResult{});
    at_q2.resize(n);
    segments.assign(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      indices[k] = static_cast<int>(in.Int());
      starts_at_q1[k] = in.Int() != 0 ? 1 : 0;
      in.Complexes(starts[k]);
    }
    if (!in.ok()) AbortOnBadMessage("batch");

    std::atomic<int> next{0};
    auto work = [&](int t) {
      for (int k = next.fetch_add(1); k < count; k = next.fetch_add(1)) {
        const auto j = static_cast<std::size_t>(k);
        const LoopStart start{&starts[j], starts_at_q1[j] != 0};
        segments[j] = TrackLoop(*trackers[static_cast<std::size_t>(t)], start, base, q1, q2,
                                results[j], at_q2[j]);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (std::thread& thread : pool) thread.join();

    ByteWriter out(answer);
    out.Int(count);
    for (std::int64_t k = 0; k < count; ++k) {
      const PathResult& r = results[static_cast<std::size_t>(k)];
      out.Int(indices[static_cast<std::size_t>(k)]);
      out.Int(static_cast<std::int64_t>(r.status));
      out.Int(r.accepted_steps);
      out.Int(r.rejected_steps);
      out.Double(r.s);
      out.Double(r.residual);
      out.Double(r.condition);
      out.Complexes(r.x);
      out.Complexes(at_q2[static_cast<std::size_t>(k)]);
      out.Int(segments[static_cast<std::size_t>(k)]);
    }
    MPI_Send(answer.data(), static_cast<int>(answer.size()), MPI_BYTE, 0, kTagResult,
             MPI_COMM_WORLD);
  }
}

#else  // !SYNTH_HAVE_MPI

class Cluster::Leader {};

std::unique_ptr<Cluster> Cluster::Join(std::string* why) {
  if (why) {
    *why =
        "this synth was built without MPI (install libopenmpi-dev and openmpi-bin, then "
        "configure and build again)";
  }
  return nullptr;
}

Cluster::Cluster(int rank, int size) : rank_(rank), size_(size) {}
Cluster::~Cluster() = default;
RemoteTrackers* Cluster::trackers() { return nullptr; }
void Cluster::Release() {}
void Cluster::ServeAsWorker(const Evaluator&, const TrackerOptions&, int) {}

#endif

}  // namespace synth
