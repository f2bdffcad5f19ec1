#include "clumpkit/study/job_pool.hpp"

#include <algorithm>
#include <atomic>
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

std::string read_stamp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string s;
  std::getline(in, s);
  return s;
}

}  // namespace clumpkit::study
