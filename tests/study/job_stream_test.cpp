// The job stream of `study --until-decided`: a job is handed out as soon as a thread frees (no
// waiting for the slowest of a batch), never more than `at_once` run, a thread with nothing to
// start waits for a running job to end and asks again, and a failure ends the stream.
#include "clumpkit/study/job_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

using namespace clumpkit::study;

TEST(JobStream, AFreedThreadStartsTheNextJobWhileASlowOneStillRuns) {
  // Job 0 runs until job 2 has started (or gives up after 10 s): job 2 can only start on the
  // thread job 1 freed, so it starts while job 0 runs, or job 0 reports that it never did.
  std::atomic<bool> third_started{false}, waited_in_vain{false};
  std::atomic<int> running{0}, most{0};
  int handed = 0;
  const auto track = [&](auto&& body) {
    most = std::max(most.load(), ++running);
    body();
    --running;
  };
  run_job_stream(2, [&]() -> std::function<void()> {
    const int j = handed++;
    if (j == 0)
      return [&] {
        track([&] {
          const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
          while (!third_started && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(std::chrono::milliseconds(1));
          waited_in_vain = !third_started;
        });
      };
    if (j == 1) return [&] { track([] {}); };
    if (j == 2) return [&] { track([&] { third_started = true; }); };
    return {};
  });
  EXPECT_TRUE(third_started);
  EXPECT_FALSE(waited_in_vain);
  EXPECT_LE(most.load(), 2);
  EXPECT_GE(handed, 4);  // asked once more and told "nothing"
}

TEST(JobStream, AThreadWithNothingToStartWaitsForARunningJobAndAsksAgain) {
  // `next` hands job B out only after job A has ended (as the study chooses a pile only from the
  // piles that have ended): the second thread must wait, not leave.
  std::atomic<bool> a_ended{false};
  bool handed_a = false, handed_b = false;
  int asked_after = 0;
  run_job_stream(2, [&]() -> std::function<void()> {
    if (!handed_a) {
      handed_a = true;
      return [&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        a_ended = true;
      };
    }
    if (!a_ended) return {};  // nothing yet; A still runs
    if (!handed_b) {
      handed_b = true;
      return [] {};
    }
    ++asked_after;
    return {};
  });
  EXPECT_TRUE(handed_b);
  EXPECT_GE(asked_after, 1);
}

TEST(JobStream, AFailingJobEndsTheStreamAndIsRethrown) {
  int handed = 0;
  EXPECT_THROW(run_job_stream(2,
                              [&]() -> std::function<void()> {
                                if (handed++ == 0) return [] { throw std::runtime_error("pile failed"); };
                                return handed < 1000 ? std::function<void()>([] { std::this_thread::sleep_for(std::chrono::milliseconds(1)); })
                                                     : std::function<void()>();
                              }),
               std::runtime_error);
  EXPECT_LT(handed, 1000);  // the stream stopped asking
  EXPECT_THROW(run_job_stream(1, []() -> std::function<void()> { throw std::runtime_error("no"); }), std::runtime_error);
}
