#pragma once
// Progress of long work wherever stderr goes: on a terminal one line redrawn in place; in a log
// (a file, a pipe, nohup, a batch job) a line of its own every 30 s, so that a run whose output
// is redirected still shows that it is alive and how long it has to go. Thread-safe: the piles
// of a study report from their own threads.
#include <chrono>
#include <mutex>
#include <string>

namespace clumpkit::cli {

class ProgressLine {
 public:
  // quiet: shows nothing. log_every: the interval between lines in a log.
  explicit ProgressLine(bool quiet, std::chrono::seconds log_every = std::chrono::seconds(30));
  ~ProgressLine();  // ends a live line
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // The current state in one line (no newline); on a terminal drawn now, in a log when due.
  void show(const std::string& text);
  // A line to keep (a stage done): on a terminal it replaces the live line; in a log it is printed.
  void say(const std::string& text);
  // Erases a live line on a terminal, so that a line printed on stdout next is not written over it.
  void clear();
  // A line of the command's output (a pile done, a stage reached) on stdout, the live line cleared first.
  void out(const std::string& text);
  // Ends a live line on a terminal, so that what is printed next starts on a line of its own.
  void end();

 private:
  bool quiet_, terminal_;
  std::chrono::seconds every_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false, logged_ = false;
  std::mutex mutex_;
};

// "42 s", "12 min", "2.4 h": a duration as a person reads it.
std::string human_duration(double seconds);

// The wall time still to go when `done` of `total` (simulated seconds) took `wall` seconds:
// wall (total - done) / done, never below 0; NaN before any is done.
double eta_seconds(double done, double total, double wall);

}  // namespace clumpkit::cli
