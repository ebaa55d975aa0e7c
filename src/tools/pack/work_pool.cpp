#include "tools/pack/work_pool.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace folio::pack {

int defaultWorkers() { return std::max(1, int(std::thread::hardware_concurrency())); }

void runJobs(int count, int workers, const std::function<void(int, int)>& job, std::atomic<bool>& stop) {
  std::atomic<int> next{0};
  std::mutex m;
  std::exception_ptr first;
  auto work = [&](int worker) {
    for (int i = next++; i < count && !stop; i = next++) {
      try {
        job(i, worker);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!first) first = std::current_exception();
        stop = true;
      }
    }
  };
  const int n = std::clamp(workers, 1, std::max(1, count));
  std::vector<std::thread> threads;
  for (int w = 1; w < n; ++w) threads.emplace_back(work, w);
  work(0);
  for (std::thread& t : threads) t.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace folio::pack
