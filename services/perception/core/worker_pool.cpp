#include "mitori/perception/worker_pool.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>

namespace mitori::perception {

namespace {

thread_local bool inside_a_job = false;

// The cores this process may run on (a deployment may pin it to fewer than the machine has).
unsigned usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return static_cast<unsigned>(std::max(1, CPU_COUNT(&set)));
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace

struct WorkerPool::Job {
  const std::function<void(size_t)>* fn = nullptr;
  size_t n = 0;
  std::atomic<size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::exception_ptr error;
};

WorkerPool::WorkerPool(unsigned threads) {
  if (threads == 0) threads = std::clamp(usable_cores(), 1u, 4u);
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { run_worker(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void WorkerPool::work(Job& job) {
  const bool was_inside = inside_a_job;
  inside_a_job = true;
  for (size_t i; (i = job.next.fetch_add(1)) < job.n;) {
    try {
      (*job.fn)(i);
    } catch (...) {
      std::lock_guard lock(job.error_mutex);
      if (!job.error) job.error = std::current_exception();
    }
    job.done.fetch_add(1);
  }
  inside_a_job = was_inside;
}

void WorkerPool::run_worker() {
  uint64_t seen = 0;
  for (;;) {
    Job* job = nullptr;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;  // null when the job was over before this worker woke
      if (job == nullptr) continue;
      ++active_;
    }
    work(*job);
    {
      std::lock_guard lock(mutex_);
      --active_;
    }
    finished_.notify_all();
  }
}

void WorkerPool::for_each(size_t n, const std::function<void(size_t)>& fn) {
  std::unique_lock<std::mutex> mine(caller_, std::defer_lock);
  if (n <= 1 || workers_.empty() || inside_a_job || !mine.try_lock()) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  Job job;
  job.fn = &fn;
  job.n = n;
  {
    std::lock_guard lock(mutex_);
    job_ = &job;
    ++generation_;
  }
  wake_.notify_all();
  work(job);
  {
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [&] { return job.done.load() == n && active_ == 0; });
    job_ = nullptr;
  }
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace mitori::perception
