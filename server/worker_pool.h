// A fixed set of threads for the server's heavy work (dense maps, transfers,
// statistics, builds), so that no gRPC reaction ever runs it. The queue is bounded:
// when it is full, TrySubmit refuses and the RPC answers RESOURCE_EXHAUSTED instead of
// letting memory and latency grow without end.
#ifndef CMAPS_SERVER_WORKER_POOL_H_
#define CMAPS_SERVER_WORKER_POOL_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cmaps::server {

class WorkerPool {
 public:
  // `on_start` (may be empty) runs first on every thread, e.g. to size OpenMP teams.
  WorkerPool(int threads, int max_queued, std::function<void()> on_start = {});
  ~WorkerPool();  // runs what is queued, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // False (and `task` dropped) when max_queued tasks are already waiting or the pool
  // is shutting down.
  bool TrySubmit(std::function<void()> task);

 private:
  void Run();

  const size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_WORKER_POOL_H_
