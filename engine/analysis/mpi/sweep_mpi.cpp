#include "engine/analysis/mpi/sweep_mpi.hpp"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

namespace blockrun::mpi {

namespace {

// The messages between process 0 and the others.
enum Tag : int {
  kAsk = 1,     // a thread of a process asks for a case (an int, unused)
  kCase = 2,    // process 0's answer: a case number, or -1 when there are none left (a long long)
  kResult = 3,  // a finished case (bytes: encode())
  kDone = 4,    // every thread of a process is done (an int, unused)
};

// Waiting by polling, with a short sleep: Open MPI's blocking calls spin on a core, and on a
// machine with as many processes as cores that spinning would take the cases' time.
constexpr auto kPoll = std::chrono::microseconds(100);

void wait(MPI_Request& request) {
  for (int flag = 0;;) {
    MPI_Test(&request, &flag, MPI_STATUS_IGNORE);
    if (flag) return;
    std::this_thread::sleep_for(kPoll);
  }
}

// A CaseResult as bytes, and back.
class Bytes {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    data_.insert(data_.end(), p, p + sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    data_.insert(data_.end(), s.begin(), s.end());
  }
  std::vector<char>& data() { return data_; }

 private:
  std::vector<char> data_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& data) : data_(data) {}
  template <class T>
  T get() {
    T v{};
    std::memcpy(&v, data_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string text() {
    const auto n = get<std::uint64_t>();
    std::string s(data_.data() + at_, n);
    at_ += n;
    return s;
  }

 private:
  const std::vector<char>& data_;
  std::size_t at_ = 0;
};

std::vector<char> encode(const CaseResult& r) {
  Bytes b;
  b.put(static_cast<std::int64_t>(r.index));
  b.put(static_cast<std::uint8_t>(r.ok));
  b.put(r.seconds);
  b.put(static_cast<std::uint64_t>(r.metrics.size()));
  for (double m : r.metrics) b.put(m);
  b.put(r.message);
  b.put(r.worker);
  return std::move(b.data());
}

CaseResult decode(const std::vector<char>& data) {
  Reader in(data);
  CaseResult r;
  r.index = static_cast<long>(in.get<std::int64_t>());
  r.ok = in.get<std::uint8_t>() != 0;
  r.seconds = in.get<double>();
  r.metrics.resize(in.get<std::uint64_t>());
  for (double& m : r.metrics) m = in.get<double>();
  r.message = in.text();
  r.worker = in.text();
  return r;
}

// Process 0: its own threads run cases from the queue while this thread answers the others.
std::vector<CaseResult> coordinate(const Session& session, const Sweep& sweep, const std::vector<long>& cases, int jobs,
                                   const std::optional<std::filesystem::path>& logs_root,
                                   const std::function<void(long, long, long)>& progress) {
  SweepQueue queue(cases, progress);
  std::exception_ptr local_failure;
  std::thread local([&] {
    try {
      run_cases(
          sweep, jobs, [&] { return queue.next(); },
          [&](CaseResult&& r) {
            r.worker = "0." + r.worker;
            queue.done(std::move(r));
          },
          logs_root);
    } catch (...) {
      local_failure = std::current_exception();
    }
  });
  for (int done = 0; done < session.size() - 1;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(kPoll);
      continue;
    }
    const int from = status.MPI_SOURCE;
    if (status.MPI_TAG == kResult) {
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      std::vector<char> data(static_cast<std::size_t>(count));
      MPI_Recv(data.data(), count, MPI_BYTE, from, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      queue.done(decode(data));
      continue;
    }
    int unused = 0;
    MPI_Recv(&unused, 1, MPI_INT, from, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == kAsk) {
      long long i = queue.next();
      MPI_Send(&i, 1, MPI_LONG_LONG, from, kCase, MPI_COMM_WORLD);
    } else if (status.MPI_TAG == kDone) {
      ++done;
    }
  }
  local.join();
  if (local_failure) std::rethrow_exception(local_failure);
  return std::move(queue).results();
}

// The other processes: their threads ask process 0 for cases and send it what they gave, taking
// turns with MPI.
void work(const Session& session, bool threads, const Sweep& sweep, int jobs,
          const std::optional<std::filesystem::path>& logs_root) {
  std::mutex turn;
  const auto ask = [&]() -> long {
    std::lock_guard<std::mutex> guard(turn);
    int unused = 0;
    MPI_Send(&unused, 1, MPI_INT, 0, kAsk, MPI_COMM_WORLD);
    long long i = -1;
    MPI_Request request;
    MPI_Irecv(&i, 1, MPI_LONG_LONG, 0, kCase, MPI_COMM_WORLD, &request);
    wait(request);
    return static_cast<long>(i);
  };
  const auto send = [&](CaseResult&& r) {
    r.worker = std::to_string(session.rank()) + "." + r.worker;
    std::vector<char> data = encode(r);
    std::lock_guard<std::mutex> guard(turn);
    MPI_Request request;
    MPI_Isend(data.data(), static_cast<int>(data.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD, &request);
    wait(request);
  };
  run_cases(sweep, threads ? jobs : 1, ask, send, logs_root);
  int unused = 0;
  MPI_Send(&unused, 1, MPI_INT, 0, kDone, MPI_COMM_WORLD);
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  threads_ = provided >= MPI_THREAD_SERIALIZED;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

Session::~Session() { MPI_Finalize(); }

std::vector<CaseResult> run_sweep(const Session& session, const Sweep& sweep, const std::vector<long>& cases, int jobs,
                                  const std::optional<std::filesystem::path>& logs_root,
                                  const std::function<void(long, long, long)>& progress) {
  if (session.rank() == 0) return coordinate(session, sweep, cases, jobs, logs_root, progress);
  work(session, session.threads(), sweep, jobs, logs_root);
  return {};
}

}  // namespace blockrun::mpi
