// A few threads that a tracker's independent candidates (search starts, shifted poses, the
// fallbacks of a lost track) are spread over: a frame that has to search is then bounded by
// the cores the machine has, not by one. Results go to slots by index and are compared in
// the order the serial code used, so the answer is the same with any number of threads.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mitori::perception {

class WorkerPool {
 public:
  // `threads` counts the caller: 1 runs everything on it and starts none; 0 is one per core the
  // process may run on (its CPU affinity), at most four (a search has a dozen starts).
  explicit WorkerPool(unsigned threads = 0);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }

  // fn(i) for every i in [0, n), on the pool's threads and the caller's, returning when all
  // are done; the first exception thrown is rethrown here. Called from inside fn, or while
  // another caller has the pool, it runs them one after another on the calling thread.
  void for_each(size_t n, const std::function<void(size_t)>& fn);

 private:
  struct Job;
  void work(Job& job);
  void run_worker();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  Job* job_ = nullptr;
  uint64_t generation_ = 0;
  unsigned active_ = 0;  // workers inside the current job
  bool stop_ = false;
  std::mutex caller_;  // one for_each at a time
};

}  // namespace mitori::perception
