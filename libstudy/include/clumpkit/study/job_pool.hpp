#pragma once
// `count` jobs run `at_once` at a time on threads of their own, taken in index order.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace clumpkit::study {

void run_job_pool(std::size_t count, int at_once, const std::function<void(std::size_t)>& job);

// Jobs handed out one at a time as threads free, `at_once` running: a free thread asks `next`
// (never two at once) for a job and runs it; an empty one means "nothing to start now", and the
// thread waits until a running job ends, then asks again. Ends when nothing runs and `next` has
// nothing. (The piles of `study --until-decided`, each chosen after the ones that have ended.)
void run_job_stream(int at_once, const std::function<std::function<void()>()>& next);

// The first line of a job's stamp file (its fingerprint.txt), "" when there is none.
std::string read_stamp(const std::filesystem::path& path);

}  // namespace clumpkit::study
