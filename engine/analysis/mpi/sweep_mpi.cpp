#include "engine/analysis/mpi/sweep_mpi.hpp"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <iostream>
#include <list>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>

namespace blockrun::mpi {

namespace {

// The messages between process 0 and the others.
enum Tag : int {
  kAsk = 1,     // a thread of a process asks for a case (an int, unused)
  kCase = 2,    // process 0's answer: a case number, or -1 when there are none left (a long long)
  kResult = 3,  // a finished case (bytes: encode())
  kDone = 4,    // every thread of a process is done (an int, unused)
  kBeat = 5,    // "still here", both ways, every kHeartbeat (an int, unused)
  kBye = 6,     // process 0 to the others at the end: 1 when some process died, else 0 (an int)
};

// Waiting by polling, with a short sleep: Open MPI's blocking calls spin on a core, and on a
// machine with as many processes as cores that spinning would take the cases' time.
constexpr auto kPoll = std::chrono::microseconds(100);

using Clock = std::chrono::steady_clock;

void send_int(int value, int to, int tag) { MPI_Send(&value, 1, MPI_INT, to, tag, MPI_COMM_WORLD); }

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

// Process 0's view of another process.
struct Peer {
  Clock::time_point heard;  // its last message
  std::set<long> holding;   // the cases it was given and has not sent back
  bool done = false;        // it sent kDone
  bool lost = false;        // silent for kSilence: process 0 sends it nothing more
};

std::string case_list(const std::set<long>& cases) {
  std::string text;
  for (long i : cases) text += (text.empty() ? "" : ", ") + std::to_string(i);
  return text.empty() ? "none" : text;
}

// Process 0: its own threads run cases from the queue while this thread answers the others and
// watches that they are alive.
MpiSweepResults coordinate(Session& session, const Sweep& sweep, const std::vector<long>& cases, int jobs,
                           const std::optional<std::filesystem::path>& logs_root,
                           const std::function<void(long, long, long)>& progress, SweepJournal* journal,
                           const StopRequest* stop) {
  SweepQueue queue(cases, progress, journal);
  std::exception_ptr local_failure;
  std::atomic<bool> local_done{false};
  std::thread local([&] {
    try {
      run_cases(
          sweep, jobs, [&] { return queue.next(); },
          [&](CaseResult&& r) {
            r.worker = "0." + r.worker;
            queue.done(std::move(r));
          },
          logs_root, stop);
    } catch (...) {
      local_failure = std::current_exception();
    }
    local_done = true;
  });
  std::exception_ptr failure;  // from queue.done for another process's result
  std::vector<Peer> peers(static_cast<std::size_t>(session.size()));
  for (Peer& peer : peers) peer.heard = Clock::now();
  auto beaten = Clock::now();
  // Until every other process is done or lost, and this one's threads too: the others wait for
  // kBye, and for the heartbeat meanwhile.
  for (int waiting = session.size() - 1; waiting > 0 || !local_done;) {
    const auto now = Clock::now();
    if (now - beaten >= kHeartbeat) {
      for (int p = 1; p < session.size(); ++p)
        if (!peers[p].lost) send_int(0, p, kBeat);
      beaten = now;
    }
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {  // every message read: whoever is still silent has stopped
      for (int p = 1; p < session.size(); ++p) {
        Peer& peer = peers[p];
        if (peer.done || peer.lost || now - peer.heard < kSilence) continue;
        peer.lost = true;
        --waiting;
        std::cerr << "blockrun: process " << p << " has said nothing for " << kSilence.count()
                  << " s: it stopped; its cases (" << case_list(peer.holding)
                  << ") will be missing, the other processes go on" << std::endl;
      }
      std::this_thread::sleep_for(kPoll);
      continue;
    }
    const int from = status.MPI_SOURCE;
    Peer& peer = peers[from];
    peer.heard = now;
    if (status.MPI_TAG == kResult) {
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      std::vector<char> data(static_cast<std::size_t>(count));
      MPI_Recv(data.data(), count, MPI_BYTE, from, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      CaseResult r = decode(data);
      peer.holding.erase(r.index);  // even from a process given up on: then the case is not missing
      try {
        queue.done(std::move(r));
      } catch (...) {
        if (!failure) failure = std::current_exception();
      }
      continue;
    }
    int unused = 0;
    MPI_Recv(&unused, 1, MPI_INT, from, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == kAsk && !peer.lost) {
      long long i = failure || (stop && stop->requested()) ? -1 : queue.next();
      if (i >= 0) peer.holding.insert(static_cast<long>(i));
      MPI_Send(&i, 1, MPI_LONG_LONG, from, kCase, MPI_COMM_WORLD);
    } else if (status.MPI_TAG == kDone && !peer.done) {
      peer.done = true;
      if (!peer.lost) --waiting;
    }
  }
  local.join();
  MpiSweepResults out;
  for (int p = 1; p < session.size(); ++p)
    if (peers[p].lost)
      for (long i : peers[p].holding) out.missing.push_back({i, p});
  std::sort(out.missing.begin(), out.missing.end(),
            [](const MissingCase& a, const MissingCase& b) { return a.index < b.index; });
  const bool lost = std::any_of(peers.begin(), peers.end(), [](const Peer& p) { return p.lost; });
  for (int p = 1; p < session.size(); ++p)
    if (!peers[p].lost) send_int(lost ? 1 : 0, p, kBye);
  if (lost) session.lost_a_process();
  if (local_failure) std::rethrow_exception(local_failure);
  if (failure) std::rethrow_exception(failure);
  for (CaseResult& r : std::move(queue).results())
    if (r.index >= 0) out.results.push_back(std::move(r));
  return out;
}

// Between the case threads of a process other than 0 and its main thread, which alone calls MPI.
struct Mailbox {
  std::mutex lock;
  std::condition_variable answered;
  int asks = 0;                            // asks for a case not yet sent to process 0
  std::deque<long> answers;                // process 0's answers, for the threads that asked
  std::deque<std::vector<char>> results;   // finished cases (encode()) not yet sent
  bool finished = false;                   // the case threads are done
  std::exception_ptr failure;

  long ask() {
    std::unique_lock<std::mutex> guard(lock);
    ++asks;
    answered.wait(guard, [&] { return !answers.empty(); });
    const long i = answers.front();
    answers.pop_front();
    return i;
  }
};

// A result on its way to process 0.
struct Sending {
  std::vector<char> data;
  MPI_Request request = MPI_REQUEST_NULL;
};

[[noreturn]] void process_0_stopped(const Session& session) {
  std::cerr << "blockrun: process " << session.rank() << ": process 0 has said nothing for " << kSilence.count()
            << " s: it stopped, and this process stops too (the cases that finished are kept: run the sweep again "
               "with --resume)"
            << std::endl;
  std::_Exit(kExitRunFailed);  // the case threads are mid-case and MPI_Finalize would wait for process 0
}

// The other processes: their threads ask process 0 for cases and hand it what they gave, through
// this thread, which also tells process 0 it is alive and watches that process 0 is. True when
// process 0 says that some process died.
bool work(const Session& session, const Sweep& sweep, int jobs, const std::optional<std::filesystem::path>& logs_root,
          const StopRequest* stop) {
  Mailbox box;
  std::thread threads([&] {
    try {
      run_cases(
          sweep, session.threads() ? jobs : 1, [&] { return box.ask(); },
          [&](CaseResult&& r) {
            r.worker = std::to_string(session.rank()) + "." + r.worker;
            std::vector<char> data = encode(r);
            std::lock_guard<std::mutex> guard(box.lock);
            box.results.push_back(std::move(data));
          },
          logs_root, stop);
    } catch (...) {
      box.failure = std::current_exception();
    }
    std::lock_guard<std::mutex> guard(box.lock);
    box.finished = true;
  });
  std::list<Sending> sending;
  auto heard = Clock::now(), beaten = Clock::time_point{};
  bool sent_done = false;
  int bye = -1;
  while (bye < 0) {
    int asks = 0;
    bool finished = false;
    std::deque<std::vector<char>> results;
    {
      std::lock_guard<std::mutex> guard(box.lock);
      asks = std::exchange(box.asks, 0);
      results.swap(box.results);
      finished = box.finished;
    }
    for (std::vector<char>& data : results) {
      Sending& s = sending.emplace_back(Sending{std::move(data)});
      MPI_Isend(s.data.data(), static_cast<int>(s.data.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD, &s.request);
    }
    for (; asks > 0; --asks) send_int(0, 0, kAsk);
    sending.remove_if([](Sending& s) {
      int flag = 0;
      MPI_Test(&s.request, &flag, MPI_STATUS_IGNORE);
      return flag != 0;
    });
    if (finished && sending.empty() && !sent_done) {
      send_int(0, 0, kDone);
      sent_done = true;
    }
    const auto now = Clock::now();
    if (now - beaten >= kHeartbeat) {
      send_int(0, 0, kBeat);
      beaten = now;
    }
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) {
      heard = now;
      if (status.MPI_TAG == kCase) {
        long long i = -1;
        MPI_Recv(&i, 1, MPI_LONG_LONG, 0, kCase, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        std::lock_guard<std::mutex> guard(box.lock);
        box.answers.push_back(static_cast<long>(i));
        box.answered.notify_all();
      } else {
        int value = 0;
        MPI_Recv(&value, 1, MPI_INT, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (status.MPI_TAG == kBye) bye = value;
      }
      continue;
    }
    if (now - heard >= kSilence) process_0_stopped(session);
    std::this_thread::sleep_for(kPoll);
  }
  threads.join();
  if (box.failure) std::rethrow_exception(box.failure);
  return bye != 0;
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  threads_ = provided >= MPI_THREAD_FUNNELED;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

Session::~Session() {
  if (finalize_) MPI_Finalize();
}

MpiSweepResults run_sweep(Session& session, const Sweep& sweep, const std::vector<long>& cases, int jobs,
                          const std::optional<std::filesystem::path>& logs_root,
                          const std::function<void(long, long, long)>& progress, SweepJournal* journal,
                          const StopRequest* stop) {
  if (session.rank() == 0) return coordinate(session, sweep, cases, jobs, logs_root, progress, journal, stop);
  if (work(session, sweep, jobs, logs_root, stop)) session.lost_a_process();
  return {};
}

}  // namespace blockrun::mpi
