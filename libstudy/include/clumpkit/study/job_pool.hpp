#pragma once
// `count` jobs run `at_once` at a time on threads of their own, taken in index order.
#include <cstddef>
#include <functional>

namespace clumpkit::study {

void run_job_pool(std::size_t count, int at_once, const std::function<void(std::size_t)>& job);

}  // namespace clumpkit::study
