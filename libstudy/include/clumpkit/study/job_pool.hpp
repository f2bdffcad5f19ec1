#pragma once
// `count` jobs run `at_once` at a time on threads of their own, taken in index order.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace clumpkit::study {

void run_job_pool(std::size_t count, int at_once, const std::function<void(std::size_t)>& job);

// The first line of a job's stamp file (its fingerprint.txt), "" when there is none.
std::string read_stamp(const std::filesystem::path& path);

}  // namespace clumpkit::study
