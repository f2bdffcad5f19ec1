#include "clumpkit/study/job_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <fstream>
#include <thread>
#include <vector>

namespace clumpkit::study {

void run_job_pool(std::size_t count, int at_once, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t j; (j = next++) < count;) job(j);
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(std::max(1, at_once), static_cast<int>(count)); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

void run_job_stream(int at_once, const std::function<std::function<void()>()>& next) {
  std::mutex m;
  std::condition_variable ended;
  int running = 0;
  bool done = false;
  std::exception_ptr failure;  // of `next` or a job: the stream stops and the first is rethrown
  const auto worker = [&] {
    std::unique_lock lock(m);
    for (;;) {
      std::function<void()> job;
      while (!done && !failure) {
        try {
          job = next();
        } catch (...) {
          failure = std::current_exception();
          break;
        }
        if (job) break;
        if (running == 0) done = true;  // nothing runs that could change `next`'s mind
        else ended.wait(lock);
      }
      if (done || failure) {
        ended.notify_all();
        return;
      }
      ++running;
      lock.unlock();
      try {
        job();
      } catch (...) {
        lock.lock();
        if (!failure) failure = std::current_exception();
        lock.unlock();
      }
      lock.lock();
      --running;
      ended.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, at_once); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::string read_stamp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string s;
  std::getline(in, s);
  return s;
}

}  // namespace clumpkit::study
